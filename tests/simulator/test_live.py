"""Pacing of the shared live world against a clock: steps due, pauses, lag, stamps, frames."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulator.live import MAX_CATCH_UP_STEPS, LiveWorld


def test_follows_the_clock_and_renders_every_80_ms() -> None:
    w = LiveWorld()
    clock = 100.0
    assert w.frame("forward") is None  # nothing before the first step
    w.advance_to(clock)  # first call: origin, first camera snapshot
    first = w.frame("forward")
    assert first is not None and first.stamp_s == pytest.approx(100.0)
    assert w.frame("forward") is first  # rendered once per camera tick
    numbers = []
    for _ in range(100):  # 1 s in 10 ms periods
        clock += 0.01
        w.advance_to(clock)
        f = w.frame("downward")
        if not numbers or f.number != numbers[-1][0]:
            numbers.append((f.number, f.stamp_s))
    assert w.sim.time_s == pytest.approx(1.0)
    assert w.stamp() == pytest.approx(clock)
    assert len(numbers) == 12 + 1  # t = 0, 0.08, …, 0.96
    stamps = [s for _, s in numbers]
    assert np.allclose(np.diff(stamps), 0.08)
    assert w.real_time_factor() == pytest.approx(1.0, abs=0.02)


def test_time_scale_and_late_calls_catch_up() -> None:
    w = LiveWorld()
    w.advance_to(0.0)
    assert w.advance_to(0.05) == 5  # a late period runs the steps that are due
    assert w.sim.time_s == pytest.approx(0.05)


def test_releases_summed_as_a_periodic_thread_does_keep_the_world_on_its_grid() -> None:
    """Release times are sums of periods (o2ca2.runtime.periodic): from 300.1 s their rounding
    error reached a step's due margin at the 550th 20 ms release; every call still runs two
    steps, so the camera tick stays on a release."""
    w = LiveWorld()
    release_s = 300.1
    w.advance_to(release_s)
    runs = []
    for _ in range(600):
        release_s += 0.02
        runs.append(w.advance_to(release_s))
    assert runs == [2] * 600
    assert w.stamp() == pytest.approx(release_s, abs=1e-6)


def test_a_stalled_host_drops_steps_and_lowers_the_real_time_factor() -> None:
    w = LiveWorld()
    w.advance_to(0.0)
    assert w.advance_to(1.0) == MAX_CATCH_UP_STEPS
    assert w.lagging_steps == 100 - MAX_CATCH_UP_STEPS
    assert w.stamp() == pytest.approx(1.0)  # stamps stay on the clock
    assert w.real_time_factor() == pytest.approx(0.1)


def test_pause_holds_simulated_time_and_resume_continues_without_a_jump() -> None:
    w = LiveWorld()
    for k in range(21):
        w.advance_to(0.01 * k)
    w.paused = True
    for k in range(1, 51):
        w.advance_to(0.2 + 0.01 * k)
    assert w.sim.time_s == pytest.approx(0.2)
    w.paused = False
    w.advance_to(0.71)
    assert w.sim.time_s == pytest.approx(0.21)
    assert w.stamp() == pytest.approx(0.71)


def test_reset_keeps_frame_numbers_growing_and_rejects_bad_poses() -> None:
    w = LiveWorld()
    w.advance_to(0.0)
    w.advance_to(0.1)
    n = w.frame("forward").number
    with pytest.raises(ValueError, match="outside the tank"):
        w.reset(eta=(5.0, 0.0, 0.6, 0.0, 0.0, 0.0))
    assert w.sim.time_s == pytest.approx(0.1)
    w.reset(seed=3, eta=(0.5, 0.0, 0.6, 0.0, 0.0, math.pi / 2))
    assert w.sim.time_s == 0.0 and w.sim.params.seed == 3
    w.advance_to(5.0)
    assert w.frame("forward").number == n + 1
    assert w.stamp() == pytest.approx(5.0)
