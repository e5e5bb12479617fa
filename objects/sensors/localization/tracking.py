"""Global position by tracking dots from the previous image (thesis §6.3.3, Fig. 6.13).

Without a usable global mark, the dots of the new image are put on the floor with the predicted
camera pose (the last estimate, moved on at its velocity): a dot that lands close to a dot of
the pattern *with the same colour* is taken to be that dot, i.e. the dot seen there in the
previous image. Each such candidate (the pattern dots within ``search`` grid steps, weighted by
closeness) votes for one lattice map (quarter turn + offset); since many dots are tracked at
once, the transferred positions are compared through the neighbourhood network: only a map that
explains a clear majority of the dots, colours included, and clearly beats the runner-up is
accepted. The black/grey checkerboard makes a one-step error change every colour, so predictions
off by up to about half a grid step are still resolved.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from objects.sensors.localization.global_marks import LatticeMap
from objects.sensors.localization.neighbourhood import Network
from simulator.pattern import (
    DOT_SPACING_M,
    FLOOR_Z_M,
    GRID_HALF_CELLS,
    Colour,
    pattern,
    rotate_quarter_turns,
)

__all__ = ["floor_points", "track"]


def floor_points(
    rays: NDArray[np.float64], rotation_tc: NDArray[np.float64], position_m: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Intersections (n, 2) ``(x_T, y_T)`` [m] with the floor of the rays ``(X/Z, Y/Z)`` (n, 2)."""
    d = np.column_stack([rays, np.ones(len(rays))]) @ np.asarray(rotation_tc).T
    s = (FLOOR_Z_M - position_m[2]) / d[:, 2]
    return position_m[:2] + s[:, None] * d[:, :2]


def _pattern_colours(cells: NDArray[np.int64]) -> NDArray[np.int8]:
    """Colours of the pattern cells (..., 2); NONE outside the grid."""
    h = GRID_HALF_CELLS
    inside = np.all(np.abs(cells) <= h, axis=-1)
    clipped = np.clip(cells + h, 0, 2 * h)
    out = pattern().grid[clipped[..., 0], clipped[..., 1]]
    return np.where(inside, out, Colour.NONE).astype(np.int8)


def track(
    net: Network,
    rays: NDArray[np.float64],
    colours: NDArray[np.int8],
    rotation_tc: NDArray[np.float64],
    position_m: NDArray[np.float64],
    sigma: float = 0.3,
    search: float = 0.8,
    min_support: float = 0.6,
    min_matches: int = 4,
    min_margin: float = 1.5,
) -> LatticeMap | None:
    """The lattice map of ``net`` consistent with the predicted camera pose, or ``None``.

    ``rays`` and ``colours`` are indexed like the image's dots; ``rotation_tc``/``position_m``
    are the predicted camera pose in {T}. Each dot votes for the maps that put it on a pattern dot
    of its colour (unknown colours match any) within ``search`` grid steps, with weight
    ``exp(−d²/2σ²)`` (d, σ in grid steps). The winner must explain ``min_support`` of the dots
    and at least ``min_matches``, and score ``min_margin`` times the runner-up.
    """
    n = len(net)
    if n < min_matches:
        return None
    xy = floor_points(rays[net.dot_index], rotation_tc, position_m) / DOT_SPACING_M
    base = np.floor(xy).astype(np.int64)
    around = np.array([(di, dj) for di in (-1, 0, 1, 2) for dj in (-1, 0, 1, 2)], dtype=np.int64)
    cand = base[:, None, :] + around[None, :, :]  # (n, 16, 2) nearby pattern cells
    dist = np.linalg.norm(cand - xy[:, None, :], axis=2)
    expected = _pattern_colours(cand)
    seen = colours[net.dot_index][:, None]
    ok = (dist <= search) & (expected != Colour.NONE)
    ok &= (seen == Colour.UNKNOWN) | (seen == expected)
    weight = np.exp(-0.5 * (dist / sigma) ** 2)
    keys, weights = [], []
    lattice = net.lattice.astype(np.int64)
    for q in range(4):
        rot = np.array([rotate_quarter_turns((int(a), int(b)), q) for a, b in lattice]).reshape(
            -1, 2
        )
        offsets = (cand - rot[:, None, :])[ok]
        keys.append(q * 1_000_000 + (offsets[:, 0] + 500) * 1000 + (offsets[:, 1] + 500))
        weights.append(weight[ok])
    all_keys = np.concatenate(keys)
    if len(all_keys) == 0:
        return None
    unique, inverse = np.unique(all_keys, return_inverse=True)
    scores = np.bincount(inverse, np.concatenate(weights))
    order = np.argsort(scores)[::-1]
    best = int(unique[order[0]])
    if len(order) > 1 and scores[order[0]] < min_margin * scores[order[1]]:
        return None  # two maps explain the dots about equally well
    q, rest = divmod(best, 1_000_000)
    offset = (rest // 1000 - 500, rest % 1000 - 500)
    mapping = LatticeMap(q, (int(offset[0]), int(offset[1])), "tracking")
    cells = mapping.cells(net.lattice).astype(np.int64)
    d = np.linalg.norm(cells - xy, axis=1)
    exp_c = _pattern_colours(cells)
    own = colours[net.dot_index]
    explained = (d <= search) & (exp_c != Colour.NONE)
    explained &= (own == Colour.UNKNOWN) | (own == exp_c)
    count = int(np.count_nonzero(explained))
    if count < max(min_matches, min_support * n):
        return None
    return mapping
