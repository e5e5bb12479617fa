"""The controllers read named vision peers from what they publish, never by calling them.

A localization and a target-tracking object (skeleton doubles that count the calls they get)
publish their ``state`` after every step on an in-memory system; the high-level and low-level
controllers, given those objects by *name*, must see the published values, judge them by their
stamps (a peer that stops publishing goes stale) and make no call on them.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import pytest

import o2ca2
from idl.common.types import Odometry, Pose, TimeStamp, Velocity
from idl.controllers.high_level_controller import HighLevelControllerStub
from idl.controllers.low_level_controller import LowLevelControllerStub, StopReason
from idl.controllers.sonql_behaviour import (
    SonqlBehaviourSkeleton,
    SonqlParameters,
    SonqlStatistics,
)
from idl.sensors.localization import LocalizationSkeleton, LocalizationState
from idl.sensors.target_tracking import TargetState, TargetTrackingSkeleton, TargetVector
from o2ca2.testing import memory_system
from objects.controllers.high_level_controller import HighLevelController
from objects.controllers.link import Feed
from objects.controllers.low_level_controller import LowLevelController

PERIOD_S = 0.03


class PublishingLocalization(LocalizationSkeleton):
    def __init__(self) -> None:
        self.calls = 0
        self.x_m = 0.5
        self._state = LocalizationState()

    def step(self, tick: o2ca2.Tick) -> None:
        self._state = LocalizationState(
            odometry=Odometry(
                stamp=TimeStamp(time_s=self.clock.now()),
                pose=Pose(x=self.x_m, z=0.6),
                velocity=Velocity(u=0.1),
                valid=True,
            )
        )

    def odometry(self) -> Odometry:
        self.calls += 1
        return self._state.odometry

    def last_state(self) -> LocalizationState:
        self.calls += 1
        return self._state

    def reset(self) -> None:
        self.calls += 1

    def state(self) -> LocalizationState:
        return self._state


class PublishingTarget(TargetTrackingSkeleton):
    def __init__(self) -> None:
        self.calls = 0
        self.f_x = 0.4
        self._state = TargetState()

    def step(self, tick: o2ca2.Tick) -> None:
        self._state = TargetState(
            stamp=TimeStamp(time_s=self.clock.now()),
            detected=True,
            position=TargetVector(f_x=self.f_x, f_y=0.1),
            velocity=TargetVector(f_x=0.2),
        )

    def target(self) -> TargetState:
        self.calls += 1
        return self._state

    def state(self) -> TargetState:
        return self._state


@dataclass
class FakeSonql:
    action: float

    def new_sample(
        self, position: float, velocity: float, detected: bool, executed: float
    ) -> float:
        return self.action


@dataclass
class FakeLowLevel:
    setpoints: list[tuple[float, float, float]] = field(default_factory=list)

    def set_setpoint(self, surge: float, heave: float, yaw: float) -> None:
        self.setpoints.append((surge, heave, yaw))


@dataclass
class FakeThruster:
    rpm: list[float] = field(default_factory=list)

    def set_velocity(self, rpm: float) -> None:
        self.rpm.append(rpm)


@dataclass
class DryLeak:
    def state(self) -> Any:
        return type("LeakState", (), {"leak": False})()


def wait_for(predicate: Callable[[], Any], timeout_s: float = 5.0) -> Any:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(PERIOD_S / 2)
    raise AssertionError("condition not reached")


@pytest.mark.timeout(60)
def test_high_level_controller_reads_published_state_and_notices_silence() -> None:
    loc, target = PublishingLocalization(), PublishingTarget()
    with memory_system() as h:
        vision = h.system()  # the vision computer: another system on the same bus
        vision.serve(loc, "localization", period_s=PERIOD_S)
        tracking = vision.serve(target, "target_tracking", period_s=PERIOD_S)
        hlc = HighLevelController(
            "localization", "target_tracking", FakeLowLevel(), FakeSonql(0.5), FakeSonql(0.0)
        )
        stub = h.serve_and_connect(hlc, "high_level", HighLevelControllerStub, period_s=PERIOD_S)
        state = wait_for(lambda: (s := stub.state()).target_detected and s.pose_valid and s)
        assert state.f_x == pytest.approx(0.4) and state.fv_x == pytest.approx(0.2)
        assert state.pose.x == pytest.approx(0.5)
        target.f_x, loc.x_m = -0.3, 0.7  # new published values reach the controller
        state = wait_for(lambda: (s := stub.state()).f_x == pytest.approx(-0.3) and s)
        wait_for(lambda: stub.state().pose.x == pytest.approx(0.7))
        tracking.stop()  # no more samples: the last one ages past sensor_max_age_s (0.5 s)
        state = wait_for(lambda: (s := stub.state()).pose_valid and not s.target_available and s)
        assert "target_tracking" in state.detail and "old" in state.detail
        assert loc.calls == 0 and target.calls == 0  # read from what they publish, never called


@pytest.mark.timeout(60)
def test_high_level_controller_without_samples_yet_keeps_stepping() -> None:
    with memory_system() as h:
        hlc = HighLevelController(
            "localization", "target_tracking", FakeLowLevel(), FakeSonql(0.5), FakeSonql(0.0)
        )
        stub = h.serve_and_connect(hlc, "high_level", HighLevelControllerStub, period_s=PERIOD_S)
        state = wait_for(lambda: (s := stub.state()).step >= 3 and s)
        assert not state.target_available and not state.pose_valid
        assert "no state received yet" in state.detail


@pytest.mark.timeout(60)
def test_low_level_controller_feedback_from_published_localization() -> None:
    loc = PublishingLocalization()
    thrusters = {name: FakeThruster() for name in ("x1", "x2", "z1", "z2")}
    with memory_system() as h:
        vision = h.system()
        served = vision.serve(loc, "localization", period_s=PERIOD_S)
        llc = LowLevelController("localization", DryLeak(), thrusters)
        stub = h.serve_and_connect(llc, "low_level", LowLevelControllerStub, period_s=PERIOD_S)
        state = wait_for(lambda: (s := stub.state()).feedback.u == pytest.approx(0.1) and s)
        assert state.stop_reason == StopReason.STOP_NONE
        served.stop()
        state = wait_for(
            lambda: (s := stub.state()).stop_reason == StopReason.STOP_LOCALIZATION_INVALID and s
        )
        assert "old" in state.detail
        assert loc.calls == 0


@pytest.mark.timeout(60)
def test_feed_keeps_every_sample_in_order_and_ignores_ready_clients() -> None:
    target = PublishingTarget()
    with memory_system() as h:
        h.serve(target, "target_tracking", period_s=PERIOD_S)
        stub = "idl.sensors.target_tracking:TargetTrackingStub"
        feed: Feed[Any] = Feed("target_tracking", "state", stub, keep=50, system=h.client)
        assert feed.latest() is None and "no state received yet" in feed.last_error
        wait_for(lambda: feed.received >= 5)
        samples = feed.drain()
        stamps = [s.stamp.time_s for s in samples]
        assert len(samples) >= 5 and stamps == sorted(stamps)
        assert feed.latest() is not None and feed.latest().position.f_x == pytest.approx(0.4)
        feed.close()
        count = feed.received
        time.sleep(5 * PERIOD_S)
        assert feed.received == count  # closed: no more samples
    assert not Feed(target, "state", "idl.sensors.target_tracking:TargetTrackingStub").watching


class HangingSonql(SonqlBehaviourSkeleton):
    """A SONQL object whose ``new_sample`` answers only after ``hang_s``."""

    def __init__(self, hang_s: float) -> None:
        self.hang_s = hang_s
        self.samples = 0

    def step(self, tick: o2ca2.Tick) -> None:
        pass

    def new_sample(
        self, position: float, velocity: float, detected: bool, executed: float
    ) -> float:
        self.samples += 1
        time.sleep(self.hang_s)
        return 0.0

    def get_parameters(self) -> SonqlParameters:
        return SonqlParameters()

    def set_parameters(self, parameters: SonqlParameters) -> None:
        pass

    def reset(self) -> None:
        pass

    def forget_episode(self) -> None:
        pass

    def save(self, path: str) -> None:
        pass

    def load(self, path: str) -> None:
        pass

    def policy_map(self, *args: Any) -> Any:
        raise NotImplementedError

    def statistics(self) -> SonqlStatistics:
        return SonqlStatistics()


@pytest.mark.timeout(60)
def test_a_hanging_learner_costs_at_most_the_steps_budget() -> None:
    """With a 0.2 s period the SONQL calls must end by 0.1 s after the release: the X learner's
    call times out, the yaw learner is then not called at all, and the set-point still goes."""
    low = FakeLowLevel()
    loc, target = PublishingLocalization(), PublishingTarget()
    with memory_system() as h:
        peers = h.system()
        peers.serve(loc, "localization", period_s=PERIOD_S)
        peers.serve(target, "target_tracking", period_s=PERIOD_S)
        peers.serve(HangingSonql(2.0), "sonql_x")
        yaw = HangingSonql(0.0)
        peers.serve(yaw, "sonql_yaw")
        hlc = HighLevelController("localization", "target_tracking", low, "sonql_x", "sonql_yaw")
        stub = h.serve_and_connect(hlc, "high_level", HighLevelControllerStub, period_s=0.2)
        state = wait_for(
            lambda: (s := stub.state()).target_detected and "sonql yaw" in s.detail and s,
            timeout_s=15.0,
        )
        assert "sonql x" in state.detail and "no time left" in state.detail
        assert state.target_following.activation == 0.0  # no action from the learners
        assert low.setpoints  # the set-point was still sent
        assert yaw.samples == 0


@pytest.mark.timeout(60)
def test_feed_wait_wakes_on_a_sample_and_keeps_its_arrival_time() -> None:
    target = PublishingTarget()
    with memory_system() as h:
        h.serve(target, "target_tracking", period_s=PERIOD_S)
        stub = "idl.sensors.target_tracking:TargetTrackingStub"
        feed: Feed[Any] = Feed("target_tracking", "state", stub, keep=50, system=h.client)
        assert feed.wait(5.0)  # returns as soon as a sample is queued
        wait_for(lambda: feed.received >= 3)
        samples = feed.drain_timed()
        assert samples and all(arrived >= s.stamp.time_s for s, arrived in samples)
        value, arrived = feed.latest_timed()
        assert value is not None and arrived >= value.stamp.time_s
        feed.close()


@pytest.mark.timeout(60)
def test_low_level_controller_applies_a_set_point_when_it_arrives() -> None:
    """A period of 30 s: only the set-point's own control step can drive the thrusters."""
    loc = PublishingLocalization()
    thrusters = {name: FakeThruster() for name in ("x1", "x2", "z1", "z2")}
    with memory_system() as h:
        vision = h.system()
        vision.serve(loc, "localization", period_s=PERIOD_S)
        llc = LowLevelController("localization", DryLeak(), thrusters)
        stub = h.serve_and_connect(llc, "low_level", LowLevelControllerStub, period_s=30.0)
        wait_for(lambda: llc._localization.feed.received > 0)  # feedback known
        wait_for(lambda: stub.state().stamp_s > 0)  # the first periodic step is over
        sent = len(thrusters["x1"].rpm)
        stub.set_setpoint(0.3, 0.0, 0.0)  # surge
        assert len(thrusters["x1"].rpm) == sent + 1  # sent before the call returned
        assert thrusters["x1"].rpm[-1] > 0 and thrusters["x2"].rpm[-1] > 0
        state = stub.state()
        assert state.setpoint.surge == pytest.approx(0.3) and state.surge.setpoint == 0.3


