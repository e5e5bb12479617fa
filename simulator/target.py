"""The red target sphere and its scenarios (thesis §6.2, §7.1).

Scenarios:

* ``static`` — the sphere stays where it is put;
* ``moved`` — like the thesis's hand-moved target: :meth:`Target.move_to` sends it in a
  straight line at a given speed (instantaneously when the speed is ``None``);
* ``circle`` — a scripted path: a horizontal circle about the tank's axis (Fig. 7.11-like),
  ``x = ρ cos(ω t + φ0)``, ``y = ρ sin(ω t + φ0)`` at constant depth, ``ω = speed/ρ``.

Positions are in {T} [m]. Every position is checked to keep the whole sphere in the water.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simulator.params import TankParams, TargetParams

__all__ = ["SCENARIOS", "CirclePath", "Target"]

SCENARIOS: tuple[str, ...] = ("static", "moved", "circle")


@dataclass(frozen=True)
class CirclePath:
    """A horizontal circle about the tank axis: radius [m], depth [m], speed [m/s], phase [rad]."""

    radius_m: float = 1.4
    depth_m: float = 0.6
    speed_m_s: float = 0.1
    phase_rad: float = 0.0

    def position(self, t_s: float) -> NDArray:
        """Position on the path at time ``t_s`` [s] since the scenario started."""
        a = self.phase_rad + self.speed_m_s / self.radius_m * t_s
        return np.array([self.radius_m * math.cos(a), self.radius_m * math.sin(a), self.depth_m])


class Target:
    """Position and motion of the sphere."""

    def __init__(self, params: TargetParams, tank: TankParams) -> None:
        self.params, self.tank = params, tank
        self.radius_m = params.diameter_m / 2
        self.scenario = "static"
        self.position_m = self._checked(np.array(params.default_position_m, dtype=float))
        self._goal: NDArray | None = None
        self._speed: float | None = None
        self._path: CirclePath | None = None
        self._path_t = 0.0

    def _checked(self, p: NDArray) -> NDArray:
        p = np.asarray(p, dtype=float).reshape(3)
        if not np.all(np.isfinite(p)):
            raise ValueError(f"target position must be finite, got {p.tolist()}")
        r = self.radius_m
        if (
            math.hypot(p[0], p[1]) > self.tank.radius_m - r
            or not r <= p[2] <= self.tank.depth_m - r
        ):
            raise ValueError(
                f"target position {p.tolist()} m puts the sphere (r={r} m) outside the tank"
            )
        return p

    def set_static(self, position_m: NDArray | None = None) -> None:
        """Scenario ``static`` at ``position_m`` (default: where it is now)."""
        if position_m is not None:
            self.position_m = self._checked(position_m)
        self.scenario, self._goal, self._path = "static", None, None

    def move_to(self, position_m: NDArray, speed_m_s: float | None = None) -> None:
        """Scenario ``moved``: go to ``position_m`` in a line at ``speed_m_s`` (None: jump)."""
        goal = self._checked(position_m)
        if speed_m_s is not None and not (math.isfinite(speed_m_s) and speed_m_s > 0):
            raise ValueError(f"target speed must be a positive number, got {speed_m_s}")
        self.scenario, self._path = "moved", None
        if speed_m_s is None:
            self.position_m, self._goal = goal, None
        else:
            self._goal, self._speed = goal, speed_m_s

    def follow_circle(self, path: CirclePath) -> None:
        """Scenario ``circle``; the sphere jumps to the path's start."""
        if not (path.radius_m > 0 and math.isfinite(path.speed_m_s)):
            raise ValueError(f"bad circle path {path}")
        self._checked(path.position(0.0))
        self.scenario, self._path, self._path_t, self._goal = "circle", path, 0.0, None
        self.position_m = path.position(0.0)

    def advance(self, dt_s: float) -> None:
        """Move the sphere by one step of ``dt_s`` [s]."""
        if self._path is not None:
            self._path_t += dt_s
            self.position_m = self._path.position(self._path_t)
        elif self._goal is not None and self._speed is not None:
            delta = self._goal - self.position_m
            dist = float(np.linalg.norm(delta))
            step = self._speed * dt_s
            if dist <= step:
                self.position_m, self._goal = self._goal.copy(), None
            else:
                self.position_m = self.position_m + delta * (step / dist)

    def velocity_m_s(self) -> NDArray:
        """Current velocity of the sphere in {T} [m/s]."""
        if self._path is not None:
            p = self._path
            a = p.phase_rad + p.speed_m_s / p.radius_m * self._path_t
            return p.speed_m_s * np.array([-math.sin(a), math.cos(a), 0.0])
        if self._goal is not None and self._speed is not None:
            delta = self._goal - self.position_m
            n = float(np.linalg.norm(delta))
            return delta / n * self._speed if n > 0 else np.zeros(3)
        return np.zeros(3)
