from __future__ import annotations

import json
import math

import pytest
from pydantic import BaseModel, ConfigDict

from o2ca2 import errors
from o2ca2.testing.demo import TooBig
from o2ca2.transport.codec import (
    decode_error,
    decode_json,
    decode_model,
    encode_error,
    encode_model,
    has_binary,
    split_payload,
)


class Frame(BaseModel):
    width: int
    height: int
    data: bytes


class Batch(BaseModel):
    frames: list[Frame]
    label: str
    meta: dict[str, bytes] = {}


class Plain(BaseModel):
    model_config = ConfigDict(ser_json_inf_nan="constants")  # as the generated IdlStruct

    x: float
    names: list[str]


def test_plain_model_is_json_alone():
    payload = encode_model(Plain(x=1.5, names=["a"]))
    assert b"\0" not in payload
    assert json.loads(payload) == {"x": 1.5, "names": ["a"]}
    assert decode_model(Plain, payload) == Plain(x=1.5, names=["a"])
    assert not has_binary(Plain)


def test_bytes_travel_raw_after_the_json():
    frame = bytes(range(256)) * 1296  # 384 x 288 x 3
    msg = Batch(
        frames=[Frame(width=384, height=288, data=frame), Frame(width=1, height=1, data=b"\x00")],
        label="x",
        meta={"k": b"\xff\xfe"},
    )
    payload = encode_model(msg)
    assert has_binary(Batch)
    text, blobs = split_payload(payload)
    assert len(text) < 200  # no base64 in the JSON
    assert payload == text + b"\0" + blobs and len(blobs) == len(frame) + 3
    body = json.loads(text)
    assert body["frames"][0]["data"] == {"$bin": [0, len(frame)]}
    assert blobs[: len(frame)] == frame  # raw, in document order
    assert decode_model(Batch, payload) == msg


def test_bad_binary_reference_is_rejected():
    with pytest.raises(ValueError):
        decode_model(Frame, b'{"width":1,"height":1,"data":{"$bin":[0,10]}}\0abc')


def test_decode_json_pastes_the_binary_data():
    payload = encode_model(Frame(width=2, height=1, data=b"\x00\x01"))
    assert decode_json(payload) == {"width": 2, "height": 1, "data": b"\x00\x01"}
    assert decode_json(b'{"a":1}') == {"a": 1}


def test_non_finite_floats_round_trip():
    payload = encode_model(Plain(x=math.inf, names=[]))
    assert decode_model(Plain, payload).x == math.inf


def test_errors_round_trip():
    for exc in (
        errors.Busy("o", "op", "queue full"),
        errors.InvalidArgument("o", "op", "n: too big"),
        errors.Disabled("o", "op", "disabled"),
    ):
        back = decode_error(encode_error(exc, "o", "op"), "o", "op")
        assert type(back) is type(exc) and str(back) == str(exc)
    back = decode_error(
        encode_error(TooBig(value=3, limit=2), "o", "add"), "o", "add", {"demo::TooBig": TooBig}
    )
    assert isinstance(back, TooBig) and back.value == 3
    back = decode_error(encode_error(KeyError("k"), "o", "op", "TB"), "o", "op")
    assert isinstance(back, errors.RemoteError) and back.remote_type == "KeyError"
    assert back.remote_traceback == "TB"
    assert isinstance(decode_error(b"Timeout", "o", "op"), errors.CallTimeout)
    assert isinstance(decode_error(b"\xff garbage", "o", "op"), errors.RemoteError)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=60, deadline=None)
@given(
    frames=st.lists(
        st.builds(
            Frame,
            width=st.integers(0, 9999),
            height=st.integers(0, 9999),
            data=st.binary(max_size=300),
        ),
        max_size=4,
    ),
    label=st.text(max_size=20),
    meta=st.dictionaries(st.text(max_size=5), st.binary(max_size=20), max_size=3),
)
def test_binary_round_trip_property(frames, label, meta):
    msg = Batch(frames=frames, label=label, meta=meta)
    assert decode_model(Batch, encode_model(msg)) == msg


@settings(max_examples=60, deadline=None)
@given(data=st.binary(max_size=2000))
def test_top_level_bytes_round_trip_property(data):
    assert decode_model(Frame, encode_model(Frame(width=1, height=2, data=data))).data == data
