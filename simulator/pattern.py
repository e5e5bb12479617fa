"""THE coded pattern on the tank floor (thesis §6.3.2, Fig. 6.9–6.10), defined once.

The renderer paints it and the localization object decodes it; both import this module.
The thesis describes the pattern but does not publish its layout, so the layout below is
ours (an assumption consistent with every fact the thesis gives).

Geometry (tank frame {T}, see :mod:`simulator.frames`; metres)
--------------------------------------------------------------
* The pattern lies on the floor plane ``z_T = FLOOR_Z_M`` (1.2 m below the surface).
* Lattice cell ``(i, j)`` (integers) sits at ``x_T = i · DOT_SPACING_M``,
  ``y_T = j · DOT_SPACING_M`` (10 cm, thesis). The *main lines* of the pattern are the lines
  of constant ``i`` and of constant ``j``.
* A cell holds a round dot of diameter ``DOT_DIAMETER_M`` (4 cm, assumed) when its whole dot
  lies at least ``RIM_MARGIN_M`` inside the tank wall, i.e. ``hypot(x, y) + r_dot ≤ R − margin``;
  ``|i|, |j| ≤ GRID_HALF_CELLS`` (22).
* Background white; dots grey or black (reflectances :data:`REFLECTANCE`).

Global marks
------------
* 37 marks, centred on the cells ``(6a, 6b)`` with integers ``a² + b² ≤ 10`` (a 0.6 m lattice;
  exactly 37 such points, the outermost 1.90 m from the centre). The centre cell of a mark
  has **no dot**; its 8 neighbours all have dots.
* Ring offsets ``(di, dj)`` around the missing centre (``di`` along ``x_T``, ``dj`` along
  ``y_T``):

  - orientation dots (same in every mark): ``(+1, +1)`` black, ``(−1, +1)`` black,
    ``(−1, −1)`` grey. Going round the four corners by quarter turns
    ``(+1,+1) → (−1,+1) → (−1,−1) → (+1,−1)`` they read *black, black, grey, code bit 4*;
    no other quarter turn reproduces *black, black, grey* at the orientation corners,
    whatever the code, so the orientation is always unique.
  - code dots, bit ``k`` (grey = 0, black = 1): bit 0 ``(+1, 0)``, bit 1 ``(0, +1)``,
    bit 2 ``(−1, 0)``, bit 3 ``(0, −1)``, bit 4 ``(+1, −1)``. ``code = Σ bit_k · 2**k``, 0…31.

* Codes: marks are numbered by increasing distance from the centre, then by angle
  ``atan2(b, a)`` in ``[0, 2π)``. The 27 marks that are not in :data:`SHARED_CODE_PAIRS` get
  codes 0…26 in that order; the 5 diametrically opposite pairs ``(a, b)``/``(−a, −b)`` listed
  there (the 4 pairs with ``a² + b² = 10`` and ``(3, 0)``/``(−3, 0)``) share codes 27…31
  ("repeating 5 codes in opposite positions"). Two marks with one code are ≥ 3.6 m apart:
  :func:`locate_mark` resolves them with a position prior.

Other dots
----------
Every other dot is "alternately black and grey" as a checkerboard: black when ``i + j`` is
even, grey when odd.

Decoding (what localization does with it)
-----------------------------------------
An observer lays its own lattice axes ``(a, b)`` over the detected dots. The downward camera
is not mirrored, and its ``z`` points at the floor as ``z_T`` does, so if the observer's axes
are right-handed in the image (``a`` along image ``u``-ish, ``b`` along image ``v``-ish,
``u × v`` into the floor) the observed lattice is the pattern **rotated, never mirrored**:
``(di, dj) = rotate_quarter_turns((a, b), k)`` for one ``k`` in 0…3, where a quarter turn is
``(a, b) → (−b, a)``. :func:`decode_mark` takes the 3×3 colours the observer saw around a
missing dot and returns ``k`` and the code; :func:`locate_mark` turns the code into the mark's
cell, and the cell of any observed dot is then ``centre + rotate_quarter_turns((a, b), k)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum
from functools import cache

import numpy as np
from numpy.typing import NDArray

from simulator.frames import TANK_DEPTH_M, TANK_RADIUS_M

__all__ = [
    "CODE_BIT_OFFSETS",
    "DOT_DIAMETER_M",
    "DOT_SPACING_M",
    "FLOOR_Z_M",
    "GRID_HALF_CELLS",
    "MARK_LATTICE_CELLS",
    "ORIENTATION_DOTS",
    "REFLECTANCE",
    "SHARED_CODE_PAIRS",
    "CodedPattern",
    "Colour",
    "GlobalMark",
    "MarkReading",
    "cell_xy_m",
    "decode_mark",
    "locate_mark",
    "mark_ring",
    "pattern",
    "rotate_quarter_turns",
]

DOT_SPACING_M = 0.10
"""Distance between neighbouring dots along a main line [m] (thesis §6.3.2)."""
DOT_DIAMETER_M = 0.04
"""Dot diameter [m]. Assumed: large enough to be ~10 px at 0.8 m, small against 10 cm."""
RIM_MARGIN_M = 0.01
"""Smallest gap between a dot's edge and the tank wall [m] (assumed)."""
FLOOR_Z_M = TANK_DEPTH_M
"""Depth of the pattern plane in {T} [m]."""
GRID_HALF_CELLS = 22
"""Cells run from −22 to +22 along each axis (±2.2 m)."""
MARK_LATTICE_CELLS = 6
"""Mark centres lie on a lattice of 6 cells (0.6 m)."""
MARK_RING_RADIUS2_MAX = 10
"""Mark lattice points ``(a, b)`` with ``a² + b² ≤ 10``: 37 marks."""


