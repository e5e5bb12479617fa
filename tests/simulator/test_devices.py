"""Thrusters (servo, current, faults), leak inputs, target scenarios, and rejection of bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulator import LEAK_SENSOR_NAMES, Simulator


def settle(sim: Simulator, name: str, rpm: float) -> tuple[float, float]:
    sim.set_thruster(name, rpm)
    sim.run_for(1.5)
    readings = [sim.read_thruster(name) for _ in range(50)]
    return (
        float(np.mean([r.speed_rpm for r in readings])),
        float(np.mean([r.current_a for r in readings])),
    )


def test_servo_is_first_order_with_documented_time_constant() -> None:
    sim = Simulator()
    sim.set_thruster("z1", 1000)
    sim.run_for(sim.params.thrusters.speed_time_constant_s)
    assert sim.ground_truth().speed_rpm[2] == pytest.approx(1000 * (1 - math.exp(-1)), rel=1e-6)


def test_current_reveals_blocked_and_lost_propellers() -> None:
    p = Simulator().params.thrusters
    speed, normal = settle(Simulator(), "x1", 1500)
    assert speed == pytest.approx(1500, abs=3) and normal == pytest.approx(
        p.full_load_current_a, abs=0.01
    )
    sim = Simulator()
    sim.inject_fault("x1", "blocked")
    speed, blocked = settle(sim, "x1", 1500)
    assert abs(speed) < 3 and blocked > 2 * normal
    assert sim.ground_truth().thrust_n[0] == 0.0
    sim = Simulator()
    sim.inject_fault("x1", "lost")
    speed, lost = settle(sim, "x1", 1500)
    assert speed == pytest.approx(1500, abs=3) and lost < 0.3 * normal
    assert sim.ground_truth().thrust_n[0] == 0.0 and sim.ground_truth().nu[0] == 0.0
    sim.inject_fault("x1", "none")
    sim.run_for(1.0)
    assert sim.ground_truth().thrust_n[0] == pytest.approx(10.0)


def test_disabled_thruster_stops() -> None:
    sim = Simulator()
    sim.set_thruster("x2", -1200)
    sim.thrusters.set_enabled("x2", False)
    sim.run_for(1.0)
    assert abs(sim.ground_truth().speed_rpm[1]) < 1.0


@pytest.mark.parametrize(
    ("name", "rpm", "match"),
    [
        ("x1", math.nan, "finite"),
        ("x1", math.inf, "finite"),
        ("z2", 1500.5, "exceeds"),
        ("z2", -2000, "exceeds"),
        ("y1", 100, "unknown thruster"),
    ],
)
def test_bad_set_points_are_rejected_and_state_is_kept(name: str, rpm: float, match: str) -> None:
    sim = Simulator()
    sim.set_thruster("x1", 500)
    sim.set_thruster("z2", 400)
    before = sim.thrusters.setpoint_rpm.copy()
    with pytest.raises(ValueError, match=match):
        sim.set_thruster(name, rpm)
    assert np.array_equal(sim.thrusters.setpoint_rpm, before)
    sim.run_for(0.5)
    assert np.all(np.isfinite(sim.state))


def test_bad_faults_poses_and_durations_are_rejected() -> None:
    sim = Simulator()
    with pytest.raises(ValueError):
        sim.inject_fault("x1", "melted")
    with pytest.raises(ValueError, match="outside the tank"):
        sim.set_pose((3.0, 0.0, 0.6, 0, 0, 0))
    with pytest.raises(ValueError, match="finite"):
        sim.set_pose((0.0, math.nan, 0.6, 0, 0, 0))
    with pytest.raises(ValueError, match="duration"):
        sim.run_for(-1.0)
    assert sim.ground_truth().eta == pytest.approx((0, 0, 0.6, 0, 0, 0))


def test_leak_inputs() -> None:
    sim = Simulator()
    assert sim.leaks.states() == (False,) * 5 and len(LEAK_SENSOR_NAMES) == 5
    sim.leaks.inject("thruster_z1")
    assert sim.leaks.states() == (False, False, True, False, False)
    with pytest.raises(ValueError, match="unknown leak sensor"):
        sim.leaks.inject("battery")
    sim.leaks.clear()
    assert not any(sim.leaks.states())


def test_target_scenarios() -> None:
    sim = Simulator()
    sim.set_scenario("static", x=1.0, y=-0.5, z=0.7)
    sim.run_for(1.0)
    assert sim.ground_truth().target_m == pytest.approx((1.0, -0.5, 0.7))
    sim.set_scenario("moved", x=1.0, y=0.5, z=0.7, speed=0.2)
    sim.run_for(2.5)  # half way: 1 m at 0.2 m/s takes 5 s
    assert sim.ground_truth().target_m == pytest.approx((1.0, 0.0, 0.7), abs=1e-9)
    sim.run_for(3.0)
    assert sim.ground_truth().target_m == pytest.approx((1.0, 0.5, 0.7), abs=1e-9)
    sim.set_scenario("moved", x=0.0, y=1.0, z=0.5)
    assert sim.ground_truth().target_m == pytest.approx((0.0, 1.0, 0.5))
    sim.set_scenario("circle", radius=1.5, depth=0.6, speed=0.15)
    sim.run_for(10.0)
    x, y, z = sim.ground_truth().target_m
    assert math.hypot(x, y) == pytest.approx(1.5) and z == pytest.approx(0.6)
    assert math.atan2(y, x) == pytest.approx(1.0, abs=1e-6)  # 1.5 m at 0.15 m/s = 1 rad


@pytest.mark.parametrize(
    ("name", "kwargs", "match"),
    [
        ("spiral", {}, "unknown scenario"),
        ("static", {"x": 2.3, "y": 0.0, "z": 0.6}, "outside the tank"),
        ("static", {"x": math.nan, "y": 0.0, "z": 0.6}, "finite"),
        ("moved", {"x": 0.0, "y": 0.0}, "missing"),
        ("moved", {"x": 0.0, "y": 0.0, "z": 0.5, "speed": -1.0}, "speed"),
        ("circle", {"radius": 2.2}, "outside the tank"),
        ("circle", {"radius": 1.0, "colour": 1.0}, "unknown parameters"),
    ],
)
def test_bad_scenarios_are_rejected_and_target_is_kept(name: str, kwargs: dict, match: str) -> None:
    sim = Simulator()
    before = sim.ground_truth().target_m
    with pytest.raises(ValueError, match=match):
        sim.set_scenario(name, **kwargs)
    assert sim.ground_truth().target_m == before
    assert sim.target.scenario == "static"
