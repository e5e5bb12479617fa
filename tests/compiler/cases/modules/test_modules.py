"""Modules: nested, reopened, scoped lookups; clashing names get scoped Python names."""


def test_unique_names_stay_short(case):
    module = case("modules").module
    assert {"Only", "Uses", "Late"} <= set(module.__all__)


def test_clashing_names_are_scoped(case):
    module = case("modules").module
    assert "outer_inner_Reading" in module.__all__ and "outer_other_Reading" in module.__all__
    assert "Reading" not in module.__all__


def test_name_resolution(case):
    module = case("modules").module
    fields = module.Uses.model_fields
    assert fields["a"].annotation is module.outer_inner_Reading
    assert fields["b"].annotation is module.outer_other_Reading
    assert fields["c"].annotation is module.outer_other_Reading
    assert module.Late.model_fields["x"].annotation is module.Only


def test_reserved_names_are_scoped(case):
    module = case("modules").module
    assert module.clock_Tick(n=1).n == 1 and module.Field_(x=2).x == 2
    assert "Tick" not in module.__all__ and "Field" not in module.__all__
