"""Message encoding (docs/protocol.md §3–§4, protocol version 2): pydantic JSON, raw binary for
``bytes`` fields.

A message is a pydantic model (an operation's ``args_model`` or ``reply_model``, a published
attribute, a notification) and travels as one Zenoh payload. Every ``bytes`` value
(``sequence<octet>``) is cut out of the JSON and replaced by ``{"$bin": [offset, length]}``, a slice
of the *binary area*, the concatenation of all such blobs, which follows the JSON after one NUL
byte (JSON text never contains a raw NUL): frames travel raw, never base64, and no Zenoh
attachment is used. Models without ``bytes`` fields are the JSON alone, straight through pydantic.

Errors travel as ``reply_err`` with a JSON object (see :func:`encode_error`).
"""

from __future__ import annotations

import enum
import json
import types
import typing
from collections.abc import Callable
from functools import lru_cache
from typing import Any

import pydantic_core
from pydantic import BaseModel

from o2ca2 import errors

__all__ = [
    "PROTOCOL_VERSION",
    "decode_error",
    "decode_json",
    "decode_model",
    "decoder",
    "encode_error",
    "encode_model",
    "encoder",
    "has_binary",
    "split_payload",
]

PROTOCOL_VERSION = 2
"""Version of the message encoding and key scheme of docs/protocol.md (2: the binary area in
the payload; 1: it was the Zenoh attachment). ``describe`` reports it; stubs check it."""

_BIN = "$bin"


def _type_has_bytes(tp: Any, seen: set[int]) -> bool:
    if tp in (bytes, bytearray):
        return True
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        if id(tp) in seen:
            return False
        seen.add(id(tp))
        return any(_type_has_bytes(f.annotation, seen) for f in tp.model_fields.values())
    origin = typing.get_origin(tp)
    if origin is None:
        return False
    if origin is typing.Annotated:
        return _type_has_bytes(typing.get_args(tp)[0], seen)
    if origin in (typing.Union, types.UnionType, list, tuple, dict, set, frozenset) or (
        origin is not None
    ):
        return any(_type_has_bytes(a, seen) for a in typing.get_args(tp) if a is not Ellipsis)
    return False


@lru_cache(maxsize=1024)
def has_binary(model: type[BaseModel]) -> bool:
    """True when ``model`` has a ``bytes`` value anywhere (then the binary path is used)."""
    return _type_has_bytes(model, set())


def _cut(value: Any, blobs: list[bytes], offset: list[int]) -> Any:
    if isinstance(value, bytes | bytearray | memoryview):
        data = bytes(value)
        ref = {_BIN: [offset[0], len(data)]}
        blobs.append(data)
        offset[0] += len(data)
        return ref
    if isinstance(value, dict):
        return {k: _cut(v, blobs, offset) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_cut(v, blobs, offset) for v in value]
    if isinstance(value, enum.Enum):
        return value.value
    return value


def _paste(value: Any, blobs: bytes) -> Any:
    if isinstance(value, dict):
        if len(value) == 1 and _BIN in value:
            start, length = value[_BIN]
            if not (start >= 0 and length >= 0 and start + length <= len(blobs)):
                raise ValueError(f"binary reference {value[_BIN]} outside the binary data")
            return blobs[start : start + length]
        return {k: _paste(v, blobs) for k, v in value.items()}
    if isinstance(value, list):
        return [_paste(v, blobs) for v in value]
    return value


def split_payload(payload: bytes) -> tuple[bytes, bytes]:
    """``(JSON text, binary area)`` of a message: the binary area follows the first NUL byte
    (``b""`` when there is none)."""
    end = payload.find(0)
    if end < 0:
        return payload, b""
    return payload[:end], payload[end + 1 :]


def decode_json(payload: bytes) -> Any:
    """A message as plain JSON data, its binary references replaced by the bytes (no model)."""
    text, blobs = split_payload(payload)
    return _paste(json.loads(text or b"{}"), blobs)


@lru_cache(maxsize=1024)
def _top_level_binary(model: type[BaseModel]) -> frozenset[str] | None:
    """The fields holding ``bytes`` directly, when no other field holds any (the fast path)."""
    direct, nested = set(), False
    for name, info in model.model_fields.items():
        base = info.annotation
        while typing.get_origin(base) is typing.Annotated:
            base = typing.get_args(base)[0]
        if typing.get_origin(base) in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(base) if a is not type(None)]
            base = args[0] if len(args) == 1 else base
        if base in (bytes, bytearray):
            direct.add(name)
        elif _type_has_bytes(info.annotation, set()):
            nested = True
    return None if nested else frozenset(direct)


