"""Basic types: each integer kind keeps its IDL range; floats, chars, strings, booleans map."""

import pytest
from pydantic import ValidationError

RANGES = {
    "byte_value": (0, 255),
    "s16": (-(2**15), 2**15 - 1),
    "u16": (0, 2**16 - 1),
    "s32": (-(2**31), 2**31 - 1),
    "u32": (0, 2**32 - 1),
    "s64": (-(2**63), 2**63 - 1),
    "u64": (0, 2**64 - 1),
    "i8": (-128, 127),
    "ui8": (0, 255),
    "i16": (-(2**15), 2**15 - 1),
    "ui16": (0, 2**16 - 1),
    "i32": (-(2**31), 2**31 - 1),
    "ui32": (0, 2**32 - 1),
    "i64": (-(2**63), 2**63 - 1),
    "ui64": (0, 2**64 - 1),
}


@pytest.mark.parametrize("field", sorted(RANGES))
def test_integer_ranges(case, field):
    model = case("basic_types").module.AllTypes
    low, high = RANGES[field]
    assert getattr(model(**{field: low}), field) == low
    assert getattr(model(**{field: high}), field) == high
    for bad in (low - 1, high + 1):
        with pytest.raises(ValidationError, match=field):
            model(**{field: bad})


def test_defaults_are_zero(case):
    value = case("basic_types").module.AllTypes()
    assert value.flag is False and value.s32 == 0 and value.f64 == 0.0 and value.text == ""
    assert value.letter == "\x00"


def test_char_is_one_character(case):
    model = case("basic_types").module.AllTypes
    assert model(letter="a").letter == "a"
    with pytest.raises(ValidationError, match="letter"):
        model(letter="ab")


def test_unknown_field_rejected(case):
    with pytest.raises(ValidationError, match="nope"):
        case("basic_types").module.AllTypes(nope=1)
