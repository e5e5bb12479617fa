"""Global position from a global mark (thesis §6.3.2–6.3.3, Fig. 6.10).

A mark is a lattice node without a dot whose 8 neighbours are all present in the network with a
known colour. Its 3 orientation dots give the quarter turn between the observer's lattice axes and
the pattern's (only one of the four matches); its 5 code dots give the code, hence the mark's cell
(of two marks sharing a code, the one nearer the prior position; with no prior such a mark is
ambiguous and not used). Every dot's cell follows: ``cell = mark + rot_k((a, b) − mark_ab)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from objects.sensors.localization.neighbourhood import Network
from simulator.pattern import Colour, decode_mark, pattern, rotate_quarter_turns

__all__ = ["LatticeMap", "find_mark", "map_cells"]


@dataclass(frozen=True)
class LatticeMap:
    """Observer lattice → pattern cells: ``cell = offset + rotate_quarter_turns((a, b), k)``."""

    quarter_turns: int
    offset: tuple[int, int]
    source: str  # "mark" or "tracking"
    mark_code: int = -1

    def cells(self, lattice: NDArray[np.int32]) -> NDArray[np.int32]:
        """Pattern cells (m, 2) of observer coordinates (m, 2)."""
        out = np.array(
            [rotate_quarter_turns((int(a), int(b)), self.quarter_turns) for a, b in lattice],
            dtype=np.int32,
        ).reshape(-1, 2)
        return out + np.asarray(self.offset, dtype=np.int32)


def map_cells(net: Network, mapping: LatticeMap) -> NDArray[np.int32]:
    """Pattern cells of every dot of ``net``."""
    return mapping.cells(net.lattice)


def find_mark(
    net: Network,
    colours: NDArray[np.int8],
    prior_xy_m: tuple[float, float] | None = None,
) -> LatticeMap | None:
    """The lattice map given by a global mark in view, or ``None``.

    ``colours`` are the colours of the image's dots (indexed like ``net.dot_index``'s values).
    ``prior_xy_m`` is an approximate camera position [m], used only to pick between two marks
    sharing a code.
    """
    occupied = net.cells()
    for (a, b), _ in list(occupied.items()):
        for ca, cb in ((a + 1, b), (a - 1, b), (a, b + 1), (a, b - 1)):
            mapping = _try_centre(net, colours, occupied, (ca, cb), prior_xy_m)
            if mapping is not None:
                return mapping
    return None


def _try_centre(
    net: Network,
    colours: NDArray[np.int8],
    occupied: dict[tuple[int, int], int],
    centre: tuple[int, int],
    prior_xy_m: tuple[float, float] | None,
) -> LatticeMap | None:
    if centre in occupied:
        return None
    ca, cb = centre
    observed = np.zeros((3, 3), dtype=int)
    for da in (-1, 0, 1):
        for db in (-1, 0, 1):
            if da == 0 and db == 0:
                continue
            k = occupied.get((ca + da, cb + db))
            if k is None:
                return None
            colour = int(colours[net.dot_index[k]])
            if colour not in (Colour.GREY, Colour.BLACK):
                return None
            observed[da + 1, db + 1] = colour
    reading = decode_mark(observed)
    if reading is None:
        return None
    candidates = pattern().marks_with_code(reading.code)
    if not candidates:
        return None
    if len(candidates) > 1:
        if prior_xy_m is None:
            return None
        px, py = prior_xy_m
        candidates = tuple(
            sorted(candidates, key=lambda m: (m.xy_m[0] - px) ** 2 + (m.xy_m[1] - py) ** 2)
        )
    mark = candidates[0]
    rotated = rotate_quarter_turns((ca, cb), reading.quarter_turns)
    offset = (mark.cell[0] - rotated[0], mark.cell[1] - rotated[1])
    return LatticeMap(reading.quarter_turns, offset, "mark", reading.code)