@pytest.mark.timeout(60)
def test_low_level_controller_waits_for_its_step_when_told_to() -> None:
    thrusters = {name: FakeThruster() for name in ("x1", "x2", "z1", "z2")}
    with memory_system() as h:
        llc = LowLevelController(PublishingLocalization(), DryLeak(), thrusters,
                                 step_on_setpoint=False)  # fmt: skip
        stub = h.serve_and_connect(llc, "low_level", LowLevelControllerStub, period_s=30.0)
        wait_for(lambda: stub.state().stamp_s > 0)  # the first periodic step is over
        sent = len(thrusters["x1"].rpm)
        stub.set_setpoint(0.3, 0.0, 0.0)
        assert len(thrusters["x1"].rpm) == sent


class UnchangedTarget(PublishingTarget):
    """Publishes one and the same measurement after every step."""

    def step(self, tick: o2ca2.Tick) -> None:
        if self._state.stamp.time_s == 0.0:
            super().step(tick)


@pytest.mark.timeout(60)
def test_feed_arrival_time_is_that_of_the_first_copy_of_a_value() -> None:
    with memory_system() as h:
        h.serve(UnchangedTarget(), "target_tracking", period_s=PERIOD_S)
        stub = "idl.sensors.target_tracking:TargetTrackingStub"
        feed: Feed[Any] = Feed("target_tracking", "state", stub, system=h.client)
        feed.latest()  # subscribes
        wait_for(lambda: feed.received >= 2)
        first = feed.latest_timed()
        wait_for(lambda: feed.received >= 6)  # the same value four more times
        assert feed.latest_timed()[1] == first[1]
        feed.close()
