"""The low-level controller object of URIS (thesis §6.4.2): periodic thread at 0.1 s.

Each step reads the water-leak sensors and the localization's body velocity, runs the control law
of :mod:`objects.controllers.low_level_law` (four velocity PIDs, superposition, allocation,
safety) and sends the four thruster speeds. Set-points come from the high-level controller through
:meth:`LowLevelController.set_setpoint`; the pitch set-point is always 0.

A new set-point is applied at once (``step_on_setpoint``): the call runs a control step before
it returns, so the thrusters get it without waiting up to a period for the next periodic step
(the in-process loop of the learning experiments applies it in the same tick). The PIDs
integrate over the time really elapsed since the previous control step, and a periodic step
that comes less than half a period after one is skipped, so the high-level controller's 0.3 s
set-points re-phase the 0.1 s control steps instead of adding to them. Every ``report_every``
set-points the log gets how long each waited before it was applied, how long the control
step took until the thrusters had their speeds and how old its velocity feedback was
(docs/results/target-following-deployed.md); the four thruster calls are made concurrently
(``parallel_thrusters``).

Safety, as reported in ``state.stop_reason`` (and by a ``control_stopped`` / ``control_resumed``
notification whenever it changes):

* ``STOP_WATER_LEAK``: any wet sensor stops the thrusters; latched until ``enable_control``;
* ``STOP_LOCALIZATION_INVALID``: localization reports an invalid estimate, or one older than
  ``localization_max_age_s``; ``STOP_LOCALIZATION_UNREACHABLE``: it does not answer;
* ``STOP_DISABLED``: after ``disable_control`` the thrusters are set to 0 once and left alone
  (the supervision console may then drive them directly);
* expired set-points (older than ``setpoint_max_age_s``) are not a stop: they count as zero, so
  the PIDs brake the vehicle to rest.

Peers (names are constructor parameters): ``localization`` (any object whose ``odometry()`` returns
a ``common::Odometry``-shaped value: ``valid``, ``stamp.time_s`` and body ``velocity`` u, v, w,
p, q, r), ``water_leakage`` and ``thruster_x1`` … ``thruster_z2``. A localization given by name
is read from its published ``state`` (:class:`~objects.controllers.peer_readers.Peer`: the newest
estimate, judged by its time stamp), so the 0.1 s step never waits for the vision computer; the
onboard peers (leak sensors, thrusters) are called, and connected in ``on_start``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import o2ca2
from idl.actuators.thruster import DriverUnavailable, OutOfRange, ThrusterStub
from idl.common.types import Velocity, VelocitySetpoint
from idl.controllers.low_level_controller import (
    ControlDof,
    InvalidGains,
    InvalidSetpoint,
    LowLevelControllerSkeleton,
    LowLevelState,
    PidSettings,
    PidVariables,
    StopReason,
)
from idl.sensors.water_leakage import LeakSensorsUnavailable, WaterLeakageStub
from objects.controllers.allocation import THRUSTERS
from objects.controllers.latency import LatencyLog
from objects.controllers.link import Link, LinkDown
from objects.controllers.low_level_law import BodyVelocity, LowLevelLaw, LowLevelStep
from objects.controllers.low_level_law import StopReason as LawStop
from objects.controllers.peer_readers import localization_peer
from objects.controllers.pid import PidGains, PidState

__all__ = ["LOCALIZATION_STUB", "LowLevelController"]

LOCALIZATION_STUB = "idl.sensors.localization:LocalizationStub"
"""Where the vision engineer's generated localization stub lives (resolved on first use)."""

_DOFS = {
    ControlDof.DOF_SURGE: "surge",
    ControlDof.DOF_HEAVE: "heave",
    ControlDof.DOF_PITCH: "pitch",
    ControlDof.DOF_YAW: "yaw",
}
_STOPS = {
    LawStop.NONE: StopReason.STOP_NONE,
    LawStop.DISABLED: StopReason.STOP_DISABLED,
    LawStop.WATER_LEAK: StopReason.STOP_WATER_LEAK,
    LawStop.LOCALIZATION_INVALID: StopReason.STOP_LOCALIZATION_INVALID,
    LawStop.LOCALIZATION_UNREACHABLE: StopReason.STOP_LOCALIZATION_UNREACHABLE,
}


