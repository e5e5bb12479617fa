"""Example values for IDL-mapped Python types: one valid value, and values that break a constraint.

Used by the generated stub tests. Works on the annotations the compiler emits (``Annotated`` ints
with ``Field(ge=, le=)``, ``MaxLen``, ``bytes``, enums, structs with defaults, lists, tuples).
"""

from __future__ import annotations

import enum
import types
import typing
from typing import Any

import annotated_types as at
from pydantic import BaseModel, TypeAdapter, ValidationError

__all__ = ["NoExample", "constraint_violations", "example"]


class NoExample(Exception):
    """No valid example value could be built for a type."""


def _split(annotation: Any) -> tuple[Any, list[Any]]:
    """(base type, flat list of annotated_types constraints)."""
    metadata: list[Any] = []
    while typing.get_origin(annotation) is typing.Annotated:
        base, *meta = typing.get_args(annotation)
        for m in meta:
            metadata.extend(getattr(m, "metadata", None) or [m])
        annotation = base
    return annotation, metadata


def _candidates(base: Any, metadata: list[Any]) -> list[Any]:
    bounds: list[Any] = []
    for m in metadata:
        if isinstance(m, at.Ge):
            bounds.append(m.ge)
        elif isinstance(m, at.Gt):
            bounds.append(m.gt + (1 if base is int else 1e-6))
        elif isinstance(m, at.Le):
            bounds.append(m.le)
        elif isinstance(m, at.Lt):
            bounds.append(m.lt - (1 if base is int else 1e-6))
    if base is bool:
        return [False, True]
    if base is int:
        return [0, 1, -1, *bounds]
    if base is float:
        return [0.0, 1.0, -1.0, *[float(b) for b in bounds]]
    if base is str:
        return ["", "a", *["a" * m.min_length for m in metadata if isinstance(m, at.MinLen)]]
    if base in (bytes, bytearray):
        return [
            b"",
            b"\x00",
            *[b"\x00" * m.min_length for m in metadata if isinstance(m, at.MinLen)],
        ]
    return []


def example(annotation: Any) -> Any:
    """A value that validates against ``annotation``; raises :class:`NoExample`."""
    base, metadata = _split(annotation)
    adapter = TypeAdapter(annotation)
    for value in _candidates(base, metadata) or [_structured(base)]:
        try:
            return adapter.validate_python(value)
        except ValidationError:
            continue
    raise NoExample(f"no example value for {annotation!r}")


def _structured(base: Any) -> Any:
    if base is None or base is type(None):
        return None
    if isinstance(base, type) and issubclass(base, enum.Enum):
        return next(iter(base))
    if isinstance(base, type) and issubclass(base, BaseModel):
        try:
            return base()
        except ValidationError:
            raise NoExample(f"{base.__name__} has no default value") from None
    origin, args = typing.get_origin(base), typing.get_args(base)
    if origin is typing.Literal:
        return args[0]
    if origin in (typing.Union, types.UnionType):
        for arg in args:
            try:
                return example(arg)
            except NoExample:
                continue
        raise NoExample(f"no branch of {base!r} has an example")
    if origin in (list, set, frozenset) or base in (list,):
        return []
    if origin is dict:
        return {}
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return ()
        return tuple(example(a) for a in args)
    raise NoExample(f"no example value for {base!r}")


def constraint_violations(annotation: Any) -> list[tuple[str, Any]]:
    """``(description, value)`` pairs that ``annotation`` must reject (bounds, lengths, types)."""
    base, metadata = _split(annotation)
    out: list[tuple[str, Any]] = []
    step = 1 if base is int else 1e-3
    for m in metadata:
        if isinstance(m, at.Ge):
            out.append((f"below ge={m.ge}", m.ge - step))
        elif isinstance(m, at.Gt):
            out.append((f"at gt={m.gt}", m.gt))
        elif isinstance(m, at.Le):
            out.append((f"above le={m.le}", m.le + step))
        elif isinstance(m, at.Lt):
            out.append((f"at lt={m.lt}", m.lt))
        elif isinstance(m, at.MaxLen):
            filler = {str: "x", bytes: b"x"}.get(base)
            if filler is not None:
                out.append((f"longer than {m.max_length}", filler * (m.max_length + 1)))
            elif typing.get_origin(base) is list:
                try:
                    item = example(typing.get_args(base)[0])
                    out.append((f"longer than {m.max_length}", [item] * (m.max_length + 1)))
                except NoExample:
                    pass
    if base in (int, float):
        out.append(("not a number", "not a number"))
    elif base is bool:
        out.append(("not a boolean", [1]))
    elif base is str:
        out.append(("not a string", {"a": 1}))
    elif isinstance(base, type) and issubclass(base, enum.Enum):
        out.append(("not a member", "__no_such_member__"))
    adapter = TypeAdapter(annotation)
    rejected = []
    for label, value in out:
        try:
            adapter.validate_python(value)
        except ValidationError:
            rejected.append((label, value))
    return rejected
