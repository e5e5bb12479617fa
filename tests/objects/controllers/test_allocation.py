"""Thrust allocation to X1, X2, Z1, Z2 for each DOF, saturation and the propeller map."""

from __future__ import annotations

import math

import pytest

from objects.controllers.allocation import Geometry, ThrusterModel, Wrench, allocate


def test_model_limits_match_uris() -> None:
    model = ThrusterModel()
    assert model.max_forward_n == pytest.approx(10.0)  # 10 N at 1500 rpm (thesis §6.1.2)
    assert model.max_reverse_n == pytest.approx(8.0)
    assert model.rpm_for_thrust(10.0) == pytest.approx(1500.0)
    assert model.rpm_for_thrust(-8.0) == pytest.approx(-1500.0)
    assert model.rpm_for_thrust(0.0) == 0.0
    for thrust in (-7.0, -0.5, 0.3, 2.5, 9.9):
        assert model.thrust_for_rpm(model.rpm_for_thrust(thrust)) == pytest.approx(thrust)


def test_surge_only_drives_both_x_thrusters_equally() -> None:
    result = allocate(Wrench(surge_n=4.0))
    assert result.thrust_n == pytest.approx({"x1": 2.0, "x2": 2.0, "z1": 0.0, "z2": 0.0})
    assert result.rpm["x1"] == pytest.approx(60 * math.sqrt(2.0 / 0.016))


def test_yaw_only_is_a_differential_of_the_x_pair() -> None:
    result = allocate(Wrench(yaw_nm=0.8), Geometry(x_lever_m=0.2))
    # +yaw (to starboard) needs the port thruster X1 forward, the starboard X2 backward
    assert result.thrust_n == pytest.approx({"x1": 2.0, "x2": -2.0, "z1": 0.0, "z2": 0.0})


def test_heave_only_drives_both_z_thrusters_equally() -> None:
    result = allocate(Wrench(heave_n=-3.0))
    assert result.thrust_n == pytest.approx({"x1": 0.0, "x2": 0.0, "z1": -1.5, "z2": -1.5})


def test_pitch_only_is_a_differential_of_the_z_pair() -> None:
    result = allocate(Wrench(pitch_nm=0.4), Geometry(z_lever_m=0.2))
    # +pitch (bow up) pushes the stern down (Z2 +) and the bow up (Z1 -)
    assert result.thrust_n == pytest.approx({"x1": 0.0, "x2": 0.0, "z1": -1.0, "z2": 1.0})


def test_superposition_and_achieved_wrench() -> None:
    demand = Wrench(surge_n=3.0, heave_n=1.0, pitch_nm=0.1, yaw_nm=-0.2)
    result = allocate(demand)
    assert result.achieved.surge_n == pytest.approx(3.0)
    assert result.achieved.heave_n == pytest.approx(1.0)
    assert result.achieved.pitch_nm == pytest.approx(0.1)
    assert result.achieved.yaw_nm == pytest.approx(-0.2)
    assert result.scale_x == result.scale_z == 1.0
    assert not result.saturated_high and not result.saturated_low


def test_saturation_scales_the_pair_keeping_direction() -> None:
    result = allocate(Wrench(surge_n=30.0, yaw_nm=2.0))  # x1 = 20 N wanted, limit 10 N
    assert result.scale_x == pytest.approx(0.5)
    assert result.thrust_n["x1"] == pytest.approx(10.0)
    assert result.thrust_n["x2"] == pytest.approx(5.0)
    assert result.achieved.yaw_nm / result.achieved.surge_n == pytest.approx(2.0 / 30.0)
    assert result.saturated_high == {"surge", "yaw"}
    assert result.scale_z == 1.0


def test_reverse_limit_is_lower() -> None:
    result = allocate(Wrench(heave_n=-20.0))
    assert result.thrust_n["z1"] == pytest.approx(-8.0)
    assert result.rpm["z1"] == pytest.approx(-1500.0)
    assert result.saturated_low == {"heave"}


def test_non_finite_demand_rejected() -> None:
    with pytest.raises(ValueError, match="surge_n"):
        allocate(Wrench(surge_n=math.nan))
