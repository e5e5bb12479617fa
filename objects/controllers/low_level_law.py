"""The low-level control law of URIS (thesis §6.4.2), independent of any object or transport.

Every 0.1 s: four velocity PIDs (surge, heave, pitch, yaw), fed back from the localization's body
velocity estimate, produce a wrench (surge and heave forces [N], pitch and yaw torques [N·m]) that
is superposed and allocated to the four thrusters (:mod:`objects.controllers.allocation`). The
pitch set-point is always 0.

Safety (issue 5), in order of precedence, each reported as the :class:`StopReason` of the step:

* ``water_leak``: a leak alarm stops the thrusters; the stop is latched until
  :meth:`LowLevelLaw.reset` (the object calls it when it is re-enabled) with no sensor wet;
* ``localization_invalid`` / ``localization_unreachable``: no usable velocity → thrusters
  stopped and the PIDs reset (thesis §6.3.4: "the vehicle is stopped");
* expired set-points are not a stop: set-points older than ``setpoint_max_age_s`` count as zero
  and the PIDs actively brake the vehicle to rest (``LowLevelStep.setpoints_expired``).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from objects.controllers.allocation import Allocation, Geometry, ThrusterModel, Wrench, allocate
from objects.controllers.pid import Pid, PidGains, PidState
from objects.controllers.watchdog import SetpointWatchdog

__all__ = [
    "CONTROLLED_DOFS",
    "DEFAULT_GAINS",
    "BodyVelocity",
    "LowLevelLaw",
    "LowLevelStep",
    "StopReason",
]

CONTROLLED_DOFS: tuple[str, ...] = ("surge", "heave", "pitch", "yaw")

# Tuned on the default simulator (benchmarks/low_level_control.py documents how): feed-forward
# close to the linearized drag at the nominal speed, PI on the error, no derivative (the velocity
# estimate is already a differentiated, filtered signal).
DEFAULT_GAINS: Mapping[str, PidGains] = {
    "surge": PidGains(kp=60.0, ki=10.0, kd=0.0, kff=10.0, u_max=20.0, i_max=10.0),
    "heave": PidGains(kp=30.0, ki=30.0, kd=0.0, kff=10.0, u_max=16.0, i_max=8.0),
    "pitch": PidGains(kp=1.0, ki=0.0, kd=0.0, kff=0.0, u_max=1.0, i_max=1.0),
    "yaw": PidGains(kp=0.6, ki=0.6, kd=0.0, kff=0.4, u_max=3.6, i_max=1.5),
}


class StopReason(enum.StrEnum):
    """Why the thrusters are (or are not) being driven this step."""

    NONE = "none"  # running normally (set-points may still have expired: see LowLevelStep)
    DISABLED = "disabled"
    WATER_LEAK = "water_leak"
    LOCALIZATION_INVALID = "localization_invalid"
    LOCALIZATION_UNREACHABLE = "localization_unreachable"


@dataclass(frozen=True)
class BodyVelocity:
    """Body-frame velocities from localization: surge, heave [m/s]; pitch, yaw rates [rad/s]."""

    surge_mps: float
    heave_mps: float
    pitch_radps: float
    yaw_radps: float
    valid: bool = True

    def usable(self) -> bool:
        values = (self.surge_mps, self.heave_mps, self.pitch_radps, self.yaw_radps)
        return self.valid and all(math.isfinite(v) for v in values)

    def of(self, dof: str) -> float:
        return {
            "surge": self.surge_mps,
            "heave": self.heave_mps,
            "pitch": self.pitch_radps,
            "yaw": self.yaw_radps,
        }[dof]


@dataclass(frozen=True)
class LowLevelStep:
    """Result of one step: thruster speeds [rpm] to send, and everything worth publishing."""

    rpm: dict[str, float]
    stop_reason: StopReason
    setpoints: dict[str, float]  # the set-points applied (zeros when expired) [m/s, rad/s]
    setpoints_expired: bool
    setpoint_age_s: float
    pids: dict[str, PidState]
    allocation: Allocation | None  # None when stopped
    time_s: float = 0.0
    notes: tuple[str, ...] = field(default_factory=tuple)


class LowLevelLaw:
    """Four PIDs + allocation + safety; call :meth:`step` once per period ``dt_s`` [s]."""

    def __init__(
        self,
        dt_s: float = 0.1,
        gains: Mapping[str, PidGains] | None = None,
        geometry: Geometry | None = None,
        model: ThrusterModel | None = None,
        setpoint_max_age_s: float = 1.0,
    ) -> None:
        gains = dict(DEFAULT_GAINS if gains is None else gains)
        missing = set(CONTROLLED_DOFS) - set(gains)
        if missing:
            raise ValueError(f"LowLevelLaw: gains missing for {sorted(missing)}")
        self.dt_s = dt_s
        self.geometry = geometry or Geometry()
        self.model = model or ThrusterModel()
        self.pids = {dof: Pid(gains[dof], dt_s) for dof in CONTROLLED_DOFS}
        self.watchdog = SetpointWatchdog(3, setpoint_max_age_s)  # surge, heave, yaw
        self._leak_latched = False
        self._saturated_high: frozenset[str] = frozenset()
        self._saturated_low: frozenset[str] = frozenset()

    @property
    def leak_latched(self) -> bool:
        return self._leak_latched

    def set_setpoints(
        self, surge_mps: float, heave_mps: float, yaw_radps: float, now_s: float
    ) -> None:
        """New velocity set-points [m/s, m/s, rad/s] received at ``now_s`` [s]."""
        self.watchdog.set((surge_mps, heave_mps, yaw_radps), now_s)

    def set_period(self, dt_s: float) -> None:
        """Use a new sample time [s] in every PID (the period the object is really served at)."""
        if dt_s != self.dt_s:
            for pid in self.pids.values():
                pid.dt = dt_s
            self.dt_s = dt_s

    def set_gains(self, dof: str, gains: PidGains) -> None:
        if dof not in self.pids:
            raise ValueError(
                f"LowLevelLaw.set_gains: unknown DOF {dof!r}, expected {CONTROLLED_DOFS}"
            )
        self.pids[dof].gains = gains

    def reset(self) -> None:
        """Reset the PIDs, forget set-points, and clear a latched leak stop (if dry again)."""
        for pid in self.pids.values():
            pid.reset()
        self.watchdog.clear()
        self._leak_latched = False
        self._saturated_high = self._saturated_low = frozenset()

    def stopped(self, reason: StopReason, now_s: float) -> LowLevelStep:
        """A step that drives nothing: zero rpm, PIDs reset (used for disabled and every stop)."""
        for pid in self.pids.values():
            pid.reset()
        self._saturated_high = self._saturated_low = frozenset()
        watched = self.watchdog.read(now_s)
        return LowLevelStep(
            rpm={"x1": 0.0, "x2": 0.0, "z1": 0.0, "z2": 0.0},
            stop_reason=reason,
            setpoints=_setpoint_dict(watched.values),
            setpoints_expired=watched.stale,
            setpoint_age_s=watched.age_s,
            pids={dof: pid.state for dof, pid in self.pids.items()},
            allocation=None,
            time_s=now_s,
        )

    def step(self, now_s: float, velocity: BodyVelocity | None, leak: bool) -> LowLevelStep:
        """One control period. ``velocity`` None means localization did not answer."""
        if leak:
            self._leak_latched = True
        if self._leak_latched:
            return self.stopped(StopReason.WATER_LEAK, now_s)
        if velocity is None:
            return self.stopped(StopReason.LOCALIZATION_UNREACHABLE, now_s)
        if not velocity.usable():
            return self.stopped(StopReason.LOCALIZATION_INVALID, now_s)
        watched = self.watchdog.read(now_s)
        setpoints = _setpoint_dict(watched.values)
        outputs = {
            dof: self.pids[dof].update(
                setpoints[dof],
                velocity.of(dof),
                saturated_high=dof in self._saturated_high,
                saturated_low=dof in self._saturated_low,
            )
            for dof in CONTROLLED_DOFS
        }
        result = allocate(
            Wrench(
                surge_n=outputs["surge"],
                heave_n=outputs["heave"],
                pitch_nm=outputs["pitch"],
                yaw_nm=outputs["yaw"],
            ),
            self.geometry,
            self.model,
        )
        self._saturated_high, self._saturated_low = result.saturated_high, result.saturated_low
        return LowLevelStep(
            rpm=dict(result.rpm),
            stop_reason=StopReason.NONE,
            setpoints=setpoints,
            setpoints_expired=watched.stale,
            setpoint_age_s=watched.age_s,
            pids={dof: pid.state for dof, pid in self.pids.items()},
            allocation=result,
            time_s=now_s,
        )


def _setpoint_dict(values: tuple[float, ...]) -> dict[str, float]:
    surge, heave, yaw = values
    return {"surge": surge, "heave": heave, "pitch": 0.0, "yaw": yaw}
