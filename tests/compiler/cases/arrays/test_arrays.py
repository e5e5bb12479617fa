"""Fixed arrays: exact lengths, nested for several dimensions, sizes from constants."""

import pytest
from pydantic import ValidationError


def test_default_shape(case):
    grid = case("arrays").module.Grid()
    assert grid.m == [[0.0, 0.0]] * 3 and grid.mac == [0] * 6 and grid.names == ["", ""]


def test_rows_are_independent(case):
    grid = case("arrays").module.Grid()
    grid.m[0][0] = 1.0
    assert grid.m[1][0] == 0.0


def test_exact_length(case):
    module = case("arrays").module
    with pytest.raises(ValidationError, match="mac"):
        module.Grid(mac=[1, 2, 3])
    with pytest.raises(ValidationError, match="m"):
        module.Grid(m=[[1.0, 2.0, 3.0]] * 3)
    with pytest.raises(ValidationError, match="mac"):
        module.Grid(mac=[256] * 6)


def test_typedef_arrays(case):
    holder = case("arrays").module.Holder()
    assert holder.t == [0, 0, 0] and holder.many == [[0, 0, 0], [0, 0, 0]]


def test_sizes_resolve_in_their_own_scope(case):
    assert len(case("arrays").module.Wide().x) == 4
