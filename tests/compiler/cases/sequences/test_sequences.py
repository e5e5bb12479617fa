"""Sequences: lists, bounds enforced, sequence<octet> is bytes (base64 in JSON)."""

import pytest
from pydantic import ValidationError


def test_types(case):
    data = case("sequences").module.Data(values=[1, 2], blob=b"\x00\xff", nested=[[1], [2, 3]])
    assert data.values == [1.0, 2.0] and data.blob == b"\x00\xff" and data.nested == [[1], [2, 3]]


def test_bounds(case):
    model = case("sequences").module.Data
    assert model(few=[1, 2, 3]).few == [1, 2, 3]
    with pytest.raises(ValidationError, match="few"):
        model(few=[1, 2, 3, 4])
    with pytest.raises(ValidationError, match="small_blob"):
        model(small_blob=b"12345")


def test_bytes_json_round_trip(case):
    model = case("sequences").module.Data
    data = model(blob=bytes(range(256)))
    assert '"blob":"AAEC' in data.model_dump_json()
    assert model.model_validate_json(data.model_dump_json()) == data
