"""Where a follower of a target on a circle settles when its hull slips sideways.

URIS's sway is unactuated: turning while it moves, the hull slides to the outside of the turn,
its ground velocity turned outward from its heading by the slip angle β
(docs/controllers.md, thirteenth and fourteenth rounds). A follower that keeps the distance d
to a target going round a circle of radius R about the tank axis, and points at it, settles
where it moves with the target on a concentric circle: its ground velocity is tangent to that
circle, so its heading, and the target, lie β inside the tangent. With the robot at radius ρ,

    R² = ρ² − 2 ρ d sin β + d²,   so   ρ = d sin β + √(R² − d² cos² β).

Without slip the follower trails inside the target's circle (ρ = √(R² − d²)); with
sin β = d / (2R) it rides on it; beyond, outside it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

__all__ = ["circle_settling", "outward_slip_deg", "settled_radius_m"]

MOVING_MPS = 0.01
"""Steps slower than this are left out of the slip (their direction is noise)."""


def settled_radius_m(slip_deg: float, distance_m: float, circle_radius_m: float) -> float:
    """The radius about the tank axis at which the follower settles (module docstring).

    Raises ValueError when an input is out of range or when no such circle exists (the
    follower keeps farther from the target than the target's circle allows)."""
    if not (distance_m > 0.0 and circle_radius_m > 0.0):
        raise ValueError(
            f"settled_radius_m: distance_m and circle_radius_m must be > 0, got"
            f" {distance_m} and {circle_radius_m}"
        )
    if not -90.0 < slip_deg < 90.0:
        raise ValueError(f"settled_radius_m: slip_deg must be in (-90, 90), got {slip_deg}")
    beta = math.radians(slip_deg)
    across = circle_radius_m**2 - (distance_m * math.cos(beta)) ** 2
    if across >= 0.0:
        radius_m = distance_m * math.sin(beta) + math.sqrt(across)
        if radius_m >= 0.0:
            return radius_m
    raise ValueError(
        f"settled_radius_m: no settled circle for distance {distance_m} m at slip"
        f" {slip_deg}° on a circle of {circle_radius_m} m"
    )


def outward_slip_deg(
    positions_m: Sequence[tuple[float, float]],
    headings_rad: Sequence[float],
    period_s: float = 0.3,
) -> float:
    """Median angle from the heading to the ground velocity over a recorded run, positive to
    the outside of the run's turn [°]. ``positions_m`` (x, y) and ``headings_rad`` are sampled
    every ``period_s`` (the high-level step's 0.3 s); steps slower than :data:`MOVING_MPS` are
    left out. NaN when the robot hardly moved."""
    if not period_s > 0.0:
        raise ValueError(f"outward_slip_deg: period_s must be > 0, got {period_s}")
    xy = np.asarray(positions_m, dtype=np.float64)
    heading = np.unwrap(np.asarray(headings_rad, dtype=np.float64))
    if xy.ndim != 2 or xy.shape[1] != 2 or len(xy) != len(heading):
        raise ValueError(
            f"outward_slip_deg: need N (x, y) positions and N headings, got shapes"
            f" {xy.shape} and {heading.shape}"
        )
    if len(xy) < 2:
        return math.nan
    step = np.diff(xy, axis=0)
    moving = np.hypot(step[:, 0], step[:, 1]) > MOVING_MPS * period_s
    if not moving.any():
        return math.nan
    angle = np.arctan2(step[:, 1], step[:, 0]) - heading[1:]
    angle = (angle + math.pi) % (2 * math.pi) - math.pi
    turn = 1.0 if heading[-1] >= heading[0] else -1.0  # to port (counter-clockwise) or not
    return float(np.degrees(-turn * np.median(angle[moving])))


def circle_settling(
    positions_m: Sequence[tuple[float, float]],
    headings_rad: Sequence[float],
    distances_m: Sequence[float],
    circle_radius_m: float,
) -> dict[str, float | None]:
    """Where a recorded follower of a target on a circle went: its outward slip [°], the radius
    about the tank axis it settles at for that slip and its mean distance to the target (None
    when the robot hardly moved, moved backwards, |slip| ≥ 90°, or no circle exists), and the
    mean radius it reached over the record's last fifth [m]."""
    slip = outward_slip_deg(positions_m, headings_rad)
    settled: float | None = None
    if not math.isnan(slip):
        try:
            settled = round(settled_radius_m(slip, float(np.mean(distances_m)), circle_radius_m), 3)
        except ValueError:  # no settled circle: too far from the target, or moving backwards
            settled = None
    end = np.asarray(positions_m, dtype=np.float64)[-max(1, len(positions_m) // 5) :]
    return {
        "outward_slip_deg": None if math.isnan(slip) else round(slip, 1),
        "settled_radius_m": settled,
        "reached_radius_m": round(float(np.mean(np.hypot(end[:, 0], end[:, 1]))), 3),
    }
