"""Enums: IntEnum with IDL ordinals, @value, default is the lowest value."""

import enum

import pytest
from pydantic import ValidationError


def test_ordinals(case):
    module = case("enums").module
    assert issubclass(module.Colour, enum.IntEnum)
    assert [c.value for c in module.Colour] == [0, 1, 2]
    assert [c.name for c in module.Colour] == ["RED", "GREEN", "BLUE"]


def test_explicit_values(case):
    level = case("enums").module.Level
    assert (level.LOW, level.HIGH, level.HIGHER) == (0, 10, 11)


def test_field_validation(case):
    module = case("enums").module
    assert module.Paint().colour is module.Colour.RED
    assert module.Paint(colour=2).colour is module.Colour.BLUE
    with pytest.raises(ValidationError, match="colour"):
        module.Paint(colour=7)
