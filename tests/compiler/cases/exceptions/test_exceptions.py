"""Exceptions: IdlException subclasses with a members model."""

import pytest
from pydantic import ValidationError

from o2ca2.errors import IdlException


def test_exception_class(case):
    module = case("exceptions").module
    error = module.OutOfRange(value=2000.0, limit=1500.0)
    assert isinstance(error, IdlException)
    assert error.value == 2000.0 and error.limit == 1500.0
    assert module.OutOfRange.idl_name == "faults::OutOfRange"
    assert module.OutOfRange.fields_model is module.OutOfRangeFields
    assert "Raised when a set-point" in module.OutOfRange.__doc__
    with pytest.raises(module.OutOfRange):
        raise error


def test_members_validated(case):
    module = case("exceptions").module
    with pytest.raises(ValidationError, match="value"):
        module.OutOfRange(value="high")
    assert str(module.Empty()) == "faults::Empty()"
