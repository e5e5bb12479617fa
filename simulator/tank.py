"""Hull contacts: the hull sphere cannot leave the water volume of the cylindrical tank, nor
enter the target sphere.

After each physics step the hull centre is clamped into the allowed cylinder
``hypot(x, y) ≤ R − r``, ``r ≤ z ≤ depth − r`` ({T}, ``z`` down; ``r`` the hull radius) and
the velocity component into the boundary is removed (or reversed × restitution). The target is
moved by hand (thesis §7.1.3), so it is not pushed back: the hull is put back to the contact
distance along the line of the centres and its velocity towards the target, relative to the
target's, is removed likewise. Each transition from free to touching a boundary or the target
counts as one contact of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from simulator.frames import rotation_tank_from_robot
from simulator.params import TankParams
from simulator.target import Target

__all__ = ["CONTACTS", "ContactCounter", "Tank"]

BOUNDARIES: tuple[str, ...] = ("wall", "floor", "surface")
CONTACTS: tuple[str, ...] = (*BOUNDARIES, "target")


@dataclass
class ContactCounter:
    """Contacts so far, per boundary and with the target, and which are touched now."""

    counts: dict[str, int] = field(default_factory=lambda: dict.fromkeys(CONTACTS, 0))
    touching: dict[str, bool] = field(default_factory=lambda: dict.fromkeys(CONTACTS, False))

    @property
    def total(self) -> int:
        """All contacts [count]."""
        return sum(self.counts.values())

    def update(self, name: str, now: bool) -> None:
        """``name`` is touched ``now`` or not; a new touch counts one contact."""
        if now and not self.touching[name]:
            self.counts[name] += 1
        self.touching[name] = now


class Tank:
    """Geometry and contact handling of the tank."""

    def __init__(self, params: TankParams) -> None:
        self.params = params
        self.max_radius_m = params.radius_m - params.robot_radius_m
        self.min_depth_m = params.robot_radius_m
        self.max_depth_m = params.depth_m - params.robot_radius_m

    def contains(self, point_t: NDArray, margin_m: float = 0.0) -> bool:
        """Whether a point of {T} [m] is in the water, at least ``margin_m`` from every boundary."""
        x, y, z = (float(c) for c in point_t)
        return (
            math.hypot(x, y) <= self.params.radius_m - margin_m
            and margin_m <= z <= self.params.depth_m - margin_m
        )

    def enforce(self, x: NDArray, counter: ContactCounter) -> NDArray:
        """Clamp state ``x = (η, ν)`` into the tank; update ``counter``; returns the state."""
        e = self.params.restitution
        eta, nu = x[:6], x[6:]
        r_tr = rotation_tank_from_robot(eta[3], eta[4], eta[5])
        v_t = r_tr @ nu[:3]
        touching = dict.fromkeys(BOUNDARIES, False)
        rho = math.hypot(eta[0], eta[1])
        if rho > self.max_radius_m:
            n = np.array([eta[0] / rho, eta[1] / rho, 0.0])
            eta[0:2] *= self.max_radius_m / rho
            vn = float(v_t @ n)
            if vn > 0:
                v_t -= (1.0 + e) * vn * n
            touching["wall"] = True
        if eta[2] > self.max_depth_m:
            eta[2] = self.max_depth_m
            if v_t[2] > 0:
                v_t[2] *= -e
            touching["floor"] = True
        elif eta[2] < self.min_depth_m:
            eta[2] = self.min_depth_m
            if v_t[2] < 0:
                v_t[2] *= -e
            touching["surface"] = True
        if any(touching.values()):
            nu[:3] = r_tr.T @ v_t
        for name, now in touching.items():
            counter.update(name, now)
        return x

    def enforce_target(self, x: NDArray, target: Target, counter: ContactCounter) -> NDArray:
        """Keep the hull of state ``x = (η, ν)`` out of ``target``'s sphere; update ``counter``;
        returns the state."""
        eta, nu = x[:6], x[6:]
        offset = eta[:3] - target.position_m
        contact = self.params.robot_radius_m + target.radius_m
        distance_sq = float(offset @ offset)
        touching = distance_sq < contact * contact
        if touching:
            distance = math.sqrt(distance_sq)
            n = offset / distance if distance > 1e-9 else np.array([0.0, 0.0, -1.0])
            eta[:3] = target.position_m + n * contact
            r_tr = rotation_tank_from_robot(eta[3], eta[4], eta[5])
            v_t = r_tr @ nu[:3]
            vn = float((v_t - target.velocity_m_s()) @ n)
            if vn < 0:
                v_t -= (1.0 + self.params.restitution) * vn * n
                nu[:3] = r_tr.T @ v_t
        counter.update("target", touching)
        return x
