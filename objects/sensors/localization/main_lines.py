"""The two main lines of the pattern in the compensated image (thesis §6.3.3, Fig. 6.12a).

After compensating radial distortion (eq. 6.1–6.2) the dots lie on a projectively distorted square
grid: straight lines stay straight. From the vectors between each dot and its nearest neighbours,
the dominant grid direction is the circular mean of four times their angles (the grid looks the
same under quarter turns), and the grid step the median of the short neighbour distances. The two
main lines are then followed from the central dot along that direction and the perpendicular one,
each step re-estimating the local step vector from the dot found, so that perspective is absorbed.
Their correspondence with the X and Y axes of the pattern is not known yet (the global marks or
tracking settle it). At least 6 dots are needed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["MainLines", "find_main_lines", "follow_line", "nearest_neighbours"]

MIN_DOTS = 6


@dataclass(frozen=True)
class MainLines:
    """The central dot, the two main-line step vectors and the dots on each line."""

    centre: int  # index of the central dot
    step_a: NDArray[np.float64]  # (2,) step along the first main line [ratio units]
    step_b: NDArray[np.float64]  # (2,) step along the second: step_a turned +90° (u → v)
    spacing: float  # median neighbour distance [ratio units]
    line_a: dict[int, int]  # lattice coordinate along a → dot index (b = 0)
    line_b: dict[int, int]  # lattice coordinate along b → dot index (a = 0)


def nearest_neighbours(points: NDArray[np.float64], k: int = 4) -> tuple[NDArray, NDArray]:
    """Indices (n, k) and distances (n, k) of the k nearest other points (brute force)."""
    d = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    k = min(k, len(points) - 1)
    idx = np.argsort(d, axis=1)[:, :k]
    return idx, np.take_along_axis(d, idx, axis=1)


def follow_line(
    points: NDArray[np.float64], start: int, step: NDArray[np.float64], tolerance: float
) -> dict[int, int]:
    """Dots met by stepping from ``start`` along ``±step``; ``{offset: dot index}`` with 0 → start.

    At each step the dot nearest the prediction is accepted if it is within ``tolerance`` of it
    (ratio units), and the step is updated to the last actual displacement.
    """
    found = {0: start}
    for sign in (1, -1):
        current, s, offset = start, sign * np.asarray(step, dtype=np.float64), 0
        while True:
            predicted = points[current] + s
            dist = np.linalg.norm(points - predicted, axis=1)
            best = int(np.argmin(dist))
            if dist[best] > tolerance or best in found.values():
                break
            offset += sign
            found[offset] = best
            s = points[best] - points[current]
            current = best
    return found


def find_main_lines(points: NDArray[np.float64], tolerance: float = 0.3) -> MainLines | None:
    """The main lines through the dot nearest the centroid, or ``None`` with fewer than 6 dots.

    ``points`` are distortion-compensated dot positions (n, 2) (ray ratios X/Z, Y/Z);
    ``tolerance`` is the accepted prediction error as a fraction of the grid step.
    """
    n = len(points)
    if n < MIN_DOTS:
        return None
    idx, dist = nearest_neighbours(points, 4)
    spacing = float(np.median(dist[:, 0]))
    if spacing <= 0.0:
        return None
    short = dist < 1.4 * spacing
    vectors = (points[idx] - points[:, None, :])[short]
    if len(vectors) < 4:
        return None
    angles = np.arctan2(vectors[:, 1], vectors[:, 0])
    alpha = float(np.angle(np.mean(np.exp(4j * angles)))) / 4.0
    centroid = points.mean(axis=0)
    centre = int(np.argmin(np.linalg.norm(points - centroid, axis=1)))
    # refine the grid step locally: the centre's neighbour nearest each direction
    step_a = spacing * np.array([np.cos(alpha), np.sin(alpha)])
    step_b = np.array([-step_a[1], step_a[0]])
    tol = tolerance * spacing
    line_a = follow_line(points, centre, step_a, tol)
    line_b = follow_line(points, centre, step_b, tol)
    if len(line_a) + len(line_b) - 1 < 3:
        return None
    return MainLines(centre, step_a, step_b, spacing, line_a, line_b)
