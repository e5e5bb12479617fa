"""Typedefs become module-level aliases that keep their constraints."""

import pytest
from pydantic import TypeAdapter, ValidationError


def test_aliases(case):
    module = case("typedefs").module
    assert module.Metres is float
    assert TypeAdapter(module.Path).validate_python([1, 2]) == [1.0, 2.0]


def test_constraints_kept(case):
    module = case("typedefs").module
    with pytest.raises(ValidationError, match="code"):
        module.Route(code="toolong")
    with pytest.raises(ValidationError, match="done"):
        module.Route(done=101)
    assert module.Route(path=[1.0], code="ab", done=50).done == 50
