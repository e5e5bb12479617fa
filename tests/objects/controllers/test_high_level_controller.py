"""The high-level controller object through its generated stub, with test doubles of its peers."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pytest

import o2ca2
from idl.common.types import Odometry, Pose, TimeStamp
from idl.controllers.high_level_controller import (
    Behaviour,
    HighLevelControllerStub,
    HighLevelState,
    InvalidCommand,
    InvalidWallBand,
)
from idl.sensors.target_tracking import TargetState, TargetVector
from o2ca2.testing import check_object, memory_system
from objects.controllers.high_level_controller import HighLevelController

PERIOD_S = 0.03


@dataclass
class FakeLocalization:
    pose: Pose = field(default_factory=lambda: Pose(z=0.6))
    valid: bool = True

    def odometry(self) -> Odometry:
        return Odometry(stamp=TimeStamp(time_s=o2ca2.clock.now()), pose=self.pose, valid=self.valid)


@dataclass
class FakeTarget:
    detected: bool = True
    f_x: float = 0.5
    f_y: float = 0.2
    fv_x: float = 0.0
    fv_y: float = 0.0
    down: bool = False

    def target(self) -> TargetState:
        if self.down:
            raise o2ca2.Unavailable("target_tracking", "target", "went away")
        return TargetState(
            stamp=TimeStamp(time_s=o2ca2.clock.now()),
            detected=self.detected,
            position=TargetVector(f_x=self.f_x, f_y=self.f_y),
            velocity=TargetVector(f_x=self.fv_x, f_y=self.fv_y),
        )


@dataclass
class FakeSonql:
    action: float
    calls: list[tuple[float, float, bool, float]] = field(default_factory=list)

    forgotten_at: list[int] = field(default_factory=list)  # len(calls) at each forget_episode

    def new_sample(
        self, position: float, velocity: float, detected: bool, executed: float
    ) -> float:
        self.calls.append((position, velocity, detected, executed))
        return self.action

    def forget_episode(self) -> None:
        self.forgotten_at.append(len(self.calls))


@dataclass
class FakeLowLevel:
    setpoints: list[tuple[float, float, float]] = field(default_factory=list)

    def set_setpoint(self, surge: float, heave: float, yaw: float) -> None:
        self.setpoints.append((surge, heave, yaw))


@dataclass
class Rig:
    stub: HighLevelControllerStub
    loc: FakeLocalization
    target: FakeTarget
    low: FakeLowLevel
    sonql_x: FakeSonql
    sonql_yaw: FakeSonql

    def wait(self, predicate: Callable[[HighLevelState], bool], timeout_s: float = 2.0) -> Any:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            state = self.stub.state()
            if state.step > 0 and predicate(state):
                return state
            time.sleep(PERIOD_S / 2)
        raise AssertionError(f"condition not reached; last state {self.stub.state()}")

    def next_state(self) -> HighLevelState:
        first = self.stub.state().step
        return self.wait(lambda s: s.step >= first + 2)


@pytest.fixture
def rig() -> Any:
    loc, target, low = FakeLocalization(), FakeTarget(), FakeLowLevel()
    sx, syaw = FakeSonql(0.5), FakeSonql(-0.25)
    with memory_system() as h:
        obj = HighLevelController(loc, target, low, sx, syaw)
        stub = h.serve_and_connect(obj, "high_level", HighLevelControllerStub, period_s=PERIOD_S)
        yield Rig(stub, loc, target, low, sx, syaw)


def test_check_object() -> None:
    obj = HighLevelController(
        FakeLocalization(), FakeTarget(), FakeLowLevel(), FakeSonql(0.0), FakeSonql(0.0)
    )
    assert check_object(obj) == []


def test_target_following_uses_the_sonql_actions(rig: Rig) -> None:
    state = rig.next_state()
    assert state.target_following.activation == 1.0
    assert state.target_recovery.activation == 0.0
    assert state.wall_avoidance.activation == 0.0  # robot at the centre
    assert state.coordinated.surge == pytest.approx(0.5)
    assert state.coordinated.yaw == pytest.approx(-0.25)
    assert state.setpoint.surge == pytest.approx(0.5 * 0.3)
    assert state.setpoint.yaw == pytest.approx(-0.25 * 0.3)
    assert state.setpoint.heave == pytest.approx(0.0)  # at the hold depth
    assert rig.low.setpoints[-1] == pytest.approx((0.15, 0.0, -0.075))
    # the learners are told the state of their DOF and the action executed at the previous step
    position, velocity, detected, executed = rig.sonql_x.calls[-1]
    assert (position, velocity, detected) == (0.5, 0.0, True)
    assert executed == pytest.approx(0.5)
    assert rig.sonql_yaw.calls[-1][0] == 0.2 and rig.sonql_yaw.calls[-1][3] == pytest.approx(-0.25)
    assert state.reward_yaw == 1.0 and state.reward_x == -1.0  # Fig. 7.3 bands


def test_lost_target_turns_towards_where_it_was_seen(rig: Rig) -> None:
    rig.target.f_y = -0.4
    rig.next_state()
    rig.target.detected = False
    state = rig.wait(lambda s: not s.target_detected)
    assert state.target_recovery.activation == 1.0
    assert state.target_following.activation == 0.0
    assert state.coordinated.yaw == pytest.approx(-0.8)
    assert state.setpoint.yaw == pytest.approx(-0.8 * 0.3)
    assert rig.sonql_x.calls[-1][2] is False  # learners know the target is not seen


def test_wall_avoidance_dominates_near_the_wall(rig: Rig) -> None:
    rig.loc.pose = Pose(x=1.9, y=0.0, z=0.6, yaw=0.0)  # 0.35 m from the wall, facing it
    state = rig.wait(lambda s: s.wall_avoidance.activation == 1.0)
    assert state.wall_distance == pytest.approx(0.35)
    assert state.coordinated.surge == pytest.approx(-1.0)  # competitive: back off
    assert state.target_following.activation == 1.0


def test_the_wall_band_is_set_through_the_service(rig: Rig) -> None:
    rig.loc.pose = Pose(x=1.6, y=0.0, z=0.6, yaw=0.0)  # 0.65 m from the wall
    state = rig.wait(lambda s: s.wall_avoidance.activation > 0.0)
    assert (state.wall_t_min, state.wall_t_max) == (0.5, 0.8)
    assert state.wall_avoidance.activation == pytest.approx(0.5)
    rig.stub.set_wall_band(0.35, 0.6)
    state = rig.wait(lambda s: s.wall_t_max == 0.6)
    assert state.wall_t_min == 0.35
    assert state.wall_avoidance.activation == 0.0  # beyond the narrower band
    rig.loc.pose = Pose(x=1.8, y=0.0, z=0.6, yaw=0.0)  # 0.45 m from the wall
    state = rig.wait(lambda s: s.wall_avoidance.activation > 0.0)
    assert state.wall_avoidance.activation == pytest.approx(0.6)


@pytest.mark.parametrize(
    ("t_min_m", "t_max_m", "reason"),
    [(0.8, 0.5, "t_min_m < t_max_m"), (-0.1, 0.5, "0 <= t_min_m"), (0.5, 3.0, "tank_radius_m"),
     (math.nan, 0.8, "got nan")],
)  # fmt: skip
def test_an_invalid_wall_band_is_refused_and_the_band_kept(
    rig: Rig, t_min_m: float, t_max_m: float, reason: str
) -> None:
    with pytest.raises(InvalidWallBand) as caught:
        rig.stub.set_wall_band(t_min_m, t_max_m)
    assert reason in caught.value.reason
    state = rig.next_state()
    assert (state.wall_t_min, state.wall_t_max) == (0.5, 0.8)


def test_teleoperation_overrides_and_releases(rig: Rig) -> None:
    rig.stub.teleoperate(-0.6, 0.3)
    state = rig.wait(lambda s: s.teleoperation.activation == 1.0)
    assert state.coordinated.surge == pytest.approx(-0.6)
    assert state.coordinated.yaw == pytest.approx(0.3)
    rig.stub.release_teleoperation()
    state = rig.wait(lambda s: s.teleoperation.activation == 0.0)
    assert state.coordinated.surge == pytest.approx(0.5)
    with pytest.raises(InvalidCommand):
        rig.stub.teleoperate(1.5, 0.0)
    with pytest.raises(InvalidCommand):
        rig.stub.teleoperate(0.0, math.nan)


def test_disabled_behaviour_is_inactive(rig: Rig) -> None:
    rig.stub.disable_behaviour(Behaviour.BEHAVIOUR_TARGET_FOLLOWING)
    state = rig.wait(lambda s: not s.target_following.enabled)
    assert state.target_following.activation == 0.0 and state.coordinated.activation == 0.0
    rig.stub.enable_behaviour(Behaviour.BEHAVIOUR_TARGET_FOLLOWING)
    rig.wait(lambda s: s.target_following.activation == 1.0)


def test_disabled_controller_sends_zero_once(rig: Rig) -> None:
    rig.next_state()
    rig.stub.disable_controller()
    state = rig.wait(lambda s: not s.controller_enabled)
    rig.next_state()
    count = len(rig.low.setpoints)
    assert rig.low.setpoints[-1] == (0.0, 0.0, 0.0)
    rig.next_state()
    assert len(rig.low.setpoints) == count
    assert state.setpoint.surge == 0.0
    rig.stub.enable_controller()
    rig.wait(lambda s: s.controller_enabled)
    rig.next_state()
    assert rig.low.setpoints[-1][0] == pytest.approx(0.15)


def test_a_disabled_controller_asks_no_learner_and_both_forget_their_episode_on_enable(
    rig: Rig,
) -> None:
    rig.next_state()
    rig.stub.disable_controller()
    rig.wait(lambda s: not s.controller_enabled)
    rig.next_state()
    asked = len(rig.sonql_x.calls), len(rig.sonql_yaw.calls)
    state = rig.next_state()
    assert (len(rig.sonql_x.calls), len(rig.sonql_yaw.calls)) == asked
    assert state.target_following.activation == 0.0
    assert rig.sonql_x.forgotten_at == rig.sonql_yaw.forgotten_at == []
    rig.stub.enable_controller()
    rig.wait(lambda s: s.controller_enabled and s.target_following.activation == 1.0)
    # each forgot its episode once, before it was asked again
    assert rig.sonql_x.forgotten_at == [asked[0]] and rig.sonql_yaw.forgotten_at == [asked[1]]
    assert len(rig.sonql_x.calls) > asked[0]
    rig.stub.enable_controller()  # already enabled: no new episode
    rig.next_state()
    assert len(rig.sonql_x.forgotten_at) == 1


def test_missing_sensors_make_behaviours_inactive_without_crashing(rig: Rig) -> None:
    rig.target.down = True
    rig.loc.valid = False
    state = rig.wait(lambda s: not s.target_available and not s.pose_valid)
    assert state.target_recovery.activation == 0.0
    assert state.target_following.activation == 0.0
    assert state.wall_avoidance.activation == 0.0
    assert state.setpoint.heave == 0.0
    assert "target_tracking" in state.detail and "invalid" in state.detail
    rig.target.down = False
    rig.loc.valid = True
    rig.wait(lambda s: s.target_following.activation == 1.0 and s.pose_valid)


def test_depth_hold(rig: Rig) -> None:
    rig.loc.pose = Pose(z=0.9)  # too deep: go up, limited to 0.1 m/s
    state = rig.wait(lambda s: s.pose.z == pytest.approx(0.9))
    assert state.setpoint.heave == pytest.approx(-0.1)
    rig.loc.pose = Pose(z=0.56)
    state = rig.wait(lambda s: s.pose.z == pytest.approx(0.56))
    assert state.setpoint.heave == pytest.approx(0.02)
