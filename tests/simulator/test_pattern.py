"""The coded floor pattern (thesis §6.3.2): counts, codes, orientation, decoding."""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest

from simulator.frames import TANK_RADIUS_M
from simulator.pattern import (
    DOT_DIAMETER_M,
    DOT_SPACING_M,
    FLOOR_Z_M,
    GRID_HALF_CELLS,
    Colour,
    decode_mark,
    locate_mark,
    mark_ring,
    pattern,
    rotate_quarter_turns,
)


def observe(ci: int, cj: int, k: int) -> np.ndarray:
    """The 3×3 colours an observer whose axes are the pattern's turned back by k sees."""
    p = pattern()
    obs = np.zeros((3, 3), dtype=int)
    for a in (-1, 0, 1):
        for b in (-1, 0, 1):
            di, dj = rotate_quarter_turns((a, b), k)
            obs[a + 1, b + 1] = p.colour(ci + di, cj + dj)
    return obs


def test_37_marks_32_codes_5_repeated_in_opposite_positions() -> None:
    p = pattern()
    assert len(p.marks) == 37
    counts = Counter(m.code for m in p.marks)
    assert sorted(counts) == list(range(32))
    repeated = [c for c, n in counts.items() if n == 2]
    assert len(repeated) == 5 and all(n <= 2 for n in counts.values())
    for code in repeated:
        a, b = p.marks_with_code(code)
        assert a.xy_m == pytest.approx((-b.xy_m[0], -b.xy_m[1]))
        assert math.dist(a.xy_m, b.xy_m) > 3.5


def test_dots_every_10_cm_inside_the_tank_on_the_floor() -> None:
    p = pattern()
    assert np.allclose(p.dot_xyz_m[:, :2], p.dot_cells * DOT_SPACING_M)
    assert np.all(p.dot_xyz_m[:, 2] == FLOOR_Z_M)
    assert np.all(np.hypot(*p.dot_xyz_m[:, :2].T) + DOT_DIAMETER_M / 2 < TANK_RADIUS_M)
    assert set(np.unique(p.dot_colours)) == {Colour.GREY, Colour.BLACK}
    assert len(p.dot_cells) > 1400


def test_marks_are_missing_dots_with_8_neighbours_and_nothing_else_looks_like_one() -> None:
    p = pattern()
    centres = {m.cell for m in p.marks}
    h = GRID_HALF_CELLS
    for i in range(-h + 1, h):
        for j in range(-h + 1, h):
            if p.colour(i, j) != Colour.NONE:
                continue
            ring = [
                p.colour(i + a, j + b) for a in (-1, 0, 1) for b in (-1, 0, 1) if (a, b) != (0, 0)
            ]
            full = all(c != Colour.NONE for c in ring)
            assert full == ((i, j) in centres), (i, j)


def test_other_dots_alternate_black_and_grey() -> None:
    p = pattern()
    in_mark = {
        (m.cell[0] + a, m.cell[1] + b) for m in p.marks for a in (-1, 0, 1) for b in (-1, 0, 1)
    }
    for (i, j), colour in zip(p.dot_cells.tolist(), p.dot_colours.tolist(), strict=True):
        if (i, j) not in in_mark:
            assert colour == (Colour.BLACK if (i + j) % 2 == 0 else Colour.GREY)


def test_every_mark_decodes_under_every_rotation() -> None:
    for mark in pattern().marks:
        for k in range(4):
            reading = decode_mark(observe(*mark.cell, k))
            assert reading is not None
            assert (reading.quarter_turns, reading.code) == (k, mark.code)
            assert locate_mark(reading.code, near_xy_m=mark.xy_m) == mark


@pytest.mark.parametrize("code", range(32))
def test_orientation_is_unique_for_every_code(code: int) -> None:
    ring = mark_ring(code)
    matches = 0
    for k in range(4):
        obs = np.zeros((3, 3), dtype=int)
        for off, colour in ring.items():
            a, b = rotate_quarter_turns(off, 4 - k)
            obs[a + 1, b + 1] = colour
        reading = decode_mark(obs)
        assert reading is not None and reading.code == code and reading.quarter_turns == k
        matches += 1
    assert matches == 4


def test_unknown_or_missing_code_dot_gives_no_reading() -> None:
    mark = pattern().marks[5]
    obs = observe(*mark.cell, 0)
    obs[2, 1] = Colour.UNKNOWN  # offset (+1, 0): code bit 0
    assert decode_mark(obs) is None
    with pytest.raises(ValueError, match="3x3"):
        decode_mark(np.zeros((2, 3), dtype=int))
    with pytest.raises(ValueError, match="code"):
        locate_mark(40)
