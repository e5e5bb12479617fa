"""The fast loop's latency options reproduce the deployed system's measurement ages."""

from __future__ import annotations

import numpy as np
import pytest

from objects.supervision.closed_loop import DEPLOYED_LATENCY, ClosedLoop, LoopConfig

START = (0.0, 0.0, 0.6, 0.0, 0.0, 0.0)


def _loop(**latency: float) -> ClosedLoop:
    loop = ClosedLoop(LoopConfig(seed=0, start=START, vision=False, dofs=(), **latency))
    loop.sim.set_scenario("static", x=1.5, y=0.0, z=0.6)
    return loop


@pytest.mark.timeout(60)
def test_measurement_ages_follow_the_latency_options() -> None:
    plain = _loop().run_steps(40)[5:]
    late = _loop(**DEPLOYED_LATENCY).run_steps(40)[5:]
    # the 80 ms frames alone: 0-60 ms old at the 0.3 s step
    assert all(0.0 <= r.target_age_s <= 0.0801 for r in plain)
    extra_target = np.mean([r.target_age_s for r in late]) - np.mean(
        [r.target_age_s for r in plain]
    )
    extra_pose = np.mean([r.pose_age_s for r in late]) - np.mean([r.pose_age_s for r in plain])
    assert extra_target == pytest.approx(DEPLOYED_LATENCY["target_delay_s"], abs=0.02)
    assert extra_pose == pytest.approx(DEPLOYED_LATENCY["pose_delay_s"], abs=0.02)
    # the deployed system's mean ages at the high-level step (after its latency work):
    # target 54-65 ms, pose 56-70 ms
    assert 0.054 <= np.mean([r.target_age_s for r in late]) <= 0.065
    assert 0.056 <= np.mean([r.pose_age_s for r in late]) <= 0.070
    assert all(r.detected for r in late)  # the target is still seen, only later


@pytest.mark.timeout(60)
def test_the_camera_phase_shifts_the_frames_against_the_step() -> None:
    """Frames exposed 10 ms after the step's grid: every age seen by the step is 10 ms off the
    0/20/40/60 ms of the aligned grid."""
    ages_ms = {round(1000 * r.target_age_s) for r in _loop(camera_phase_s=0.01).run_steps(20)[5:]}
    assert ages_ms == {10, 30, 50, 70}


@pytest.mark.timeout(60)
def test_a_set_point_waits_for_the_next_low_level_step() -> None:
    """With the low-level law 50 ms after the high-level step, a surge command moves the robot
    later than without: after one 0.3 s step it has covered less distance."""
    moved = {}
    for delay in (0.0, 0.05):
        loop = _loop(setpoint_delay_s=delay)
        loop.layer.set_enabled("target_following", False)
        loop.layer.set_enabled("target_recovery", False)
        loop.run_steps(3)
        for _ in range(3):
            loop.teleoperate(1.0, 0.0)
            loop.run_steps(1)
        moved[delay] = loop.sim.ground_truth().eta[0]
    assert 0.0 < moved[0.05] < moved[0.0]


def test_latency_options_are_checked() -> None:
    with pytest.raises(ValueError, match="setpoint_delay_s"):
        ClosedLoop(LoopConfig(setpoint_delay_s=0.1, vision=False))
    with pytest.raises(ValueError, match="target_delay_s"):
        ClosedLoop(LoopConfig(target_delay_s=-0.01, vision=False))
    with pytest.raises(ValueError, match="camera_phase_s"):
        ClosedLoop(LoopConfig(camera_phase_s=0.08, vision=False))
