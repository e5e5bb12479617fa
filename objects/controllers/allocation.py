"""Thrust allocation for URIS: surge, heave, pitch and yaw demands → X1, X2, Z1, Z2 (thesis §6.1).

Frames and signs (body frame, x forward, y starboard, z down, as in thesis Fig. 6.2b):

* **X1** is the port horizontal thruster, **X2** the starboard one; positive thrust pushes the
  robot forward (+x).
* **Z1** is the forward (bow) vertical thruster, **Z2** the aft (stern) one; positive thrust pushes
  the robot down (+z).
* surge force X [N] (+ forward), heave force Z [N] (+ down), pitch torque M [N·m] (+ bow up),
  yaw torque N [N·m] (+ turning to starboard, i.e. clockwise seen from above).

With the lever arms d_x (X pair, half the distance between X1 and X2) and d_z (Z pair, half the
distance between Z1 and Z2) [m]::

    X = T_X1 + T_X2          N = d_x (T_X1 - T_X2)
    Z = T_Z1 + T_Z2          M = d_z (T_Z2 - T_Z1)

    T_X1 = X/2 + N/(2 d_x)   T_X2 = X/2 - N/(2 d_x)
    T_Z1 = Z/2 - M/(2 d_z)   T_Z2 = Z/2 + M/(2 d_z)

Thrust ↔ speed uses the quadratic propeller map of :class:`ThrusterModel`
(T = K_T n|n| forward, reverse thrust reduced by ``reverse_efficiency``); positive rpm gives
positive thrust. URIS: 10 N at 1500 rpm (thesis §6.1.2), so K_T = 10 N / (25 rps)² = 0.016 N/rps².

Saturation: each pair is solved independently. When a pair's thrusts exceed the thruster limits
([-max_reverse_n, max_forward_n]), both of its demands are scaled down by the same factor
s ∈ (0, 1], the largest that fits; the *direction* of the (force, torque) demand is kept. The result
reports, per DOF, whether the demand was cut in the positive or negative direction so that the PIDs
can stop integrating (anti-windup).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "THRUSTERS",
    "Allocation",
    "Geometry",
    "ThrusterModel",
    "Wrench",
    "allocate",
]

THRUSTERS: tuple[str, ...] = ("x1", "x2", "z1", "z2")


@dataclass(frozen=True)
class ThrusterModel:
    """Static propeller map of a thruster: K_T [N/rps²], reverse efficiency [-], max speed [rpm]."""

    kt_n_per_rps2: float = 0.016
    reverse_efficiency: float = 0.8
    max_rpm: float = 1500.0

    @property
    def max_forward_n(self) -> float:
        """Largest positive thrust [N] (at +max_rpm)."""
        return self.kt_n_per_rps2 * (self.max_rpm / 60.0) ** 2

    @property
    def max_reverse_n(self) -> float:
        """Largest negative thrust magnitude [N] (at -max_rpm)."""
        return self.max_forward_n * self.reverse_efficiency

    def rpm_for_thrust(self, thrust_n: float) -> float:
        """Propeller speed [rpm] that gives ``thrust_n`` [N] (clipped to ±max_rpm)."""
        if thrust_n >= 0.0:
            rps = math.sqrt(thrust_n / self.kt_n_per_rps2)
        else:
            rps = -math.sqrt(-thrust_n / (self.kt_n_per_rps2 * self.reverse_efficiency))
        return max(-self.max_rpm, min(self.max_rpm, 60.0 * rps))

    def thrust_for_rpm(self, rpm: float) -> float:
        """Thrust [N] at propeller speed ``rpm``."""
        rps = rpm / 60.0
        thrust = self.kt_n_per_rps2 * rps * abs(rps)
        return thrust if rpm >= 0.0 else thrust * self.reverse_efficiency


@dataclass(frozen=True)
class Geometry:
    """Lever arms [m]: d_x for the X1/X2 pair (yaw), d_z for the Z1/Z2 pair (pitch)."""

    x_lever_m: float = 0.20
    z_lever_m: float = 0.20

    def __post_init__(self) -> None:
        if not (self.x_lever_m > 0.0 and self.z_lever_m > 0.0):
            raise ValueError("Geometry: lever arms must be > 0 m")


@dataclass(frozen=True)
class Wrench:
    """Demanded generalized forces: surge [N], heave [N], pitch [N·m], yaw [N·m]."""

    surge_n: float = 0.0
    heave_n: float = 0.0
    pitch_nm: float = 0.0
    yaw_nm: float = 0.0


@dataclass(frozen=True)
class Allocation:
    """What :func:`allocate` returns.

    ``thrust_n`` and ``rpm`` are keyed by ``"x1"``, ``"x2"``, ``"z1"``, ``"z2"``; ``achieved`` is
    the wrench the thrusts really produce; ``saturated_high`` / ``saturated_low`` hold the DOF names
    (``"surge"``, ``"heave"``, ``"pitch"``, ``"yaw"``) cut in the positive / negative direction;
    ``scale_x`` / ``scale_z`` are the factors applied to each pair (1.0 = not saturated).
    """

    thrust_n: dict[str, float]
    rpm: dict[str, float]
    achieved: Wrench
    saturated_high: frozenset[str]
    saturated_low: frozenset[str]
    scale_x: float
    scale_z: float


def allocate(
    demand: Wrench, geometry: Geometry | None = None, model: ThrusterModel | None = None
) -> Allocation:
    """Allocate ``demand`` to the four thrusters, saturating each pair as described above."""
    geometry = geometry or Geometry()
    model = model or ThrusterModel()
    for name in ("surge_n", "heave_n", "pitch_nm", "yaw_nm"):
        if not math.isfinite(getattr(demand, name)):
            raise ValueError(f"allocate: demand.{name} must be finite")
    dx, dz = geometry.x_lever_m, geometry.z_lever_m
    x_common, x_diff = demand.surge_n / 2, demand.yaw_nm / (2 * dx)
    z_common, z_diff = demand.heave_n / 2, demand.pitch_nm / (2 * dz)
    x1, x2 = x_common + x_diff, x_common - x_diff
    z1, z2 = z_common - z_diff, z_common + z_diff
    scale_x = _pair_scale(x1, x2, model)
    scale_z = _pair_scale(z1, z2, model)
    thrust = {"x1": x1 * scale_x, "x2": x2 * scale_x, "z1": z1 * scale_z, "z2": z2 * scale_z}
    high: set[str] = set()
    low: set[str] = set()
    for scale, dofs in ((scale_x, ("surge", "yaw")), (scale_z, ("heave", "pitch"))):
        if scale < 1.0:
            for dof in dofs:
                value = _dof_value(demand, dof)
                if value > 0.0:
                    high.add(dof)
                elif value < 0.0:
                    low.add(dof)
    achieved = Wrench(
        surge_n=thrust["x1"] + thrust["x2"],
        heave_n=thrust["z1"] + thrust["z2"],
        pitch_nm=dz * (thrust["z2"] - thrust["z1"]),
        yaw_nm=dx * (thrust["x1"] - thrust["x2"]),
    )
    rpm = {name: model.rpm_for_thrust(value) for name, value in thrust.items()}
    return Allocation(
        thrust_n=thrust,
        rpm=rpm,
        achieved=achieved,
        saturated_high=frozenset(high),
        saturated_low=frozenset(low),
        scale_x=scale_x,
        scale_z=scale_z,
    )


def _pair_scale(a: float, b: float, model: ThrusterModel) -> float:
    """Largest s ∈ (0, 1] such that s·a and s·b are both within the thruster's thrust range."""
    scale = 1.0
    for thrust in (a, b):
        limit = model.max_forward_n if thrust > 0.0 else model.max_reverse_n
        if abs(thrust) > limit:
            scale = min(scale, limit / abs(thrust))
    return scale


def _dof_value(demand: Wrench, dof: str) -> float:
    return {
        "surge": demand.surge_n,
        "heave": demand.heave_n,
        "pitch": demand.pitch_nm,
        "yaw": demand.yaw_nm,
    }[dof]
