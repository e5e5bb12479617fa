"""The codec's per-model plans: the binary fast path writes the same messages as the tree walk."""

from __future__ import annotations

import json
import math

import pytest
from pydantic import BaseModel, ConfigDict

from o2ca2.transport.codec import _cut, _paste, decode_model, encode_model, split_payload


class Mixed(BaseModel):
    model_config = ConfigDict(ser_json_inf_nan="constants")

    label: str
    first: bytes
    gain: float
    second: bytes | None = None
    third: bytes = b""


class OnlyBinary(BaseModel):
    data: bytes


def _walked(model: BaseModel) -> tuple[dict, bytes]:
    """What the general tree walk would send (the reference encoding)."""
    blobs: list[bytes] = []
    body = _cut(model.model_dump(mode="python"), blobs, [0])
    return body, b"".join(blobs)


@pytest.mark.parametrize(
    "msg",
    [
        Mixed(label="x", first=b"abc", gain=1.5, second=b"\x00\xff", third=b"zz"),
        Mixed(label="", first=b"", gain=-0.0, second=None),
        Mixed(label='é"\\', first=bytes(300), gain=math.inf, third=b"t"),
    ],
)
def test_fast_path_equals_tree_walk(msg):
    payload = encode_model(msg)
    text, blobs = split_payload(payload)
    body = json.loads(text)
    ref_body, ref_blobs = _walked(msg)
    if math.isinf(msg.gain):
        assert b"Infinity" in text  # non-finite floats as constants, as before
        body["gain"] = ref_body["gain"] = None
    assert body == ref_body  # same members (the binary references are written first)
    assert blobs == ref_blobs  # blobs in declaration order
    assert decode_model(Mixed, payload) == msg


def test_only_binary_fields():
    payload = encode_model(OnlyBinary(data=b"12345"))
    assert payload == b'{"data":{"$bin":[0,5]}}\x0012345'
    assert decode_model(OnlyBinary, payload).data == b"12345"
    assert decode_model(OnlyBinary, encode_model(OnlyBinary(data=b""))).data == b""
    # the same message written another way (spaces, another blob layout) decodes the same
    spaced = b'{ "data" : {"$bin": [1, 3]} }\x00x\x00\x01\x02y'
    assert decode_model(OnlyBinary, spaced).data == b"\x00\x01\x02"


@pytest.mark.parametrize(
    "ref",
    ['{"$bin":[0,10]}', '{"$bin":[-1,2]}', '{"$bin":[2,-1]}', '{"$bin":[4,1]}'],
)
def test_reference_outside_the_binary_data_is_rejected(ref):
    with pytest.raises(ValueError):
        decode_model(OnlyBinary, f'{{"data":{ref}}}'.encode() + b"\0abc")


def _outcome(fn):
    try:
        return fn()
    except Exception as exc:  # the exception type is the outcome
        return type(exc)


@pytest.mark.parametrize("ref", ['{"$bin":[true,1]}', '{"$bin":["0",1]}', '{"$bin":[0]}'])
def test_odd_references_behave_as_the_general_walk(ref):
    # not two integers: handed to the general walk (_paste), with its outcome unchanged
    fast = _outcome(lambda: decode_model(OnlyBinary, f'{{"data":{ref}}}\0abc'.encode()).data)
    walked = _outcome(lambda: _paste(json.loads(ref), b"abc"))
    assert fast == walked or (isinstance(fast, type) and isinstance(walked, type))


def test_plain_json_still_accepted_for_binary_fields():
    # a raw client may send a string for a bytes field (pydantic's own JSON form)
    assert decode_model(OnlyBinary, b'{"data":"abc"}').data == b"abc"
