"""Both cameras: the sphere and the dots appear where the camera model projects them."""

from __future__ import annotations

import itertools
import math

import cv2
import numpy as np
import pytest

from simulator.camera_model import default_downward_camera, default_forward_camera
from simulator.params import CameraRenderParams, TankParams, TargetParams, WaterParams
from simulator.pattern import DOT_DIAMETER_M, Colour, pattern
from simulator.render_floor import DownwardRenderer
from simulator.render_forward import ForwardRenderer

CLEAN = CameraRenderParams(noise_sigma_dn=0.0)
TARGET = TargetParams()


@pytest.fixture(scope="module")
def forward() -> ForwardRenderer:
    return ForwardRenderer(
        default_forward_camera(),
        CLEAN,
        WaterParams(),
        TankParams(),
        TARGET,
        np.random.default_rng(0),
    )


@pytest.fixture(scope="module")
def downward() -> DownwardRenderer:
    return DownwardRenderer(
        default_downward_camera(), CLEAN, WaterParams(), TankParams(), np.random.default_rng(0)
    )


def random_view(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A robot pose and a target in the tank, somewhere in the forward camera's view."""
    cam = default_forward_camera()
    tank, r = TankParams(), TARGET.diameter_m / 2
    while True:
        rho, ang = 1.6 * math.sqrt(rng.uniform()), rng.uniform(-math.pi, math.pi)
        eta = np.array(
            [
                rho * math.cos(ang),
                rho * math.sin(ang),
                rng.uniform(0.3, 0.9),
                rng.normal(0, 0.04),
                rng.normal(0, 0.06),
                rng.uniform(-math.pi, math.pi),
            ]
        )
        u, v = rng.uniform(30, 354), rng.uniform(30, 258)
        x, y = cam.intrinsics.pixels_to_rays(np.array(u), np.array(v))
        r_tc, c = cam.pose_in_tank(eta)
        d = r_tc @ np.array([float(x), float(y), 1.0])
        p = c + rng.uniform(0.6, 2.5) * d / np.linalg.norm(d)
        if math.hypot(p[0], p[1]) < tank.radius_m - r - 0.05 and r + 0.05 < p[2] < 1.2 - r - 0.05:
            return eta, p


def silhouette_box(eta: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Bounding box of the sphere's projected silhouette (camera model only)."""
    cam = default_forward_camera()
    s = cam.tank_to_camera(centre[None], eta)[0]
    dist, r = np.linalg.norm(s), TARGET.diameter_m / 2
    axis = s / dist
    e1 = np.cross(axis, [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(axis, e1)
    half = math.asin(r / dist)
    ang = np.linspace(0, 2 * math.pi, 720, endpoint=False)
    rim = math.cos(half) * axis + math.sin(half) * (
        np.cos(ang)[:, None] * e1 + np.sin(ang)[:, None] * e2
    )
    uv, _ = cam.project(rim)
    return np.array([uv[:, 0].min(), uv[:, 1].min(), uv[:, 0].max(), uv[:, 1].max()])


def test_sphere_image_centre_and_size_match_projection(forward: ForwardRenderer) -> None:
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(25):
        eta, target = random_view(rng)
        img = forward.render(eta, target).astype(int)
        empty = forward.render(eta, None).astype(int)
        mask = np.abs(img - empty).sum(axis=2) > 6
        expected = silhouette_box(eta, target)
        vs, us = np.nonzero(mask)
        assert len(us) > 10
        box = np.array([us.min(), vs.min(), us.max(), vs.max()], dtype=float)
        inside = (expected[:2] > 1) & (expected[2:] < [382, 286])
        if inside.all():
            # edges within the 3×3 optics blur and the pixel grid; centre much tighter
            assert np.abs(box - expected).max() < 1.6, (eta, target, box, expected)
            centre = (box[:2] + box[2:]) / 2 - (expected[:2] + expected[2:]) / 2
            assert np.abs(centre).max() < 0.6
            size = (box[2] - box[0] + box[3] - box[1]) / 2
            want = (expected[2] - expected[0] + expected[3] - expected[1]) / 2
            assert want - 0.6 < size < want + 3.2  # anti-aliasing + blur: ≤ 1.5 px per side
            checked += 1
    assert checked >= 15


def test_sphere_saturation_falls_with_distance(forward: ForwardRenderer) -> None:
    eta = np.array([-1.5, 0.0, 0.6, 0.0, 0.0, 0.0])
    cam_x = forward.camera.pose_in_tank(eta)[1][0]
    sats = []
    for dist in (0.8, 1.6, 2.4, 3.2):
        img = forward.render(eta, np.array([cam_x + dist, 0.0, 0.6]))
        hls = cv2.cvtColor(img, cv2.COLOR_BGR2HLS)
        u0, v0 = round(forward.camera.intrinsics.u0_px), round(forward.camera.intrinsics.v0_px)
        centre = hls[v0 - 3 : v0 - 1, u0 - 1 : u0 + 2]  # just above centre: the lit half
        hue = centre[..., 0].astype(int)
        if dist < 3.0:
            assert np.all((hue <= 8) | (hue >= 172))  # still red
        sats.append(float(centre[..., 2].mean()))
    assert all(a > b for a, b in itertools.pairwise(sats))
    assert sats[0] > 150 and sats[2] < 110 and sats[3] < 60  # gone at ~3.5 m


def dot_poses() -> list[np.ndarray]:
    rng = np.random.default_rng(2)
    return [
        np.array(
            [
                rng.uniform(-1.5, 1.5),
                rng.uniform(-1.5, 1.5),
                rng.uniform(0.4, 0.7),
                rng.normal(0, 0.03),
                rng.normal(0, 0.05),
                rng.uniform(-math.pi, math.pi),
            ]
        )
        for _ in range(6)
    ]


@pytest.mark.parametrize("eta", dot_poses())
def test_dots_appear_where_the_camera_model_projects_them(downward: DownwardRenderer, eta) -> None:
    cam = downward.camera
    img = downward.render(eta).astype(float)
    p = pattern()
    uv, ok = cam.project_tank_points(p.dot_xyz_m, eta)
    alt = 1.2 - cam.pose_in_tank(eta)[1][2]
    r_px = DOT_DIAMETER_M / 2 * cam.intrinsics.f_mm * cam.intrinsics.ku_px_per_mm / alt
    m = int(r_px * 1.6) + 3
    checked = 0
    for (u, v), colour, visible in zip(uv, p.dot_colours, ok, strict=True):
        if not visible or not (m <= u < 384 - m and m <= v < 288 - m):
            continue
        iu, iv = round(u), round(v)
        win = img[iv - m : iv + m + 1, iu - m : iu + m + 1]
        border = np.concatenate([win[0], win[-1], win[:, 0], win[:, -1]])
        bg = float(np.median(border))
        dark = np.where(win < 0.85 * bg, bg - win, 0.0)  # the dot's pixels only
        ys, xs = np.mgrid[-m : m + 1, -m : m + 1]
        cu = iu + float((dark * xs).sum() / dark.sum())
        cv = iv + float((dark * ys).sum() / dark.sum())
        assert math.hypot(cu - u, cv - v) < 0.35, (u, v, cu, cv)
        centre = img[iv, iu] / bg
        assert centre < (0.2 if colour == Colour.BLACK else 0.65)
        if colour == Colour.GREY:
            assert centre > 0.35
        checked += 1
    assert checked >= 6


def count_detected_dots(img: np.ndarray, uv: np.ndarray, area_px: float) -> int:
    """A simple detector: illumination correction, fixed threshold, blob size, near a dot."""
    bg = cv2.GaussianBlur(cv2.dilate(img, np.ones((31, 31), np.uint8)), (0, 0), 8)
    mask = (img.astype(np.float32) / np.maximum(bg, 1) < 0.75).astype(np.uint8)
    _, _, stats, cent = cv2.connectedComponentsWithStats(mask)
    good = cent[1:][(stats[1:, 4] > 0.5 * area_px) & (stats[1:, 4] < 1.6 * area_px)]
    if not len(good):
        return 0
    return int(sum(np.min(np.hypot(*(good - p).T)) < 2.0 for p in uv))


def test_sunlight_shadow_mode_hides_dots() -> None:
    cam = default_downward_camera()
    renderer = DownwardRenderer(
        cam, CameraRenderParams(), WaterParams(), TankParams(), np.random.default_rng(5)
    )
    seen = normal = sunny = 0
    for k, eta in enumerate(dot_poses()):
        uv, ok = cam.project_tank_points(pattern().dot_xyz_m, eta)
        inner = ok & (uv[:, 0] > 20) & (uv[:, 0] < 364) & (uv[:, 1] > 20) & (uv[:, 1] < 268)
        alt = 1.2 - cam.pose_in_tank(eta)[1][2]
        r_px = DOT_DIAMETER_M / 2 * cam.intrinsics.f_mm * cam.intrinsics.ku_px_per_mm / alt
        area = math.pi * r_px**2
        seen += int(inner.sum())
        normal += count_detected_dots(renderer.render(eta, 0.0), uv[inner], area)
        sunny += count_detected_dots(renderer.render(eta, 0.5 * k, sunlight=True), uv[inner], area)
    assert normal >= 0.95 * seen
    assert sunny <= 0.3 * seen