class Colour(IntEnum):
    """What a cell of the pattern holds (also the value stored in :attr:`CodedPattern.grid`)."""

    NONE = 0
    """No dot: a global mark's centre, or outside the tank."""
    GREY = 1
    BLACK = 2
    UNKNOWN = 3
    """Only in observations: a dot whose colour could not be classified."""


REFLECTANCE: dict[Colour, float] = {Colour.NONE: 0.85, Colour.GREY: 0.42, Colour.BLACK: 0.06}
"""Diffuse reflectance of the printed pattern: white background (NONE), grey and black dots.
Assumed (matte print on white plastic)."""

ORIENTATION_DOTS: dict[tuple[int, int], Colour] = {
    (1, 1): Colour.BLACK,
    (-1, 1): Colour.BLACK,
    (-1, -1): Colour.GREY,
}
"""Ring offset ``(di, dj)`` → fixed colour of the 3 orientation dots of every mark."""
CODE_BIT_OFFSETS: tuple[tuple[int, int], ...] = ((1, 0), (0, 1), (-1, 0), (0, -1), (1, -1))
"""Ring offset of code bit 0…4 (grey = 0, black = 1)."""
SHARED_CODE_PAIRS: tuple[tuple[tuple[int, int], tuple[int, int]], ...] = (
    ((3, 1), (-3, -1)),
    ((1, 3), (-1, -3)),
    ((-1, 3), (1, -3)),
    ((-3, 1), (3, -1)),
    ((3, 0), (-3, 0)),
)
"""Mark-lattice points ``(a, b)`` of the 5 opposite pairs that share a code (27…31)."""


@dataclass(frozen=True)
class GlobalMark:
    """One global mark: its centre cell (no dot there), centre position and code."""

    number: int
    """0…36 in the order described in the module docstring."""
    cell: tuple[int, int]
    """Centre cell ``(i, j)``."""
    xy_m: tuple[float, float]
    """Centre position ``(x_T, y_T)`` [m]; the mark lies on the floor ``z_T = FLOOR_Z_M``."""
    code: int
    """0…31."""


@dataclass(frozen=True)
class MarkReading:
    """What :func:`decode_mark` read: pattern offset = ``rotate_quarter_turns(observed, k)``."""

    quarter_turns: int
    code: int


def rotate_quarter_turns(offset: tuple[int, int], k: int) -> tuple[int, int]:
    """Rotate a lattice offset by ``k`` quarter turns, one turn being ``(a, b) → (−b, a)``."""
    a, b = offset
    for _ in range(k % 4):
        a, b = -b, a
    return a, b


def cell_xy_m(i: int, j: int) -> tuple[float, float]:
    """Position ``(x_T, y_T)`` [m] of cell ``(i, j)``."""
    return i * DOT_SPACING_M, j * DOT_SPACING_M


def mark_ring(code: int) -> dict[tuple[int, int], Colour]:
    """The 8 ring colours of a mark with ``code``, keyed by pattern offset ``(di, dj)``."""
    if not 0 <= code < 32:
        raise ValueError(f"mark code must be in 0..31, got {code}")
    ring = dict(ORIENTATION_DOTS)
    for bit, offset in enumerate(CODE_BIT_OFFSETS):
        ring[offset] = Colour.BLACK if (code >> bit) & 1 else Colour.GREY
    return ring


def _mark_lattice_points() -> list[tuple[int, int]]:
    pts = [
        (a, b) for a in range(-3, 4) for b in range(-3, 4) if a * a + b * b <= MARK_RING_RADIUS2_MAX
    ]
    return sorted(pts, key=lambda p: (p[0] ** 2 + p[1] ** 2, math.atan2(p[1], p[0]) % math.tau))


def _build_marks() -> tuple[GlobalMark, ...]:
    shared = {}
    for n, (p, q) in enumerate(SHARED_CODE_PAIRS):
        shared[p] = shared[q] = 27 + n
    marks, next_code = [], 0
    for number, (a, b) in enumerate(_mark_lattice_points()):
        if (a, b) in shared:
            code = shared[(a, b)]
        else:
            code, next_code = next_code, next_code + 1
        cell = (a * MARK_LATTICE_CELLS, b * MARK_LATTICE_CELLS)
        marks.append(GlobalMark(number, cell, cell_xy_m(*cell), code))
    return tuple(marks)