class LowLevelController(LowLevelControllerSkeleton):
    """Velocity control of surge, heave, pitch and yaw on the four URIS thrusters."""

    def __init__(
        self,
        localization: str | Any = "localization",
        water_leakage: str | Any = "water_leakage",
        thrusters: Mapping[str, str | Any] | None = None,
        *,
        gains: Mapping[str, Mapping[str, float]] | None = None,
        setpoint_max_age_s: float = 1.0,
        localization_max_age_s: float = 0.5,
        max_surge_mps: float = 1.0,
        max_heave_mps: float = 1.0,
        max_yaw_radps: float = 2.0,
        localization_stub: str = LOCALIZATION_STUB,
        step_on_setpoint: bool = True,
        parallel_thrusters: bool = True,
        report_every: int = 100,
    ) -> None:
        custom = {dof: PidGains(**values) for dof, values in (gains or {}).items()}
        self._law = LowLevelLaw(setpoint_max_age_s=setpoint_max_age_s)  # dt set by each tick
        for dof, value in custom.items():
            self._law.set_gains(dof, value)
        self._localization = localization_peer(localization, localization_stub, self)
        self._leak: Link[Any] = Link(water_leakage, WaterLeakageStub, owner=self)
        names = dict(thrusters or {name: f"thruster_{name}" for name in THRUSTERS})
        if set(names) != set(THRUSTERS):
            raise ValueError(f"LowLevelController.thrusters: need keys {THRUSTERS}, got {names}")
        self._thrusters: dict[str, Link[Any]] = {
            name: Link(names[name], ThrusterStub, owner=self) for name in THRUSTERS
        }
        self._localization_max_age_s = localization_max_age_s
        self._limits = {"surge": max_surge_mps, "heave": max_heave_mps, "yaw": max_yaw_radps}
        self._enabled = True
        self._zero_pending = False
        self._last_reason = StopReason.STOP_NONE
        self._state = LowLevelState(control_enabled=True)
        self._step_on_setpoint = step_on_setpoint
        self._period_s = self._law.dt_s  # the periodic thread's, once it has ticked [s]
        self._last_control_s: float | None = None  # o2ca2 clock of the last control step [s]
        self._setpoint_at: float | None = None  # arrival of a set-point not yet applied [s]
        self._feedback_age_s = math.nan  # age of the velocity the last step used [s]
        self._latency = LatencyLog(report_every, "set-points")
        self._pool = (  # threads inherit the priority of the thread that starts them
            ThreadPoolExecutor(len(THRUSTERS) - 1, thread_name_prefix="llc-thruster")
            if parallel_thrusters
            else None
        )

    # ------------------------------------------------------------------ lifecycle

    def on_start(self) -> None:
        self._leak.get_or_none()  # connect now, not in the first 0.1 s step
        self._localization.read([])  # (subscribes)
        self._send({name: 0.0 for name in THRUSTERS})

    def on_stop(self) -> None:
        self._send({name: 0.0 for name in THRUSTERS})
        self._localization.close()
        if self._pool is not None:
            self._pool.shutdown(wait=False)

    def on_disable(self) -> None:
        """Meta-service ``disable`` (if the runtime calls this hook): stop the thrusters now,
        since a disabled object's periodic thread no longer runs."""
        self._send({name: 0.0 for name in THRUSTERS})
        self._law.reset()

    def on_enable(self) -> None:
        self._law.reset()

    # ------------------------------------------------------------------ periodic thread

    def step(self, tick: o2ca2.Tick) -> None:
        self._period_s = tick.period_s
        now = self.clock.now()
        if not self._enabled:
            details: list[str] = []
            result = self._law.stopped(LawStop.DISABLED, now)
            if self._zero_pending:
                details += self._send(result.rpm)
                self._zero_pending = False
            self._last_control_s = None
            self._finish(result, None, details)
            return
        if self._last_control_s is not None and now - self._last_control_s < 0.5 * tick.period_s:
            return  # a set-point's control step ran just now
        self._control(now)

    def _control(self, now: float) -> None:
        """One control step at ``now`` [s]: the PIDs over the time since the previous one."""
        last, self._last_control_s = self._last_control_s, now
        dt = self._period_s if last is None else now - last
        self._law.set_period(min(max(dt, 0.1 * self._period_s), 2.0 * self._period_s))
        details: list[str] = []
        leak = self._read_leak(details)
        velocity = self._read_velocity(now, details)
        result = self._law.step(now, velocity, leak)
        details += self._send(result.rpm)
        if self._setpoint_at is not None:
            self._latency.log(
                {
                    "wait": now - self._setpoint_at,
                    "thrusters": self.clock.now() - now,
                    "feedback": self._feedback_age_s,
                },
                self.log,
                self.object_name,
            )
            self._setpoint_at = None
        self._finish(result, velocity, details)

    # ------------------------------------------------------------------ requests thread

    def set_setpoint(self, surge: float, heave: float, yaw: float) -> None:
        for name, value in (("surge", surge), ("heave", heave), ("yaw", yaw)):
            limit = self._limits[name]
            if not math.isfinite(value) or abs(value) > limit:
                raise InvalidSetpoint(field=name, value=value, limit=limit)
        now = self.clock.now()
        self._law.set_setpoints(surge, heave, yaw, now)
        self._setpoint_at = now
        if self._step_on_setpoint and self._enabled and self._o2ca2_served():
            self._control(now)

    def _o2ca2_served(self) -> bool:
        """True when the object is served (its periodic thread runs): only then does a
        set-point run a control step (an object driven by hand steps when told)."""
        return getattr(self, "_o2ca2_servant", None) is not None

    def get_gains(self, dof: ControlDof) -> PidSettings:
        g = self._law.pids[_DOFS[ControlDof(dof)]].gains
        return PidSettings(kp=g.kp, ki=g.ki, kd=g.kd, kff=g.kff, u_max=g.u_max, i_max=g.i_max)

    def set_gains(self, dof: ControlDof, gains: PidSettings) -> None:
        try:
            new = PidGains(
                kp=gains.kp,
                ki=gains.ki,
                kd=gains.kd,
                kff=gains.kff,
                u_max=gains.u_max,
                i_max=gains.i_max,
            )
        except ValueError as exc:
            raise InvalidGains(reason=str(exc)) from None
        name = _DOFS[ControlDof(dof)]
        self._law.set_gains(name, new)
        self.log.info("%s gains set to %s", name, new)

    def set_setpoint_max_age(self, age_s: float) -> None:
        try:
            self._law.watchdog.max_age_s = age_s
        except ValueError as exc:
            raise InvalidGains(reason=str(exc)) from None

    def enable_control(self) -> None:
        if not self._enabled:
            self._law.reset()
        elif self._law.leak_latched:
            self._law.reset()  # re-latched at the next step if a sensor is still wet
        self._enabled = True

    def disable_control(self) -> None:
        if self._enabled:
            self._zero_pending = True
        self._enabled = False

    def state(self) -> LowLevelState:
        return self._state

    # ------------------------------------------------------------------ internals

    def _read_leak(self, details: list[str]) -> bool:
        try:
            return bool(self._leak.call("state").leak)
        except (LinkDown, LeakSensorsUnavailable) as exc:
            details.append(f"water leakage unreadable: {exc}")
            return False

    def _read_velocity(self, now: float, details: list[str]) -> BodyVelocity | None:
        odometry = self._localization.read(details)
        if odometry is None:
            return None
        try:
            nu = odometry.velocity
            age = now - float(odometry.stamp.time_s)
        except (AttributeError, TypeError, ValueError) as exc:
            details.append(f"localization: unexpected odometry ({exc})")
            return None
        self._feedback_age_s = age
        valid = bool(odometry.valid) and age <= self._localization_max_age_s
        if not odometry.valid:
            details.append("localization reports an invalid estimate")
        elif not valid:
            details.append(f"localization estimate is {age:.2f} s old")
        return BodyVelocity(float(nu.u), float(nu.w), float(nu.q), float(nu.r), valid=valid)

    def _send(self, rpm: Mapping[str, float]) -> list[str]:
        """Send the four speeds, concurrently when ``parallel_thrusters`` (each call waits for
        its thruster, which waits for its motor driver: 4 × 3 round trips one after another
        otherwise); the problems, in thruster order."""
        items = list(self._thrusters.items())
        if self._pool is None:
            return [p for name, link in items if (p := _set_velocity(name, link, rpm[name]))]
        futures = [self._pool.submit(_set_velocity, n, link, rpm[n]) for n, link in items[1:]]
        first = _set_velocity(items[0][0], items[0][1], rpm[items[0][0]])
        return [p for p in [first, *(f.result() for f in futures)] if p]

    def _finish(
        self, result: LowLevelStep, velocity: BodyVelocity | None, details: list[str]
    ) -> None:
        reason = _STOPS[result.stop_reason]
        if reason != self._last_reason:
            if reason == StopReason.STOP_NONE:
                self.notify("control_resumed", f"{self.object_name}: thrusters driven again")
            else:
                self.notify(
                    "control_stopped",
                    f"{self.object_name}: thrusters stopped ({result.stop_reason.value})"
                    + (f": {details[0]}" if details else ""),
                    reason=result.stop_reason.value,
                )
            self._last_reason = reason
        sp = result.setpoints
        feedback = (
            Velocity(
                u=velocity.surge_mps,
                w=velocity.heave_mps,
                q=velocity.pitch_radps,
                r=velocity.yaw_radps,
            )
            if velocity is not None and velocity.usable()
            else Velocity()
        )
        self._state = LowLevelState(
            control_enabled=self._enabled,
            stop_reason=reason,
            detail="; ".join(details),
            setpoint=VelocitySetpoint(surge=sp["surge"], heave=sp["heave"], yaw=sp["yaw"]),
            setpoint_expired=result.setpoints_expired,
            setpoint_age_s=result.setpoint_age_s,
            feedback=feedback,
            surge=_variables(result.pids["surge"]),
            heave=_variables(result.pids["heave"]),
            pitch=_variables(result.pids["pitch"]),
            yaw=_variables(result.pids["yaw"]),
            rpm_x1=result.rpm["x1"],
            rpm_x2=result.rpm["x2"],
            rpm_z1=result.rpm["z1"],
            rpm_z2=result.rpm["z2"],
            stamp_s=result.time_s,
        )


def _set_velocity(name: str, link: Link[Any], rpm: float) -> str:
    """Send one thruster its speed; "" or the problem."""
    try:
        link.call("set_velocity", rpm)
    except (LinkDown, DriverUnavailable, OutOfRange) as exc:
        return f"thruster {name}: {exc}"
    return ""


def _variables(state: PidState) -> PidVariables:
    return PidVariables(
        setpoint=state.setpoint,
        measurement=state.measurement,
        error=state.error,
        p_term=state.p_term,
        integral=state.integral,
        d_term=state.d_term,
        output=state.output,
        saturated=state.saturated,
    )
