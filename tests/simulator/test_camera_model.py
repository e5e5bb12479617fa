"""Camera model of eq. 6.1–6.3, mounts and the parameter file."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from simulator.camera_model import (
    CameraModel,
    Mount,
    default_downward_camera,
    default_forward_camera,
    intrinsics_for_fov,
)


def test_pixel_to_ray_is_equation_6_1_to_6_3() -> None:
    i = intrinsics_for_fov(principal_offset_px=(2.0, -1.0))
    u, v = 300.0, 40.0
    xd, yd = (u - i.u0_px) / i.ku_px_per_mm, (v - i.v0_px) / i.kv_px_per_mm
    r2 = xd * xd + yd * yd
    x, y = i.pixels_to_rays(np.array(u), np.array(v))
    assert float(x) == pytest.approx(xd * (1 + i.k1_per_mm2 * r2) / i.f_mm)
    assert float(y) == pytest.approx(yd * (1 + i.k1_per_mm2 * r2) / i.f_mm)


@pytest.mark.parametrize("size", [(384, 288), (640, 480)])
def test_projection_inverts_compensation_and_fov_is_57_by_43(size: tuple[int, int]) -> None:
    i = intrinsics_for_fov(*size)
    rng = np.random.default_rng(0)
    u = rng.uniform(-0.5, size[0] - 0.5, 500)
    v = rng.uniform(-0.5, size[1] - 0.5, 500)
    uu, vv = i.rays_to_pixels(*i.pixels_to_rays(u, v))
    assert np.abs(uu - u).max() < 1e-6 and np.abs(vv - v).max() < 1e-6
    h, w = i.fov_deg()
    assert h == pytest.approx(57.0, abs=0.05) and w == pytest.approx(43.0, abs=0.05)
    assert i.k1_per_mm2 > 0  # barrel distortion


def test_undistorted_pixels_keep_lines_straight() -> None:
    cam = default_downward_camera()
    pts_t = np.array([[x, 0.05, 1.2] for x in np.linspace(-0.3, 0.3, 9)])
    uv, _ = cam.project_tank_points(pts_t, np.array([0.0, 0.0, 0.7, 0.05, -0.04, 0.3]))
    uu, vv = cam.intrinsics.undistort_pixels(uv[:, 0], uv[:, 1])
    a = np.column_stack([uu, vv]) - [uu.mean(), vv.mean()]
    sv = np.linalg.svd(a, compute_uv=False)
    assert sv[1] < 1e-6 * sv[0]
    bent = np.linalg.svd(uv - uv.mean(axis=0), compute_uv=False)
    assert bent[1] > 1e-3 * bent[0]  # the distorted image of the line is curved


def test_mounts_look_along_plus_x_and_plus_z() -> None:
    eta = np.zeros(6)
    eta[2] = 0.6
    fwd, down = default_forward_camera(), default_downward_camera()
    ahead = fwd.pose_in_tank(eta)[1] + [2.0, 0.0, 0.0]
    uv, ok = fwd.project_tank_points(ahead[None], eta)
    assert ok[0] and np.allclose(uv[0], [fwd.intrinsics.u0_px, fwd.intrinsics.v0_px])
    right, _ = fwd.project_tank_points((ahead + np.array([0, 0.3, 0]))[None], eta)
    lower, _ = fwd.project_tank_points((ahead + np.array([0, 0, 0.3]))[None], eta)
    assert right[0, 0] > uv[0, 0] and lower[0, 1] > uv[0, 1]
    below = down.pose_in_tank(eta)[1] + [0.0, 0.0, 0.4]
    uv, ok = down.project_tank_points(below[None], eta)
    assert ok[0] and np.allclose(uv[0], [down.intrinsics.u0_px, down.intrinsics.v0_px])
    fore, _ = down.project_tank_points((below + np.array([0.1, 0, 0]))[None], eta)
    stbd, _ = down.project_tank_points((below + np.array([0, 0.1, 0]))[None], eta)
    assert fore[0, 0] > uv[0, 0] and abs(fore[0, 1] - uv[0, 1]) < 1e-9  # u ↔ robot +x
    assert stbd[0, 1] > uv[0, 1] and abs(stbd[0, 0] - uv[0, 0]) < 1e-9  # v ↔ robot +y


def test_yawed_robot_moves_the_image_of_a_floor_point() -> None:
    down = default_downward_camera()
    p = np.array([[0.3, 0.1, 1.2]])
    a, _ = down.project_tank_points(p, np.array([0, 0, 0.6, 0, 0, 0.0]))
    b, _ = down.project_tank_points(p, np.array([0, 0, 0.6, 0, 0, math.radians(10)]))
    assert np.linalg.norm(a - b) > 5


def test_parameter_file_round_trip_and_validation(tmp_path) -> None:
    cam = default_forward_camera(640, 480)
    path = tmp_path / "forward.json"
    cam.save(path)
    assert CameraModel.load(path) == cam
    text = path.read_text().replace('"f_mm"', '"focal"')
    path.write_text(text)
    with pytest.raises(ValidationError, match="f_mm"):
        CameraModel.load(path)
    with pytest.raises(ValidationError, match="rotation"):
        Mount(position_m=(0, 0, 0), rotation_robot_from_camera=((1, 0, 0), (0, 1, 0), (0, 0, -1)))