@dataclass(frozen=True)
class CodedPattern:
    """The whole floor pattern. Get the one instance with :func:`pattern`.

    ``grid[i + GRID_HALF_CELLS, j + GRID_HALF_CELLS]`` is the :class:`Colour` of cell ``(i, j)``.
    The flat arrays list every dot (cells with a grey or black dot), in row-major cell order.
    """

    grid: NDArray[np.int8]
    """(45, 45) colours, indexed ``[i + 22, j + 22]``."""
    dot_cells: NDArray[np.int32]
    """(n, 2) cell indices ``(i, j)`` of every dot."""
    dot_xyz_m: NDArray[np.float64]
    """(n, 3) dot centres in {T} [m] (``z = FLOOR_Z_M``)."""
    dot_colours: NDArray[np.int8]
    """(n,) :class:`Colour` of every dot (GREY or BLACK)."""
    marks: tuple[GlobalMark, ...]
    """The 37 global marks."""

    def colour(self, i: int, j: int) -> Colour:
        """Colour of cell ``(i, j)``; ``Colour.NONE`` outside the grid."""
        h = GRID_HALF_CELLS
        if abs(i) > h or abs(j) > h:
            return Colour.NONE
        return Colour(int(self.grid[i + h, j + h]))

    def marks_with_code(self, code: int) -> tuple[GlobalMark, ...]:
        """The one or two marks carrying ``code``."""
        return tuple(m for m in self.marks if m.code == code)

    def nearest_cell(self, x_m: float, y_m: float) -> tuple[int, int]:
        """The lattice cell nearest to ``(x_T, y_T)`` [m]."""
        return round(x_m / DOT_SPACING_M), round(y_m / DOT_SPACING_M)


@cache
def pattern() -> CodedPattern:
    """Build (once) and return the coded pattern."""
    h = GRID_HALF_CELLS
    idx = np.arange(-h, h + 1)
    ii, jj = np.meshgrid(idx, idx, indexing="ij")
    radius = np.hypot(ii, jj) * DOT_SPACING_M + DOT_DIAMETER_M / 2
    inside = radius <= TANK_RADIUS_M - RIM_MARGIN_M
    grid = np.where((ii + jj) % 2 == 0, Colour.BLACK, Colour.GREY).astype(np.int8)
    grid[~inside] = Colour.NONE
    marks = _build_marks()
    for mark in marks:
        ci, cj = mark.cell
        grid[ci + h, cj + h] = Colour.NONE
        for (di, dj), colour in mark_ring(mark.code).items():
            grid[ci + di + h, cj + dj + h] = colour
    grid.setflags(write=False)
    cells = np.argwhere(grid != Colour.NONE).astype(np.int32) - h
    xyz = np.column_stack(
        [cells[:, 0] * DOT_SPACING_M, cells[:, 1] * DOT_SPACING_M, np.full(len(cells), FLOOR_Z_M)]
    )
    colours = grid[cells[:, 0] + h, cells[:, 1] + h].copy()
    for arr in (cells, xyz, colours):
        arr.setflags(write=False)
    return CodedPattern(grid, cells, xyz, colours, marks)


def decode_mark(observed: NDArray | list[list[int]]) -> MarkReading | None:
    """Read a global mark from the colours an observer saw around a missing dot.

    ``observed[a + 1][b + 1]`` is the :class:`Colour` (int) at the observer's lattice offset
    ``(a, b)``, ``a, b ∈ {−1, 0, 1}``; the centre entry is ignored. Returns the quarter turns
    ``k`` with ``pattern offset = rotate_quarter_turns((a, b), k)`` and the code, or ``None``
    when no orientation matches or a needed dot is missing/unknown.
    """
    obs = np.asarray(observed, dtype=int)
    if obs.shape != (3, 3):
        raise ValueError(f"observed must be 3x3, got shape {obs.shape}")
    for k in range(4):
        back = (4 - k) % 4  # pattern offset → observed offset

        def seen(offset: tuple[int, int], back: int = back) -> int:
            a, b = rotate_quarter_turns(offset, back)
            return int(obs[a + 1, b + 1])

        if all(seen(off) == colour for off, colour in ORIENTATION_DOTS.items()):
            code = 0
            for bit, off in enumerate(CODE_BIT_OFFSETS):
                value = seen(off)
                if value not in (Colour.GREY, Colour.BLACK):
                    return None
                code |= (value == Colour.BLACK) << bit
            return MarkReading(k, code)
    return None


def locate_mark(code: int, near_xy_m: tuple[float, float] | None = None) -> GlobalMark:
    """The mark with ``code``; of two sharing it, the one nearer ``near_xy_m`` [m].

    Without a prior, the first of the pair (the one with the smaller angle) is returned.
    """
    candidates = pattern().marks_with_code(code)
    if not candidates:
        raise ValueError(f"no global mark has code {code}")
    if near_xy_m is None or len(candidates) == 1:
        return candidates[0]
    x, y = near_xy_m
    return min(candidates, key=lambda m: (m.xy_m[0] - x) ** 2 + (m.xy_m[1] - y) ** 2)
