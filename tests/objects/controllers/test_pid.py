"""PID maths against hand-computed sequences, anti-windup and online gain changes."""

from __future__ import annotations

import math

import pytest

from objects.controllers.pid import Pid, PidGains


def test_hand_computed_sequence() -> None:
    pid = Pid(PidGains(kp=2.0, ki=1.0, kd=0.5), dt=0.1)
    # k=0: e=1.0  P=2.0  I=0.10  D=0            -> 2.10
    # k=1: e=0.5  P=1.0  I=0.15  D=0.5*-0.5/0.1 -> -1.35
    # k=2: e=0.2  P=0.4  I=0.17  D=0.5*-0.3/0.1 -> -0.93
    outputs = [pid.update(1.0, y) for y in (0.0, 0.5, 0.8)]
    assert outputs == pytest.approx([2.10, -1.35, -0.93])
    state = pid.state
    assert state.error == pytest.approx(0.2)
    assert state.integral == pytest.approx(0.17)
    assert state.d_term == pytest.approx(-1.5)
    assert not state.saturated


def test_feed_forward_adds_gain_times_setpoint() -> None:
    pid = Pid(PidGains(kp=1.0, kff=10.0), dt=0.1)
    assert pid.update(0.3, 0.3) == pytest.approx(3.0)


def test_output_saturation_and_integral_freeze() -> None:
    pid = Pid(PidGains(kp=1.0, ki=10.0, u_max=1.0), dt=0.1)
    for _ in range(50):
        assert pid.update(5.0, 0.0) == pytest.approx(1.0)
    assert pid.state.saturated
    assert pid.state.integral == pytest.approx(0.0)  # never integrated while saturated
    # error reverses: the output leaves saturation at once (no wound-up integral to unwind)
    assert pid.update(0.0, 0.5) < 0.0


def test_integral_clamp() -> None:
    pid = Pid(PidGains(kp=0.0, ki=1.0, i_max=0.25), dt=0.1)
    for _ in range(100):
        pid.update(1.0, 0.0)
    assert pid.state.integral == pytest.approx(0.25)


def test_external_saturation_blocks_integration_in_that_direction_only() -> None:
    pid = Pid(PidGains(kp=0.0, ki=1.0), dt=0.1)
    pid.update(1.0, 0.0, saturated_high=True)
    assert pid.state.integral == 0.0
    pid.update(0.0, 1.0, saturated_high=True)  # negative error unwinds even when high-saturated
    assert pid.state.integral == pytest.approx(-0.1)
    pid.update(0.0, 1.0, saturated_low=True)
    assert pid.state.integral == pytest.approx(-0.1)


def test_gain_change_keeps_integral_bumpless_and_reset_clears() -> None:
    pid = Pid(PidGains(kp=1.0, ki=1.0), dt=0.1)
    for _ in range(5):
        pid.update(1.0, 0.0)
    before = pid.state.integral
    pid.gains = PidGains(kp=1.0, ki=5.0)
    assert pid.state.integral == pytest.approx(before)
    pid.gains = PidGains(kp=1.0, ki=5.0, i_max=0.1)
    assert pid.state.integral == pytest.approx(0.1)
    pid.reset()
    assert pid.state.integral == 0.0
    assert pid.update(1.0, 1.0) == 0.0


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_inputs_rejected(bad: float) -> None:
    pid = Pid(PidGains(kp=1.0), dt=0.1)
    with pytest.raises(ValueError, match="finite"):
        pid.update(bad, 0.0)
    with pytest.raises(ValueError, match="finite"):
        pid.update(0.0, bad)


def test_bad_gains_rejected() -> None:
    with pytest.raises(ValueError, match="kp"):
        PidGains(kp=math.nan)
    with pytest.raises(ValueError, match="u_max"):
        PidGains(kp=1.0, u_max=0.0)
    with pytest.raises(ValueError, match="dt"):
        Pid(PidGains(kp=1.0), dt=0.0)


def test_closed_loop_first_order_plant_reaches_setpoint() -> None:
    """PI on m·dv/dt = u - c·v converges with zero steady-state error."""
    m, c, dt = 43.5, 3.0, 0.1
    pid = Pid(PidGains(kp=60.0, ki=30.0, u_max=20.0), dt=dt)
    v = 0.0
    for _ in range(300):
        u = pid.update(0.3, v)
        for _ in range(10):
            v += (u - c * v) / m * dt / 10
    assert v == pytest.approx(0.3, abs=1e-3)