class _Plan:
    """How one model class is encoded and decoded (computed once per class).

    ``encode`` and ``decode`` are the plan's own methods for the model's shape, chosen here:
    plain pydantic JSON for a model without ``bytes``; the fast path when ``bytes`` sit only in
    top-level fields (``binary``: those fields as ``(name, b'"name":')``; ``single``: the one
    such field of a model with nothing else, and its whole message with ``%d`` for the length);
    otherwise the general tree walk (``nested``).
    """

    __slots__ = (
        "binary",
        "decode",
        "encode",
        "exclude",
        "nested",
        "only_binary",
        "serializer",
        "single",
        "validator",
    )

    def __init__(self, model: type[BaseModel]) -> None:
        if not model.__pydantic_complete__:
            model.model_rebuild()  # the real validator, not pydantic's placeholder
        self.serializer = model.__pydantic_serializer__
        self.validator = model.__pydantic_validator__
        self.nested = False
        self.binary: tuple[tuple[str, bytes], ...] | None = None
        self.exclude: frozenset[str] = frozenset()
        self.only_binary = False
        self.single: tuple[str, bytes] | None = None
        self.encode: Callable[[BaseModel], bytes] = self._encode_json
        self.decode: Callable[[bytes], BaseModel] = self._decode_json
        if has_binary(model):
            fields = _top_level_binary(model)
            if fields is None:
                self.nested = True
                self.encode, self.decode = self._encode_nested, self._decode_nested
            else:
                names = [n for n in model.model_fields if n in fields]  # declaration order
                self.binary = tuple((n, json.dumps(n).encode() + b":") for n in names)
                self.exclude = fields
                self.only_binary = len(fields) == len(model.model_fields)
                self.encode, self.decode = self._encode_binary, self._decode_binary
                if self.only_binary and len(names) == 1:  # e.g. {"data": bytes}, {"result": bytes}
                    self.single = (names[0], b"{" + self.binary[0][1] + b'{"$bin":[0,%d]}}\0')
                    self.encode = self._encode_single

    def _encode_json(self, model: BaseModel) -> bytes:
        return self.serializer.to_json(model)  # type: ignore[no-any-return]

    def _decode_json(self, payload: bytes) -> BaseModel:
        return self.validator.validate_json(payload or b"{}")  # type: ignore[no-any-return]

    def _encode_nested(self, model: BaseModel) -> bytes:
        blobs: list[bytes] = []
        text = pydantic_core.to_json(_cut(model.model_dump(mode="python"), blobs, [0]))
        return b"".join((text, b"\0", *blobs)) if blobs else text

    def _decode_nested(self, payload: bytes) -> BaseModel:
        text, blobs = split_payload(payload)
        data = pydantic_core.from_json(text or b"{}")
        return self.validator.validate_python(_paste(data, blobs))  # type: ignore[no-any-return]

    def _encode_binary(self, model: BaseModel) -> bytes:
        # bytes only in top-level fields: their references are written first, in declaration
        # order (so the binary area is still in document order), then the other fields
        blobs = []
        refs = []
        offset = 0
        for name, prefix in self.binary:  # type: ignore[union-attr]
            value = getattr(model, name)
            if value is None:
                refs.append(prefix + b"null")
                continue
            blobs.append(value if type(value) is bytes else bytes(value))
            refs.append(b'%s{"$bin":[%d,%d]}' % (prefix, offset, len(value)))
            offset += len(value)
        head = b",".join(refs)
        if self.only_binary:
            text = b"{" + head + b"}"
        else:  # same JSON as before for the other fields (pydantic-core, non-finite as constants)
            rest = pydantic_core.to_json(self.serializer.to_python(model, exclude=self.exclude))
            text = b"{" + head + (b"," + rest[1:] if len(rest) > 2 else b"}")
        return b"".join((text, b"\0", *blobs)) if blobs else text

    def _encode_single(self, model: BaseModel) -> bytes:
        # one bytes field and nothing else: what _encode_binary writes, without its loop
        name, template = self.single  # type: ignore[misc]
        value = getattr(model, name)
        if value is None:
            return self._encode_binary(model)
        blob = value if type(value) is bytes else bytes(value)
        return template % len(blob) + blob

    def _decode_binary(self, payload: bytes) -> BaseModel:
        end = payload.find(0)
        if end < 0:
            text, blobs = payload, b""
        else:
            blobs = payload[end + 1 :]
            single = self.single
            # exactly what _encode_single writes (the first NUL ends the JSON): the parse is
            # known, skip it
            if single is not None and payload.startswith(single[1] % len(blobs)):
                return self.validator.validate_python({single[0]: blobs})  # type: ignore[no-any-return]
            text = payload[:end]
        data = pydantic_core.from_json(text or b"{}")
        if isinstance(data, dict):
            for name, _ in self.binary:  # type: ignore[union-attr]
                ref = data.get(name)
                if type(ref) is dict:
                    data[name] = _paste(ref, blobs)
            return self.validator.validate_python(data)  # type: ignore[no-any-return]
        return self.validator.validate_python(_paste(data, blobs))  # type: ignore[no-any-return]


