"""Unions: discriminator plus exactly the active branch; default case; JSON form."""

import pytest
from pydantic import ValidationError


def test_active_branch(case):
    module = case("unions").module
    shape = module.Shape(discriminator=module.Kind.SQUARE, side=2.0)
    assert shape.active_branch() == "side" and shape.active_value() == 2.0
    assert shape.circle is None


def test_default_construction_selects_first_case(case):
    module = case("unions").module
    shape = module.Shape()
    assert shape.discriminator is module.Kind.CIRCLE and shape.circle == module.Circle()


def test_wrong_branch_rejected(case):
    module = case("unions").module
    with pytest.raises(ValidationError, match="side"):
        module.Shape(discriminator=module.Kind.CIRCLE, side=2.0)


def test_no_branch_for_unlisted_label(case):
    module = case("unions").module
    assert module.Shape(discriminator=module.Kind.NOTHING).active_value() is None


def test_multiple_labels_and_default(case):
    number = case("unions").module.Number
    assert number(discriminator=2, small=5).active_branch() == "small"
    assert number(discriminator=99, other="x").active_branch() == "other"
    assert number().discriminator == 1


def test_json_form(case):
    module = case("unions").module
    shape = module.Shape(discriminator=module.Kind.SQUARE, side=2.0)
    data = shape.model_dump(mode="json", exclude_none=True)
    assert data == {"discriminator": 1, "side": 2.0}
    assert module.Shape.model_validate_json(shape.model_dump_json()) == shape


def test_boolean_switch(case):
    flag = case("unions").module.Flag
    assert flag(discriminator=True, yes=1).active_value() == 1
    assert flag(discriminator=False).active_value() is None
