"""Target tracking (§6.2) on synthesised frames: a red disc on blue water."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from objects.sensors.savgol import CausalSavitzkyGolay, causal_coefficients
from objects.sensors.target_tracking import (
    ColourRange,
    Normalizer,
    Region,
    TargetTracker,
    TrackerConfig,
    grow,
    hls,
    segment,
    starting_point,
)

W, H = 384, 288


def water(seed: int = 0, noise: float = 4.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = np.empty((H, W, 3), np.float32)
    img[:] = (150, 90, 30)  # BGR blue-green water
    img += rng.normal(0, noise, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def scene(cx: float, cy: float, radius: int, seed: int = 0, shadow: bool = True) -> np.ndarray:
    img = water(seed)
    cv2.circle(img, (round(cx), round(cy)), radius, (25, 20, 200), -1)
    if shadow:  # the lower half is self-shadowed: desaturated and darker
        lower = np.zeros((H, W), np.uint8)
        cv2.ellipse(lower, (round(cx), round(cy)), (radius, radius), 0, 20, 160, 255, -1)
        img[lower > 0] = (45, 40, 95)
    return cv2.GaussianBlur(img, (3, 3), 0)


def test_restrictive_phase_finds_a_starting_point_on_the_target() -> None:
    img = scene(200, 140, 30)
    mask = segment(hls(img), ColourRange(hue_half_width=8, sat_min=120))
    seed = starting_point(mask, 6)
    assert seed is not None
    assert (seed[0] - 200) ** 2 + (seed[1] - 140) ** 2 < 30**2


def test_region_growing_recovers_the_shadowed_half() -> None:
    img = scene(200, 140, 30)
    h = hls(img)
    strict = segment(h, ColourRange(hue_half_width=8, sat_min=120))
    loose = segment(h, ColourRange(hue_half_width=18, sat_min=35))
    strict_rows = np.nonzero(strict.any(axis=1))[0]
    region = grow(loose, starting_point(strict, 6))  # type: ignore[arg-type]
    assert region is not None
    assert region.y + region.height - 1 > strict_rows.max() + 5  # the loose phase adds the shadow
    assert abs(region.size - 61) <= 3
    assert abs(region.centre[0] - 200) <= 1.5 and abs(region.centre[1] - 140) <= 1.5


def test_no_target_no_detection() -> None:
    tracker = TargetTracker(W, H)
    for k in range(20):
        assert not tracker.process(water(seed=k, noise=10.0), 0.08 * k).detected


def test_bad_frames_are_not_detected_and_do_not_raise() -> None:
    tracker = TargetTracker(W, H)
    for frame in (
        None,
        np.zeros((H, W), np.uint8),
        np.zeros((10, 10, 3), np.uint8),
        np.zeros((H, W, 3), np.float32),
        np.zeros((H, W, 3), np.uint8),
    ):
        assert not tracker.process(frame, 0.0).detected


def test_normalized_position_signs_and_range() -> None:
    tracker = TargetTracker(W, H)
    right_low = tracker.process(scene(300, 220, 10), 0.0)
    assert right_low.detected and right_low.f[1] > 0.4 and right_low.f[2] > 0.4
    tracker.reset()
    near = tracker.process(scene(192, 144, 55), 0.0)
    tracker.reset()
    far = tracker.process(scene(192, 144, 6), 0.0)
    assert near.f[0] < far.f[0]
    assert -1.0 <= near.f[0] <= 1.0 and -1.0 <= far.f[0] <= 1.0


def test_window_tracking_and_fallback_to_whole_image() -> None:
    tracker = TargetTracker(W, H)
    first = tracker.process(scene(100, 100, 15), 0.0)
    assert first.detected and not first.used_window
    second = tracker.process(scene(106, 102, 15), 0.08)
    assert second.detected and second.used_window
    jumped = tracker.process(scene(320, 230, 15), 0.16)  # outside the window: whole image
    assert jumped.detected and not jumped.used_window
    assert abs(jumped.centre_px[0] - 320) < 2


def test_a_distractor_outside_the_window_is_ignored() -> None:
    tracker = TargetTracker(W, H)
    tracker.process(scene(100, 100, 15), 0.0)
    img = scene(104, 100, 15)
    cv2.circle(img, (320, 220), 30, (25, 20, 200), -1)  # larger red object far away
    m = tracker.process(img, 0.08)
    assert m.used_window and abs(m.centre_px[0] - 104) < 2


def test_velocity_of_a_uniform_motion() -> None:
    tracker = TargetTracker(W, H)
    speed_px = 4.0  # per frame
    m = None
    for k in range(10):
        m = tracker.process(scene(100 + speed_px * k, 144, 15, seed=k), 0.08 * k)
    assert m is not None and m.detected
    expected = speed_px / 0.08 / (W / 2)  # df_y/dt [1/s]
    assert m.df[1] == pytest.approx(expected, rel=0.1)
    assert abs(m.df[2]) < 0.05


def test_f_x_is_clipped_but_its_unclipped_value_goes_on_below_minus_one() -> None:
    normalizer = Normalizer(W, H, size_min_px=20.0, size_max_px=120.0)
    assert normalizer.f_x(70.0) == pytest.approx(0.0)
    assert normalizer.f_x(170.0) == -1.0 and normalizer.f_x(5.0) == 1.0
    assert normalizer.f_x_unclipped(170.0) == pytest.approx(-2.0)
    assert normalizer.f_x_unclipped(70.0) == pytest.approx(0.0)


@pytest.mark.parametrize("unclipped", [True, False])
def test_velocity_of_a_target_nearer_than_the_size_range(unclipped: bool) -> None:
    """Nearer than the range f_x stays -1; fv_x goes on measuring the approach only when the
    velocity filter gets the unclipped f_x."""
    config = TrackerConfig(size_min_px=10.0, size_max_px=60.0, velocity_unclipped=unclipped)
    tracker = TargetTracker(W, H, config)
    m = None
    for k in range(8):  # the disc grows 3 px in diameter per frame, from 80 px (beyond 60 px)
        m = tracker.process(scene(192, 144, 40 + int(1.5 * k), seed=k, shadow=False), 0.08 * k)
        assert m.detected and m.f[0] == -1.0
    assert m is not None
    if unclipped:
        expected = -2.0 * 3.0 / 0.08 / (60.0 - 10.0)  # d f_x/dt [1/s]
        assert m.df[0] == pytest.approx(expected, rel=0.25)
    else:
        assert m.df[0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("cx", [-20.0, 10.0, 30.0, 354.0, 373.0, 404.0])
def test_a_disc_cut_by_the_left_or_right_border_is_measured_whole(cx: float) -> None:
    """Centre inside the image (the height is the diameter) or outside it (the height is a
    chord): the uncut estimate gives the disc's diameter and centre; the bounding rectangle
    (§6.2.1) gives a smaller size."""
    radius = 40
    img = scene(cx, 144, radius, shadow=False)
    region = TargetTracker(W, H).locate(img)[0]
    assert region is not None and region.touches_border((H, W))
    (ux, uy), diameter = region.uncut_circle((H, W))
    assert diameter == pytest.approx(2 * radius + 1, abs=4)
    assert ux == pytest.approx(cx, abs=2.5) and uy == pytest.approx(144, abs=1.5)
    assert region.size <= diameter - 2


def test_a_disc_cut_by_the_bottom_border_and_an_uncut_or_corner_region() -> None:
    region = TargetTracker(W, H).locate(scene(192, 270, 30, shadow=False))[0]
    assert region is not None
    (_, uy), diameter = region.uncut_circle((H, W))
    assert diameter == pytest.approx(61, abs=3) and uy == pytest.approx(270, abs=2)
    whole = Region(100, 100, 40, 40, 1200)
    assert whole.uncut_circle((H, W)) == (whole.centre, whole.size)
    corner = Region(0, 0, 20, 30, 500)  # cut on two sides: the bounding rectangle
    assert corner.uncut_circle((H, W)) == (corner.centre, corner.size)


def test_the_tracker_measures_a_cut_target_whole_only_with_uncut_size() -> None:
    img = scene(10, 144, 40, shadow=False)
    thesis = TargetTracker(W, H).process(img, 0.0)
    uncut = TargetTracker(W, H, TrackerConfig(uncut_size=True)).process(img, 0.0)
    assert uncut.size_px == pytest.approx(81, abs=4) and thesis.size_px < 70
    assert uncut.f[0] < thesis.f[0] and uncut.f[1] < thesis.f[1]


def test_causal_savgol_coefficients_match_the_notes() -> None:
    smooth, deriv = causal_coefficients(5, 0.08)
    np.testing.assert_allclose(smooth, [-0.2, 0.0, 0.2, 0.4, 0.6], atol=1e-12)
    np.testing.assert_allclose(deriv, [-2.5, -1.25, 0.0, 1.25, 2.5], atol=1e-12)
    sg = CausalSavitzkyGolay(1, window=5, period_s=0.08)
    for k in range(6):
        value, slope = sg.update(0.08 * k, np.array([3.0 * 0.08 * k]))
    assert value[0] == pytest.approx(3.0 * 0.08 * 5) and slope[0] == pytest.approx(3.0)
    _, slope = sg.update(10.0, np.array([0.0]))  # a gap resets the history
    assert slope[0] == 0.0


def test_on_the_simulator_forward_camera(forward_renderer) -> None:
    """Rendered red sphere: detected 0.5–3 m, signs of f_y/f_z, f_x grows with distance."""
    eta = np.array([-0.8, 0.2, 0.6, 0.0, 0.0, 0.0])
    tracker = TargetTracker(W, H)
    f_x = []
    for d in (0.6, 1.2, 2.0, 2.9):
        tracker.reset()
        m = tracker.process(
            forward_renderer.render(eta, eta[:3] + np.array([0.21 + d, 0.0, 0.05])), 0.0
        )
        assert m.detected, d
        f_x.append(m.f[0])
    assert f_x == sorted(f_x)
    tracker.reset()
    right_low = tracker.process(
        forward_renderer.render(eta, eta[:3] + np.array([1.5, 0.4, 0.3])), 0.0
    )
    assert right_low.detected and right_low.f[1] > 0.2 and right_low.f[2] > 0.2
    tracker.reset()
    assert not tracker.process(forward_renderer.render(eta, None), 0.0).detected
