"""Global position by tracking dots from the previous image (thesis §6.3.3, Fig. 6.13).

Without a usable global mark, the dots of the new image are put on the floor with the predicted
camera pose (the last estimate, moved on at its velocity): a dot that lands very close to a dot
of the pattern *with the same colour* is taken to be that dot, i.e. the dot seen there in the
previous image. Each such match votes for one lattice map (quarter turn + offset); since many
dots are tracked at once, the transferred positions are compared through the neighbourhood
network and only a map supported by a clear majority of the matches is accepted.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
from numpy.typing import NDArray

from objects.sensors.localization.global_marks import LatticeMap
from objects.sensors.localization.neighbourhood import Network
from simulator.pattern import DOT_SPACING_M, FLOOR_Z_M, Colour, pattern, rotate_quarter_turns

__all__ = ["floor_points", "track"]


def floor_points(
    rays: NDArray[np.float64], rotation_tc: NDArray[np.float64], position_m: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Intersections (n, 2) ``(x_T, y_T)`` [m] with the floor of the rays ``(X/Z, Y/Z)`` (n, 2)."""
    d = np.column_stack([rays, np.ones(len(rays))]) @ np.asarray(rotation_tc).T
    s = (FLOOR_Z_M - position_m[2]) / d[:, 2]
    return position_m[:2] + s[:, None] * d[:, :2]


def track(
    net: Network,
    rays: NDArray[np.float64],
    colours: NDArray[np.int8],
    rotation_tc: NDArray[np.float64],
    position_m: NDArray[np.float64],
    max_error: float = 0.35,
    min_support: float = 0.6,
    min_matches: int = 4,
) -> LatticeMap | None:
    """The lattice map of ``net`` consistent with the predicted camera pose, or ``None``.

    ``rays`` and ``colours`` are indexed like the image's dots; ``rotation_tc``/``position_m``
    are the predicted camera pose in {T}. A dot matches when it lands within ``max_error`` grid
    steps of a pattern dot of its colour (unknown colours match any). The winning map must be
    supported by ``min_support`` of the dots that landed near a lattice node (so a prior one
    cell off, which puts the checkerboard on the wrong colours, is refused) and by at least
    ``min_matches`` dots.
    """
    if len(net) == 0:
        return None
    xy = floor_points(rays[net.dot_index], rotation_tc, position_m)
    grid_xy = xy / DOT_SPACING_M
    nearest = np.rint(grid_xy).astype(int)
    err = np.linalg.norm(grid_xy - nearest, axis=1)
    pat = pattern()
    votes: Counter[tuple[int, tuple[int, int]]] = Counter()
    matches = landed = 0
    for k in range(len(net)):
        if err[k] > max_error:
            continue
        landed += 1
        i, j = int(nearest[k, 0]), int(nearest[k, 1])
        expected = pat.colour(i, j)
        seen = int(colours[net.dot_index[k]])
        if expected == Colour.NONE or (seen != Colour.UNKNOWN and seen != expected):
            continue
        matches += 1
        a, b = int(net.lattice[k, 0]), int(net.lattice[k, 1])
        for q in range(4):
            ra, rb = rotate_quarter_turns((a, b), q)
            votes[(q, (i - ra, j - rb))] += 1
    if matches < min_matches or not votes:
        return None
    (q, offset), support = votes.most_common(1)[0]
    # the map must explain most of the dots that landed on the lattice, colours included
    if support < max(min_matches, min_support * landed):
        return None
    return LatticeMap(q, offset, "tracking")
