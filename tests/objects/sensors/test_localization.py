"""Localization (§6.3) stage by stage on frames rendered by the simulator, with known truth."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from objects.sensors.localization import Localizer
from objects.sensors.localization.calibration import calibrate_frames
from objects.sensors.localization.classification import ClassifyConfig, classify
from objects.sensors.localization.dots import DotConfig, find_dots
from objects.sensors.localization.main_lines import find_main_lines
from objects.sensors.localization.neighbourhood import build_network
from objects.sensors.localization.pose import (
    phase1_depth_roll_pitch,
    phase2_xy_yaw,
)
from objects.sensors.localization.preprocessing import (
    PreprocessConfig,
    binarize,
    correct_illumination,
)
from simulator.camera_model import intrinsics_for_fov
from simulator.frames import rotation_tank_from_robot, wrap_angle
from simulator.pattern import Colour, pattern, rotate_quarter_turns

POSE = np.array([0.43, -0.27, 0.5, 0.03, -0.04, 0.7])  # no global mark in view


def pose_error(est: np.ndarray, truth: np.ndarray) -> np.ndarray:
    err = np.asarray(est, float) - truth
    err[3:] = [wrap_angle(float(a)) for a in err[3:]]
    return err


def detect(img: np.ndarray):
    cfg = PreprocessConfig()
    corrected = correct_illumination(img, cfg)
    return find_dots(corrected, binarize(corrected, cfg), DotConfig())


def truth_matches(camera, dots, eta, gate_px: float = 3.0):
    """For each detected dot: index of the true pattern dot within gate_px, else -1."""
    pat = pattern()
    proj, visible = camera.project_tank_points(pat.dot_xyz_m, eta)
    d = np.linalg.norm(dots.centres_px[:, None, :] - proj[None, visible, :], axis=2)
    idx = np.flatnonzero(visible)[np.argmin(d, axis=1)]
    return np.where(d.min(axis=1) < gate_px, idx, -1), proj, visible


def test_dots_are_found_at_their_true_centres(floor_renderer, downward_camera) -> None:
    dots = detect(floor_renderer.render(POSE))
    match, proj, visible = truth_matches(downward_camera, dots, POSE, gate_px=15.0)
    assert np.all(match >= 0)  # no false dot (cut dots at the border included)
    whole = ~dots.cut
    assert np.count_nonzero(dots.cut) > 0 and np.count_nonzero(whole) >= 10
    err = np.linalg.norm(dots.centres_px[whole] - proj[match[whole]], axis=1)
    assert np.sqrt(np.mean(err**2)) < 0.3  # [px]
    margin = 20  # dots well inside the image (not cut by the border) are all found
    i = downward_camera.intrinsics
    inner = visible & (proj[:, 0] > margin) & (proj[:, 0] < i.width_px - margin)
    inner &= (proj[:, 1] > margin) & (proj[:, 1] < i.height_px - margin)
    assert set(np.flatnonzero(inner)) <= set(match[whole])


def test_dots_are_classified_grey_or_black(floor_renderer, downward_camera) -> None:
    dots = detect(floor_renderer.render(POSE))
    colours = classify(dots.levels, ClassifyConfig())
    match, _, _ = truth_matches(downward_camera, dots, POSE, gate_px=15.0)
    truth = pattern().dot_colours[match]
    known = colours != Colour.UNKNOWN
    assert np.count_nonzero(known) >= 0.9 * len(colours)
    assert np.all(colours[known] == truth[known])


def test_main_lines_and_neighbourhood_match_the_pattern(floor_renderer, downward_camera) -> None:
    dots = detect(floor_renderer.render(POSE))
    rx, ry = downward_camera.intrinsics.pixels_to_rays(dots.centres_px[:, 0], dots.centres_px[:, 1])
    rays = np.column_stack([rx, ry])
    lines = find_main_lines(rays)
    assert lines is not None and len(lines.line_a) + len(lines.line_b) - 1 >= 5
    cos = lines.step_a @ lines.step_b / np.linalg.norm(lines.step_a) / np.linalg.norm(lines.step_b)
    assert abs(cos) < 0.05
    net = build_network(rays, lines)
    assert len(net) >= 0.9 * len(dots)
    match, _, _ = truth_matches(downward_camera, dots, POSE, gate_px=15.0)
    cells = pattern().dot_cells[match[net.dot_index]]
    # the observed lattice is the pattern rotated by whole quarter turns, never mirrored
    fits = []
    for k in range(4):
        rotated = np.array([rotate_quarter_turns((int(a), int(b)), k) for a, b in net.lattice])
        offsets = cells - rotated
        fits.append(np.all(offsets == offsets[0]))
    assert sum(fits) == 1


@pytest.mark.parametrize("quarter_turns", [0, 1, 2, 3])
def test_global_mark_is_decoded_in_all_four_orientations(
    floor_renderer, downward_camera, quarter_turns: int
) -> None:
    mark = pattern().marks[7]
    yaw = quarter_turns * np.pi / 2 + 0.12
    r = rotation_tank_from_robot(0.0, 0.0, yaw)
    cam_offset = r @ downward_camera.mount.translation
    eta = np.array(
        [mark.xy_m[0] - cam_offset[0] + 0.02, mark.xy_m[1] - cam_offset[1] - 0.01, 0.5, 0, 0, yaw]
    )
    loc = Localizer(downward_camera)
    est = loc.process(floor_renderer.render(eta), 0.0)
    assert est.valid and est.source == "mark", est.reason
    assert loc.last_analysis.mapping is not None
    assert loc.last_analysis.mapping.mark_code == mark.code
    err = pose_error(est.raw_pose, eta)
    assert np.all(np.abs(err[:3]) < 0.003) and np.all(np.abs(err[3:]) < np.radians(0.3))


def run_track(renderer, camera, poses, dt=0.08):
    loc = Localizer(camera)
    return [loc.process(renderer.render(eta), dt * k) for k, eta in enumerate(poses)]


def test_tracking_across_frames_without_marks(floor_renderer, downward_camera) -> None:
    start = np.array([-0.06, 0.02, 0.5, 0.0, 0.0, 0.2])  # the mark at (0, 0) in view
    poses = [
        start + np.array([0.025 * k, 0.012 * k, 0.002 * k, 0.0, 0.01 * np.sin(k), 0.01 * k])
        for k in range(25)
    ]
    ests = run_track(floor_renderer, downward_camera, poses)
    assert ests[0].source == "mark"
    assert all(e.valid for e in ests), [e.reason for e in ests if not e.valid]
    assert sum(e.source == "tracking" for e in ests) >= 10
    errs = np.array([pose_error(e.raw_pose, p) for e, p in zip(ests, poses, strict=True)])
    assert np.max(np.abs(errs[:, :3])) < 0.003
    # filtered velocity in {R}: surge/sway of the uniform motion (after the filter fills)
    truth_r = rotation_tank_from_robot(*poses[-1][3:]).T @ np.array([0.025, 0.012, 0.002]) / 0.08
    np.testing.assert_allclose(ests[-1].velocity[:3], truth_r, atol=0.02)


def test_both_phases_on_exact_points() -> None:
    rng = np.random.default_rng(5)
    truth = np.array([0.3, -0.2, 0.6, 0.05, -0.03, 2.0])
    r = rotation_tank_from_robot(*truth[3:])
    points = np.column_stack([rng.uniform(-0.2, 0.2, (20, 2)) + truth[:2], np.full(20, 1.2)])
    pc = (points - truth[:3]) @ r
    v = pc[:, :2] / pc[:, 2:3]
    z, roll, pitch, _, converged = phase1_depth_roll_pitch(v, points)
    assert converged
    np.testing.assert_allclose([z, roll, pitch], truth[2:5], atol=1e-9)
    x, y, yaw = phase2_xy_yaw(v, points, z, roll, pitch)
    np.testing.assert_allclose([x, y, yaw], truth[[0, 1, 5]], atol=1e-9)


def test_pose_agrees_with_solvepnp_on_a_clean_image(clean_floor_renderer, downward_camera) -> None:
    loc = Localizer(downward_camera)
    mark = pattern().marks[0]
    eta = np.array([mark.xy_m[0] - 0.1, mark.xy_m[1] + 0.03, 0.45, 0.02, 0.03, -0.4])
    est = loc.process(clean_floor_renderer.render(eta), 0.0)
    assert est.valid, est.reason
    a = loc.last_analysis
    assert a.used is not None and a.cells is not None and a.camera_pose is not None
    points = np.column_stack([a.cells * 0.1, np.full(len(a.cells), 1.2)])
    image = a.rays[a.used].reshape(-1, 1, 2)
    ok, rvec, tvec = cv2.solvePnP(points, image, np.eye(3), None, flags=cv2.SOLVEPNP_ITERATIVE)
    assert ok
    r_ct, _ = cv2.Rodrigues(rvec)
    pnp_position = -r_ct.T @ tvec.ravel()
    np.testing.assert_allclose(a.camera_pose.position_m, pnp_position, atol=0.001)
    np.testing.assert_allclose(a.camera_pose.rotation, r_ct.T, atol=np.radians(0.05))
    assert np.max(np.abs(pose_error(est.raw_pose, eta)[:3])) < 0.002


def test_shadow_mode_is_invalid_and_recovers(floor_renderer, downward_camera) -> None:
    loc = Localizer(downward_camera)
    eta = np.array([0.0, 0.05, 0.5, 0.0, 0.0, 0.3])
    results = []
    for k in range(22):
        sun = 6 <= k < 14
        results.append(loc.process(floor_renderer.render(eta, 0.08 * k, sunlight=sun), 0.08 * k))
    assert all(r.valid for r in results[:6])
    assert not any(r.valid for r in results[6:14])
    assert all(r.valid for r in results[15:])


@pytest.mark.parametrize(
    "frame",
    [
        None,
        np.zeros((288, 384), np.uint8),  # all black
        np.full((288, 384), 200, np.uint8),  # empty (no dots)
        np.zeros((100, 100), np.uint8),
        np.zeros((288, 384), np.float32),
        np.zeros((288, 384, 3), np.uint8),
        "not an image",
    ],
)
def test_bad_frames_give_an_invalid_estimate(downward_camera, frame) -> None:
    est = Localizer(downward_camera).process(frame, 0.0)
    assert not est.valid and est.reason
    assert np.all(est.velocity == 0)


def test_implausible_jump_is_rejected_then_accepted(floor_renderer, downward_camera) -> None:
    mark_a, mark_b = pattern().marks[0], pattern().marks[1]
    loc = Localizer(downward_camera)
    eta_a = np.array([mark_a.xy_m[0] - 0.08, mark_a.xy_m[1], 0.5, 0, 0, 0])
    eta_b = np.array([mark_b.xy_m[0] - 0.08, mark_b.xy_m[1], 0.5, 0, 0, 0])
    assert loc.process(floor_renderer.render(eta_a), 0.0).valid
    after = [loc.process(floor_renderer.render(eta_b), 0.08 * (k + 1)) for k in range(4)]
    assert not after[0].valid and after[0].reason == "implausible jump"
    assert after[-1].valid


def test_calibration_recovers_the_intrinsics(floor_renderer, downward_camera) -> None:
    rng = np.random.default_rng(3)
    poses = np.array(
        [
            [
                *rng.uniform(-1, 1, 2),
                rng.uniform(0.3, 0.6),
                *np.radians(rng.normal(0, 3, 2)),
                rng.uniform(-3, 3),
            ]
            for _ in range(6)
        ]
    )
    frames = [floor_renderer.render(p) for p in poses]
    nominal = downward_camera.model_copy(update={"intrinsics": intrinsics_for_fov()})
    result = calibrate_frames(frames, poses, nominal)
    true, est = downward_camera.intrinsics, result.camera.intrinsics
    assert result.rms_px < 0.2 < result.initial_rms_px
    assert abs(est.u0_px - true.u0_px) < 0.3 and abs(est.v0_px - true.v0_px) < 0.3
    assert est.f_mm == pytest.approx(true.f_mm, rel=0.005)
    assert est.k1_per_mm2 == pytest.approx(true.k1_per_mm2, rel=0.05)


def test_a_shared_code_needs_a_prior_and_tracking_refuses_a_wrong_one(
    floor_renderer, downward_camera
) -> None:
    from objects.sensors.localization.global_marks import find_mark
    from objects.sensors.localization.tracking import track

    pat = pattern()
    shared = next(m for m in pat.marks if len(pat.marks_with_code(m.code)) == 2)
    eta = np.array([shared.xy_m[0] - 0.08, shared.xy_m[1] + 0.01, 0.5, 0.0, 0.0, 0.05])
    loc = Localizer(downward_camera)
    first = loc.process(floor_renderer.render(eta), 0.0)
    assert not first.valid and "no global position" in first.reason
    a = loc.last_analysis
    assert a.network is not None and a.colours is not None and a.rays is not None
    near = find_mark(a.network, a.colours, (float(eta[0]), float(eta[1])))
    assert near is not None and near.mark_code == shared.code
    # tracking with a prior one cell off: every dot lands on the wrong colour → refused
    r_tc, t_tc = downward_camera.pose_in_tank(eta)
    wrong = track(a.network, a.rays, a.colours, r_tc, t_tc + np.array([0.1, 0.0, 0.0]))
    right = track(a.network, a.rays, a.colours, r_tc, t_tc + np.array([0.02, -0.015, 0.0]))
    assert wrong is None and right is not None


def test_calibration_command_line_writes_the_camera_file(
    floor_renderer, downward_camera, tmp_path
) -> None:
    from objects.sensors.localization.calibration import main
    from simulator.camera_model import CameraModel

    rng = np.random.default_rng(9)
    poses = np.array(
        [[*rng.uniform(-1, 1, 2), 0.45, 0.0, 0.0, rng.uniform(-3, 3)] for _ in range(3)]
    )
    np.savez(
        tmp_path / "data.npz",
        frames=np.stack([floor_renderer.render(p) for p in poses]),
        poses=poses,
    )
    nominal = downward_camera.model_copy(update={"intrinsics": intrinsics_for_fov()})
    nominal.save(tmp_path / "nominal.json")
    out = tmp_path / "camera.json"
    assert (
        main(
            [
                str(tmp_path / "data.npz"),
                "--nominal",
                str(tmp_path / "nominal.json"),
                "--out",
                str(out),
            ]
        )
        == 0
    )
    cam = CameraModel.load(out)
    assert abs(cam.intrinsics.u0_px - downward_camera.intrinsics.u0_px) < 0.5


def test_committed_camera_file_matches_the_simulated_camera(downward_camera) -> None:
    from objects.sensors.localization.service import DEFAULT_CAMERA_FILE
    from simulator.camera_model import CameraModel

    cam = CameraModel.load(DEFAULT_CAMERA_FILE)
    true = downward_camera.intrinsics
    assert (cam.intrinsics.width_px, cam.intrinsics.height_px) == (true.width_px, true.height_px)
    assert cam.mount == downward_camera.mount
    assert cam.intrinsics.f_mm == pytest.approx(true.f_mm, rel=0.01)  # calibrated, not copied


def test_recovery_by_tracking_after_an_outage_at_a_new_altitude(
    floor_renderer, downward_camera
) -> None:
    """The vehicle stopped during an outage but rose 25 cm: phase 1 re-measures the altitude."""
    loc = Localizer(downward_camera)
    start = np.array([-0.08, 0.0, 0.5, 0.0, 0.0, 0.0])  # over the centre mark
    station = np.array([0.3, 0.22, 0.5, 0.0, 0.0, 0.3])  # no mark in view
    k = 0
    for a in np.linspace(0.0, 1.0, 25):
        assert loc.process(floor_renderer.render(start + a * (station - start)), 0.08 * k).valid
        k += 1
    for _ in range(2):
        assert loc.process(floor_renderer.render(station), 0.08 * k).valid
        k += 1
    for _ in range(25):  # 2 s without usable frames
        assert not loc.process(np.zeros((288, 384), np.uint8), 0.08 * k).valid
        k += 1
    risen = station + np.array([0.01, -0.01, -0.25, 0.0, 0.0, 0.02])
    est = loc.process(floor_renderer.render(risen), 0.08 * k)
    assert est.valid and est.source == "tracking", est.reason
    assert np.max(np.abs(pose_error(est.raw_pose, risen)[:3])) < 0.003
