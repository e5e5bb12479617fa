"""Annotations: @default, @range, @optional, @key, @unit, @verbatim; unknown ones warn."""

import pytest
from pydantic import ValidationError


def test_default(case):
    settings = case("annotations").module.Settings()
    assert settings.retries == 5 and settings.gain == 0.5 and settings.on is True


def test_range(case):
    model = case("annotations").module.Settings
    assert model(rpm=1500).rpm == 1500.0
    with pytest.raises(ValidationError, match="rpm"):
        model(rpm=1500.5)
    with pytest.raises(ValidationError, match="offset"):
        model(offset=-11)


def test_optional(case):
    model = case("annotations").module.Settings
    assert model().maybe is None and model(maybe=1).maybe == 1.0


def test_unit_in_field_description(case):
    field = case("annotations").module.Settings.model_fields["speed"]
    assert field.description == "[m/s]"


def test_unknown_annotation_warns(case):
    compiled = case("annotations")
    warnings = compiled.warnings()
    assert len(warnings) == 1
    assert "annotations.idl:11:5: warning: unknown annotation '@frobnicate' ignored" in warnings[0]
