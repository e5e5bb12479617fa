"""The neighbourhood network: integer lattice coordinates of every dot (thesis §6.3.3, Fig. 6.12b).

Starting from the central dot with the main-line steps, a breadth-first traversal visits each
assigned dot and looks for its four neighbours at the positions predicted by the local steps (the
steps to its own already-found neighbours, else its parent's), accepting the nearest unassigned dot
within the tolerance. The traversal is the thesis's recursive walk along the main lines, using
distances and angles between dots.

Then a plane homography from lattice coordinates to the image is fitted to all assigned dots and
every dot is re-assigned by rounding its back-projection; dots that stay farther than the
tolerance from a lattice node, or that collide on one node, are dropped.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from objects.sensors.localization.main_lines import MainLines

__all__ = ["Network", "build_network"]


@dataclass(frozen=True)
class Network:
    """Lattice coordinates of the dots in the observer's axes (a along main line a, b along b)."""

    dot_index: NDArray[np.intp]  # (m,) indices into the image's dots
    lattice: NDArray[np.int32]  # (m, 2) coordinates (a, b), central dot at (0, 0)
    residual: NDArray[np.float64]  # (m,) distance to the homography's lattice node / spacing

    def __len__(self) -> int:
        return len(self.dot_index)

    def cells(self) -> dict[tuple[int, int], int]:
        """``{(a, b): position in this network}``."""
        return {(int(a), int(b)): k for k, (a, b) in enumerate(self.lattice)}


def _walk(points: NDArray, lines: MainLines, tol: float) -> dict[int, tuple[int, int]]:
    assigned: dict[int, tuple[int, int]] = {lines.centre: (0, 0)}
    occupied: dict[tuple[int, int], int] = {(0, 0): lines.centre}
    steps: dict[int, tuple[NDArray, NDArray]] = {lines.centre: (lines.step_a, lines.step_b)}
    queue = deque([lines.centre])
    while queue:
        dot = queue.popleft()
        a, b = assigned[dot]
        step_a, step_b = steps[dot]
        # refine the local steps from neighbours already found
        for da, db, is_a in ((1, 0, True), (-1, 0, True), (0, 1, False), (0, -1, False)):
            other = occupied.get((a + da, b + db))
            if other is not None:
                vec = (points[other] - points[dot]) * (da + db)
                if is_a:
                    step_a = vec
                else:
                    step_b = vec
        for da, db in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            node = (a + da, b + db)
            if node in occupied:
                continue
            predicted = points[dot] + da * step_a + db * step_b
            dist = np.linalg.norm(points - predicted, axis=1)
            best = int(np.argmin(dist))
            if dist[best] > tol or best in assigned:
                continue
            assigned[best] = node
            occupied[node] = best
            steps[best] = (step_a, step_b)
            queue.append(best)
    return assigned


def build_network(points: NDArray[np.float64], lines: MainLines, tolerance: float = 0.3) -> Network:
    """Lattice coordinates of the dots at ``points`` (n, 2), compensated ray ratios."""
    tol = tolerance * lines.spacing
    assigned = _walk(points, lines, tol)
    dots = np.fromiter(assigned.keys(), dtype=np.intp)
    lattice = np.array([assigned[int(d)] for d in dots], dtype=np.float64)
    if len(dots) >= 4:
        h, _ = cv2.findHomography(lattice, points[dots], 0)
        if h is not None:
            h_inv = np.linalg.inv(h)
            back = cv2.perspectiveTransform(points.reshape(-1, 1, 2), h_inv).reshape(-1, 2)
            nodes = np.rint(back)
            forward = cv2.perspectiveTransform(nodes.reshape(-1, 1, 2), h).reshape(-1, 2)
            resid = np.linalg.norm(forward - points, axis=1) / lines.spacing
            good = np.nonzero(resid <= tolerance)[0]
            keys = [tuple(nodes[k].astype(int)) for k in good]
            counts: dict[tuple[int, int], int] = {}
            for key in keys:
                counts[key] = counts.get(key, 0) + 1
            unique = [k for k, key in zip(good, keys, strict=True) if counts[key] == 1]
            sel = np.asarray(unique, dtype=np.intp)
            return Network(sel, nodes[sel].astype(np.int32), resid[sel])
    return Network(dots, lattice.astype(np.int32), np.zeros(len(dots)))
