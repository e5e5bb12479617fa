"""The high-level controller object of URIS (thesis §6.4.2, §7.1): periodic thread at 0.3 s.

Each step:

1. reads localization (pose, depth) and target tracking (f_x, f_y, fv_x, fv_y);
2. sends each SONQL behaviour object (X DOF and yaw DOF) the new state of its DOF and the action
   the coordinator really executed at the previous step, and gets the target-following actions;
3. runs the behaviour layer (:mod:`objects.controllers.behaviour_layer`): wall avoidance,
   teleoperation, target recovery, target following, three HHCNs with k = 2, rescaling;
4. sends the surge, heave (depth hold) and yaw set-points to the low-level controller;
5. publishes every behaviour's response, the coordinated response and what it saw (``state``).

Localization and target tracking are read from what they publish after each of their steps
(:class:`~objects.controllers.peer_readers.Peer`: the newest sample, judged by its time stamp),
so a step waits only for the calls that must be answered: the two SONQL objects and the
set-point. Those calls are bounded so that a step ends within its period even when a peer hangs:
the SONQL calls must be answered by ``sonql_budget`` of the period after the step's release
(else that DOF's action is missing and target following is inactive this step), the set-point
by ``setpoint_budget``. Every ``report_every`` steps the log gets the ages of the sensor data
the steps used (``target``, ``pose``: since the frame's exposure), how old they were when they
reached this object (``target_received``, ``pose_received``), how old the target measurement
was when the set-point left (``setpoint``), and the steps' durations (the deployed system's
timing, docs/results/target-following-deployed.md).

Missing or invalid data makes the affected behaviours inactive and is listed in
``state.detail``; the controller itself never stops stepping. When disabled it sends zero
set-points once and then nothing (the low-level controller's watchdog keeps them at zero), and
asks no SONQL object (none would learn from an action that is not executed; target following is
inactive meanwhile); when enabled again, both learners forget their episode first (the robot
may have been moved meanwhile: no learning sample links across).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from typing import Any

import o2ca2
from idl.common.types import Pose, VelocitySetpoint
from idl.controllers.high_level_controller import (
    Behaviour,
    HighLevelControllerSkeleton,
    HighLevelState,
    InvalidCommand,
    InvalidWallBand,
    ResponseReport,
)
from idl.controllers.low_level_controller import InvalidSetpoint, LowLevelControllerStub
from idl.controllers.sonql_behaviour import SonqlBehaviourStub
from objects.controllers.behaviour_layer import BehaviourLayer, LayerConfig, TargetObservation
from objects.controllers.coordination import Response
from objects.controllers.latency import LatencyLog
from objects.controllers.link import Link, LinkDown
from objects.controllers.peer_readers import (
    localization_peer,
    read_pose,
    read_target,
    target_peer,
)
from objects.controllers.rewards import X_REWARD, YAW_REWARD

__all__ = ["LOCALIZATION_STUB", "TARGET_TRACKING_STUB", "HighLevelController"]

MIN_CALL_S = 0.005
"""A call is not started with less time than this left in the step [s]."""
MAX_CALL_S = 0.2
"""Longest wait for one reply [s] (the IDL timeout of the SONQL and set-point operations)."""

LOCALIZATION_STUB = "idl.sensors.localization:LocalizationStub"
TARGET_TRACKING_STUB = "idl.sensors.target_tracking:TargetTrackingStub"

_BEHAVIOURS = {
    Behaviour.BEHAVIOUR_WALL_AVOIDANCE: "wall_avoidance",
    Behaviour.BEHAVIOUR_TELEOPERATION: "teleoperation",
    Behaviour.BEHAVIOUR_TARGET_RECOVERY: "target_recovery",
    Behaviour.BEHAVIOUR_TARGET_FOLLOWING: "target_following",
}


class HighLevelController(HighLevelControllerSkeleton):
    """Behaviour-based control of the target-following task with hybrid coordination."""

    def __init__(
        self,
        localization: str | Any = "localization",
        target_tracking: str | Any = "target_tracking",
        low_level: str | Any = "low_level_controller",
        sonql_x: str | Any = "sonql_x",
        sonql_yaw: str | Any = "sonql_yaw",
        *,
        layer: Mapping[str, float] | None = None,
        sensor_max_age_s: float = 0.5,
        report_every: int = 100,
        sonql_budget: float = 0.5,
        setpoint_budget: float = 0.8,
        localization_stub: str = LOCALIZATION_STUB,
        target_tracking_stub: str = TARGET_TRACKING_STUB,
    ) -> None:
        self._layer = BehaviourLayer(LayerConfig(**(layer or {})))
        self._localization = localization_peer(localization, localization_stub, self)
        self._target = target_peer(target_tracking, target_tracking_stub, self)
        self._low_level: Link[Any] = Link(low_level, LowLevelControllerStub, owner=self)
        self._sonql = {
            "x": Link(sonql_x, SonqlBehaviourStub, owner=self),
            "yaw": Link(sonql_yaw, SonqlBehaviourStub, owner=self),
        }
        self._max_age_s = sensor_max_age_s
        if not 0.0 < sonql_budget <= setpoint_budget < 1.0:
            raise ValueError(
                "HighLevelController: need 0 < sonql_budget <= setpoint_budget < 1,"
                f" got {sonql_budget}, {setpoint_budget}"
            )
        self._budgets = (sonql_budget, setpoint_budget)
        self._deadlines = (math.inf, math.inf)  # this step's, on the o2ca2 clock [s]
        self._enabled = True
        self._zero_pending = False
        self._forget_pending = False  # the learners forget their episode at the next step
        self._steps = 0
        self._state = HighLevelState(
            controller_enabled=True,
            wall_t_min=self._layer.wall.t_min_m,
            wall_t_max=self._layer.wall.t_max_m,
        )
        self._timing = LatencyLog(report_every)
        self._sent_at = math.nan  # when this step's set-point left [s, o2ca2 clock]

    # ------------------------------------------------------------------ periodic thread

    def step(self, tick: o2ca2.Tick) -> None:
        t0 = time.perf_counter()
        now = self.clock.now()
        start = tick.scheduled_s if math.isfinite(tick.scheduled_s) else now
        self._deadlines = (
            start + self._budgets[0] * tick.period_s,
            start + self._budgets[1] * tick.period_s,
        )
        details: list[str] = []
        ages: dict[str, float] = {}
        self._sent_at = math.nan
        pose = read_pose(self._localization, now, self._max_age_s, details)
        target = read_target(self._target, now, self._max_age_s, details, ages)
        actions = self._sonql_actions(target, details)
        result = self._layer.step(
            now,
            pose.pose if pose else None,
            pose.depth_m if pose else None,
            target,
            actions,
        )
        setpoint = VelocitySetpoint(
            surge=result.surge_mps, heave=result.heave_mps, yaw=result.yaw_radps
        )
        if self._enabled:
            self._send(setpoint, details)
        elif self._zero_pending:
            self._send(VelocitySetpoint(), details)
            self._zero_pending = False
        self._steps += 1
        detected = target is not None and target.usable
        pose_ok = pose is not None and pose.pose.usable
        self._state = HighLevelState(
            controller_enabled=self._enabled,
            step=self._steps,
            stamp_s=now,
            **{name: _report(r, result.enabled[name]) for name, r in result.responses.items()},
            coordinated=_report(result.final, True),
            setpoint=setpoint if self._enabled else VelocitySetpoint(),
            target_available=target is not None,
            target_detected=detected,
            f_x=target.f_x if target else 0.0,
            f_y=target.f_y if target else 0.0,
            fv_x=target.fv_x if target else 0.0,
            fv_y=target.fv_y if target else 0.0,
            reward_x=X_REWARD(target.f_x if target else None, detected),
            reward_yaw=YAW_REWARD(target.f_y if target else None, detected),
            pose_valid=pose_ok,
            pose=(
                Pose(
                    x=pose.pose.x_m,
                    y=pose.pose.y_m,
                    z=pose.depth_m,
                    roll=pose.roll_rad,
                    pitch=pose.pitch_rad,
                    yaw=pose.pose.yaw_rad,
                )
                if pose is not None and pose_ok
                else Pose()
            ),
            wall_distance=result.wall_distance_m or 0.0,
            wall_t_min=self._layer.wall.t_min_m,
            wall_t_max=self._layer.wall.t_max_m,
            detail="; ".join(details),
        )
        self._deadlines = (math.inf, math.inf)  # calls outside a step are not bounded
        if pose is not None:
            ages["pose"] = pose.age_s
            ages["pose_received"] = pose.age_s - (now - self._localization.arrived_s)
        if "target" in ages:
            ages["target_received"] = ages["target"] - (now - self._target.arrived_s)
            ages["setpoint"] = ages["target"] + (self._sent_at - now)
        ages["step"] = time.perf_counter() - t0
        self._timing.log(ages, self.log, self.object_name)

    def on_stop(self) -> None:
        self._localization.close()
        self._target.close()

    def on_disable(self) -> None:
        """Meta-service ``disable`` (if the runtime calls this hook): zero set-points now."""
        self._send(VelocitySetpoint(), [])

    # ------------------------------------------------------------------ requests thread

    def enable_controller(self) -> None:
        if not self._enabled:
            self._forget_pending = True
        self._enabled = True

    def disable_controller(self) -> None:
        if self._enabled:
            self._zero_pending = True
        self._enabled = False

    def enable_behaviour(self, behaviour: Behaviour) -> None:
        self._layer.set_enabled(_BEHAVIOURS[Behaviour(behaviour)], True)

    def disable_behaviour(self, behaviour: Behaviour) -> None:
        self._layer.set_enabled(_BEHAVIOURS[Behaviour(behaviour)], False)

    def teleoperate(self, surge: float, yaw: float) -> None:
        for name, value in (("surge", surge), ("yaw", yaw)):
            if not (math.isfinite(value) and -1.0 <= value <= 1.0):
                raise InvalidCommand(field=name, value=value)
        self._layer.teleoperation.command(surge, yaw, self.clock.now())

    def release_teleoperation(self) -> None:
        self._layer.teleoperation.command(0.0, 0.0, self.clock.now(), active=False)

    def set_following_dofs(self, surge: bool, yaw: bool) -> None:
        self._layer.following_dofs = (bool(surge), bool(yaw))

    def set_wall_band(self, t_min_m: float, t_max_m: float) -> None:
        try:  # WallAvoidance's rule (0 <= t_min < t_max <= tank radius) also refuses NaN
            self._layer.set_wall_band(t_min_m, t_max_m)
        except ValueError as exc:
            raise InvalidWallBand(t_min_m=t_min_m, t_max_m=t_max_m, reason=str(exc)) from None

    def state(self) -> HighLevelState:
        return self._state

    # ------------------------------------------------------------------ internals

    def _sonql_actions(
        self, target: TargetObservation | None, details: list[str]
    ) -> tuple[float, float] | None:
        """Ask both SONQL objects; None when the target is unknown or a learner fails."""
        if target is None:
            return None
        if not self._layer.enabled["target_following"] or not self._enabled:
            return None
        if self._forget_pending:
            self._forget_episodes(details)
        detected = target.usable
        executed_x, _, executed_yaw = self._layer.last_action
        samples = {
            "x": (target.f_x, target.fv_x, executed_x),
            "yaw": (target.f_y, target.fv_y, executed_yaw),
        }
        actions: dict[str, float] = {}
        for dof, (position, velocity, executed) in samples.items():
            if not detected:
                position, velocity = 0.0, 0.0
            answered, value = self._ask(dof, details, "new_sample", position, velocity,
                                        detected, executed)  # fmt: skip
            if answered and math.isfinite(float(value)):
                actions[dof] = max(-1.0, min(1.0, float(value)))
        if not detected or len(actions) != 2:
            return None
        return actions["x"], actions["yaw"]

    def _forget_episodes(self, details: list[str]) -> None:
        """Both learners start a new episode (after the controller was disabled); retried at
        the next step for a learner that did not answer."""
        answers = [self._ask(dof, details, "forget_episode")[0] for dof in self._sonql]
        self._forget_pending = not all(answers)

    def _ask(self, dof: str, details: list[str], operation: str, *args: Any) -> tuple[bool, Any]:
        """Call ``operation`` on ``dof``'s learner within this step's SONQL budget: (answered,
        result); a failure or no time left is noted in ``details``."""
        link = self._sonql[dof]
        timeout = self._time_left(self._deadlines[0], link)
        if timeout is None:
            details.append(f"sonql {dof}: no time left in this step for {operation}")
            return False, None
        try:
            return True, link.call(operation, *args, timeout_s=timeout)
        except (LinkDown, o2ca2.IdlException) as exc:
            details.append(f"sonql {dof}: {exc}")
            return False, None

    def _time_left(self, deadline_s: float, link: Link[Any]) -> float | None:
        """The timeout [s] for a call on ``link`` that must end by ``deadline_s`` (None: no time
        left). A test double (not a stub) takes no timeout and is always called."""
        if not link.timed:
            return MAX_CALL_S
        left = deadline_s - self.clock.now()
        return None if left < MIN_CALL_S else min(left, MAX_CALL_S)

    def _send(self, setpoint: VelocitySetpoint, details: list[str]) -> None:
        timeout = self._time_left(self._deadlines[1], self._low_level)
        if timeout is None:
            details.append("low-level controller: no time left in this step for the set-point")
            return
        self._sent_at = self.clock.now()
        try:
            self._low_level.call(
                "set_setpoint", setpoint.surge, setpoint.heave, setpoint.yaw, timeout_s=timeout
            )
        except (LinkDown, InvalidSetpoint) as exc:
            details.append(f"low-level controller: {exc}")


def _report(response: Response, enabled: bool) -> ResponseReport:
    surge, heave, yaw = response.action
    return ResponseReport(
        activation=response.activation, surge=surge, heave=heave, yaw=yaw, enabled=enabled
    )
