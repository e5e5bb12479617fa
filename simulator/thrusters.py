"""The four URIS thrusters: servo speed loop, thrust, motor current, faults, allocation.

Thesis §6.1.2–§6.1.3: each thruster is a DC motor with a propeller, driven by a servo
amplifier that closes a speed loop on a tachodynamo and reports speed and current; 20 W,
10 N at 1500 rpm. X1, X2 push along ``x_R`` (surge, yaw), Z1, Z2 along ``z_R`` (heave, pitch).

Model (per thruster, speed ``n`` [rpm]):

* servo loop, first order: ``ṅ = (n_cmd − n)/τ_n``, integrated exactly over each step;
* thrust ``T = K_T n|n|`` with ``K_T`` giving 10 N at 1500 rpm, × ``reverse_efficiency``
  for ``n < 0``; positive thrust pushes along ``+x_R`` (X) or ``+z_R`` (Z, i.e. down);
* current ``I = I_0 + (I_full − I_0)(n/n_max)²``: load torque of a propeller grows with n²;
* faults: *blocked* propeller — rotor held at 0, the servo saturates at the stall current
  whenever the set-point is not 0, no thrust; *lost* propeller — rotor spins freely and fast
  (no load), current ≈ I_0, no thrust. Current reveals both (thesis §6.1.3).

Layout (positive offsets in {R}): X1 port ``y = −d``, X2 starboard ``y = +d``, Z1 forward
``x = +d``, Z2 aft ``x = −d``. Hence ``X = T_X1 + T_X2``, ``N = d (T_X1 − T_X2)``,
``Z = T_Z1 + T_Z2``, ``M = d (T_Z2 − T_Z1)``; no sway force and no roll moment.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numpy.typing import NDArray

from simulator.params import ThrusterParams

__all__ = ["THRUSTER_NAMES", "MotorReading", "PropellerFault", "ThrusterBank", "allocation_matrix"]

THRUSTER_NAMES: tuple[str, ...] = ("x1", "x2", "z1", "z2")
"""Order of thrusters in every array of this module."""


class PropellerFault(StrEnum):
    """Injectable propeller faults."""

    NONE = "none"
    BLOCKED = "blocked"
    LOST = "lost"


@dataclass(frozen=True)
class MotorReading:
    """What a servo unit reports: measured speed [rpm] and motor current [A]."""

    speed_rpm: float
    current_a: float


def allocation_matrix(lever_arm_m: float) -> NDArray:
    """``T_mat`` (6×4): generalized force ``τ = T_mat · thrusts`` for thrusts of X1, X2, Z1, Z2."""
    d = lever_arm_m
    return np.array(
        [
            [1.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 1.0],
            [0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, -d, d],
            [d, -d, 0.0, 0.0],
        ]
    )


class ThrusterBank:
    """State of the four thrusters; validated set-points in, thrust and readings out."""

    def __init__(self, params: ThrusterParams, rng: np.random.Generator) -> None:
        self.params = params
        self._rng = rng
        self.k_t = params.max_thrust_n / (params.max_speed_rpm / 60.0) ** 2  # [N/rps²]
        self.allocation = allocation_matrix(params.lever_arm_m)
        self.setpoint_rpm = np.zeros(4)
        self.speed_rpm = np.zeros(4)
        self.enabled = np.ones(4, dtype=bool)
        self.faults = [PropellerFault.NONE] * 4

    @staticmethod
    def index(name: str) -> int:
        """Index of thruster ``name`` (``x1``, ``x2``, ``z1``, ``z2``; case-insensitive)."""
        try:
            return THRUSTER_NAMES.index(name.lower())
        except ValueError:
            raise ValueError(
                f"unknown thruster {name!r}; expected one of {THRUSTER_NAMES}"
            ) from None

    def set_setpoint(self, name: str, rpm: float) -> None:
        """Set thruster ``name``'s speed set-point [rpm]; rejects NaN and |rpm| > max."""
        i = self.index(name)
        if not math.isfinite(rpm):
            raise ValueError(f"thruster {name}: set-point must be finite, got {rpm}")
        limit = self.params.max_speed_rpm
        if abs(rpm) > limit:
            raise ValueError(f"thruster {name}: set-point {rpm} rpm exceeds ±{limit} rpm")
        self.setpoint_rpm[i] = float(rpm)

    def set_enabled(self, name: str, enabled: bool) -> None:
        """Enable or disable a servo unit; a disabled one drives its motor to 0 rpm."""
        self.enabled[self.index(name)] = bool(enabled)

    def set_fault(self, name: str, fault: PropellerFault | str) -> None:
        """Inject (or clear with ``"none"``) a propeller fault."""
        self.faults[self.index(name)] = PropellerFault(fault)

    def advance(self, dt_s: float) -> None:
        """Advance the servo loops by ``dt_s`` [s] (exact first-order response)."""
        p = self.params
        for i in range(4):
            target = self.setpoint_rpm[i] if self.enabled[i] else 0.0
            fault = self.faults[i]
            if fault is PropellerFault.BLOCKED:
                self.speed_rpm[i] = 0.0
                continue
            tau = p.lost_propeller_time_constant_s if fault is PropellerFault.LOST else None
            alpha = 1.0 - math.exp(-dt_s / (tau or p.speed_time_constant_s))
            self.speed_rpm[i] += alpha * (target - self.speed_rpm[i])

    def thrusts_n(self) -> NDArray:
        """Thrust of each thruster [N] (0 with a blocked or lost propeller)."""
        rps = self.speed_rpm / 60.0
        t = self.k_t * rps * np.abs(rps)
        t = np.where(t < 0, t * self.params.reverse_efficiency, t)
        ok = np.array([f is PropellerFault.NONE for f in self.faults])
        return np.where(ok, t, 0.0)

    def generalized_force(self) -> NDArray:
        """``τ`` (6,) in {R} from the current thrusts."""
        return self.allocation @ self.thrusts_n()

    def true_current_a(self, i: int) -> float:
        """Noise-free motor current of thruster ``i`` [A]."""
        p = self.params
        fault = self.faults[i]
        target = self.setpoint_rpm[i] if self.enabled[i] else 0.0
        if fault is PropellerFault.BLOCKED:
            return p.stall_current_a if target != 0.0 else 0.0
        frac = (self.speed_rpm[i] / p.max_speed_rpm) ** 2
        load = 0.0 if fault is PropellerFault.LOST else p.full_load_current_a - p.no_load_current_a
        no_load = p.no_load_current_a * min(1.0, abs(self.speed_rpm[i]) / p.max_speed_rpm)
        return no_load + load * frac

    def read(self, name: str) -> MotorReading:
        """The servo unit's measured speed [rpm] and current [A], with measurement noise."""
        i = self.index(name)
        p = self.params
        speed = self.speed_rpm[i] + self._rng.normal(0.0, p.speed_noise_rpm)
        current = max(0.0, self.true_current_a(i) + self._rng.normal(0.0, p.current_noise_a))
        return MotorReading(speed_rpm=float(speed), current_a=float(current))
