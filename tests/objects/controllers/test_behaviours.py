"""Each behaviour's activation and action on crafted inputs (thesis §7.1)."""

from __future__ import annotations

import math

import pytest

from objects.controllers.behaviours import (
    Pose2D,
    TargetFollowing,
    TargetRecovery,
    Teleoperation,
    WallAvoidance,
)


def test_wall_activation_profile() -> None:
    wall = WallAvoidance(tank_radius_m=2.25, t_min_m=0.4, t_max_m=0.8)
    assert wall.activation(1.0) == 0.0
    assert wall.activation(0.8) == 0.0
    assert wall.activation(0.6) == pytest.approx(0.5)
    assert wall.activation(0.4) == 1.0
    assert wall.activation(-0.1) == 1.0
    assert wall.wall_distance_m(Pose2D(1.0, 0.0, 0.0)) == pytest.approx(1.25)


def test_wall_inactive_at_centre_and_without_pose() -> None:
    wall = WallAvoidance()
    assert wall.response(Pose2D(0.0, 0.0, 0.0)).activation == 0.0
    assert wall.response(None).activation == 0.0
    assert wall.response(Pose2D(2.0, 0.0, 0.0, valid=False)).activation == 0.0
    assert wall.response(Pose2D(math.nan, 0.0, 0.0)).activation == 0.0


def test_wall_facing_the_wall_backs_off() -> None:
    wall = WallAvoidance()
    response = wall.response(Pose2D(1.6, 0.0, 0.0))  # d_w = 0.65 m, heading +x towards the wall
    assert response.activation == pytest.approx(0.5)
    surge, heave, yaw = response.action
    assert surge == pytest.approx(-1.0)
    assert heave == 0.0 and yaw == pytest.approx(0.0, abs=1e-12)


def test_wall_facing_the_centre_goes_forward() -> None:
    response = WallAvoidance().response(Pose2D(0.0, 2.0, -math.pi / 2))  # at +y, heading -y
    assert response.activation == 1.0
    assert response.action == pytest.approx((1.0, 0.0, 0.0), abs=1e-12)


def test_wall_centre_to_starboard_turns_starboard() -> None:
    # robot at (0, -1.7) heading +x: the centre is along +y, i.e. 90° to starboard (y is starboard)
    response = WallAvoidance().response(Pose2D(0.0, -1.7, 0.0))
    surge, _, yaw = response.action
    assert surge == pytest.approx(0.0, abs=1e-12)
    assert yaw == pytest.approx(1.0)
    assert math.hypot(*response.action) == pytest.approx(1.0)


def test_teleoperation_freshness() -> None:
    teleop = Teleoperation(max_age_s=1.0)
    assert teleop.response(0.0).activation == 0.0
    teleop.command(0.5, -0.25, now_s=5.0)
    assert teleop.response(5.5).activation == 1.0
    assert teleop.response(5.5).action == (0.5, 0.0, -0.25)
    assert teleop.response(6.1).activation == 0.0
    teleop.command(1.0, 1.0, now_s=7.0)
    assert teleop.response(7.0).magnitude == pytest.approx(1.0)  # (1, 0, 1) normalized
    teleop.command(0.0, 0.0, now_s=7.1, active=False)
    assert teleop.response(7.1).activation == 0.0
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        teleop.command(1.5, 0.0, now_s=8.0)
    with pytest.raises(ValueError, match="finite"):
        teleop.command(math.nan, 0.0, now_s=8.0)


def test_target_recovery_turns_towards_last_seen_side() -> None:
    recovery = TargetRecovery()
    assert recovery.response(detected=False).action == (0.0, 0.0, 0.8)  # never seen: starboard
    recovery.observe(True, -0.6)
    assert recovery.response(detected=True).activation == 0.0
    recovery.observe(False, None)
    lost = recovery.response(detected=False)
    assert lost.activation == 1.0 and lost.action == (0.0, 0.0, -0.8)
    recovery.observe(True, 0.2)
    assert recovery.response(detected=False).action == (0.0, 0.0, 0.8)


def test_target_following_uses_the_two_sonql_actions() -> None:
    following = TargetFollowing()
    response = following.response(True, 0.4, -0.6)
    assert response.activation == 1.0 and response.action == pytest.approx((0.4, 0.0, -0.6))
    assert following.response(False, 0.4, -0.6).activation == 0.0
    assert following.response(True, None, 0.1).activation == 0.0
    assert following.response(True, math.nan, 0.1).activation == 0.0
    assert following.response(True, 1.0, 1.0).magnitude == pytest.approx(1.0)


def test_target_recovery_turns_to_where_the_target_is_now() -> None:
    """With a pose, the spin goes to the side where the last-seen target lies from the current
    pose: after wall avoidance turned the robot past it, the turn reverses (no limit cycle)."""
    recovery = TargetRecovery()
    # seen to starboard of a robot at (1.0, 0) heading +x: target estimated at about (1.7, 0.3)
    recovery.observe(True, 0.5, f_x=-0.25, pose=Pose2D(1.0, 0.0, 0.0))
    seen = recovery.last_seen_xy
    assert seen is not None and seen[0] > 1.5 and seen[1] > 0.0
    assert recovery.response(False, Pose2D(1.0, 0.0, 0.0)).action[2] == pytest.approx(0.8)
    # the robot was since turned to starboard past the target (heading +90°): turn to port
    turned = Pose2D(1.0, 0.0, math.radians(90.0))
    assert recovery.response(False, turned).action[2] == pytest.approx(-0.8)
    # without a pose: the side it left the image by (thesis wording)
    fresh = TargetRecovery()
    fresh.observe(True, 0.5)
    assert fresh.response(False, None).action[2] == pytest.approx(0.8)


def test_target_recovery_keeps_turning_once_the_last_seen_point_is_empty() -> None:
    recovery = TargetRecovery()
    recovery.observe(True, 0.0, f_x=0.0, pose=Pose2D(0.0, 0.0, 0.0))  # seen dead ahead
    behind = Pose2D(0.0, 0.0, math.radians(150.0))  # lost; the point is 150° to port
    assert recovery.response(False, behind).action[2] == pytest.approx(-0.8)
    facing = Pose2D(0.0, 0.0, math.radians(-10.0))  # turned past it: the target is not there
    assert recovery.response(False, facing).action[2] == pytest.approx(-0.8)
    past = Pose2D(0.0, 0.0, math.radians(-40.0))  # keeps the direction (sweeps the tank)
    assert recovery.response(False, past).action[2] == pytest.approx(-0.8)
    recovery.observe(True, 0.3, f_x=0.0, pose=past)  # found again: a new decision next time
    assert recovery.response(False, past).action[2] == pytest.approx(0.8)