_PLANS: dict[type[BaseModel], _Plan] = {}


def _plan(model: type[BaseModel]) -> _Plan:
    plan = _PLANS.get(model)
    if plan is None:
        plan = _PLANS[model] = _Plan(model)
    return plan


def encoder(model: type[BaseModel]) -> Callable[[BaseModel], bytes]:
    """The :func:`encode_model` of instances of ``model``, chosen once (hot paths keep it)."""
    return _plan(model).encode


def decoder(model: type[BaseModel]) -> Callable[[bytes], BaseModel]:
    """The :func:`decode_model` of ``model``, chosen once: ``decoder(m)(payload)``."""
    return _plan(model).decode


def encode_model(model: BaseModel) -> bytes:
    """The payload of ``model``: its JSON, then (when it holds bytes) a NUL and the binary area."""
    return (_PLANS.get(type(model)) or _plan(type(model))).encode(model)


def decode_model(model: type[BaseModel], payload: bytes) -> BaseModel:
    """Validate ``payload`` as ``model``; raises pydantic ``ValidationError`` or ``ValueError``
    for malformed JSON or binary references."""
    return (_PLANS.get(model) or _plan(model)).decode(payload)


# ---------------------------------------------------------------------------------------- errors

_CODES: dict[str, type[errors.CallError]] = {
    cls.code: cls
    for cls in (
        errors.NotFound,
        errors.Unavailable,
        errors.CallTimeout,
        errors.Busy,
        errors.Disabled,
        errors.Stopped,
        errors.InvalidArgument,
        errors.InterfaceMismatch,
        errors.RemoteError,
    )
}


def encode_error(exc: BaseException, object_name: str, operation: str, tb: str = "") -> bytes:
    """JSON of an error reply: ``{"code", "object", "operation", "message", ...}``.

    ``code`` is ``idl_exception`` (plus ``exception`` = IDL scoped name and ``fields``) for a
    declared exception, one of the :mod:`o2ca2.errors` codes for framework errors, and
    ``remote_error`` (plus ``remote_type`` and ``traceback``) for anything else.
    """
    body: dict[str, Any] = {"object": object_name, "operation": operation}
    if isinstance(exc, errors.IdlException):
        body |= {
            "code": "idl_exception",
            "exception": exc.idl_name or type(exc).__name__,
            "fields": exc.fields.model_dump(mode="json"),
            "message": str(exc),
        }
    elif isinstance(exc, errors.CallError):
        body |= {"code": exc.code, "message": exc.detail}
        if isinstance(exc, errors.RemoteError):
            body |= {"remote_type": exc.remote_type, "traceback": exc.remote_traceback}
    else:
        body |= {
            "code": "remote_error",
            "message": f"{type(exc).__name__}: {exc}",
            "remote_type": type(exc).__name__,
            "traceback": tb,
        }
    return json.dumps(body, default=str).encode()


def decode_error(
    payload: bytes,
    object_name: str,
    operation: str,
    exceptions: typing.Mapping[str, type[errors.IdlException]] | None = None,
) -> Exception:
    """The exception an error reply stands for (a generated IDL exception class when known)."""
    try:
        body = json.loads(payload)
        if not isinstance(body, dict):
            raise ValueError("not an object")
    except ValueError:
        text = payload.decode("utf-8", "replace")
        if text.strip().lower() == "timeout":
            return errors.CallTimeout(object_name, operation, "no reply within the timeout")
        return errors.RemoteError(object_name, operation, f"undecodable error reply: {text:.200}")
    code = body.get("code", "remote_error")
    message = str(body.get("message", ""))
    if code == "idl_exception":
        cls = (exceptions or {}).get(str(body.get("exception", "")))
        if cls is not None:
            try:
                return cls(**(body.get("fields") or {}))
            except Exception:
                pass
        return errors.RemoteError(object_name, operation, message, str(body.get("exception")))
    cls = _CODES.get(code, errors.RemoteError)
    if cls is errors.RemoteError:
        return errors.RemoteError(
            object_name, operation, message, body.get("remote_type", ""), body.get("traceback", "")
        )
    return cls(object_name, operation, message)
