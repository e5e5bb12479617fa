"""Running one operation on an object: argument unpacking, reply building, error mapping."""

from __future__ import annotations

import traceback
from typing import Any

from pydantic import BaseModel, ValidationError

from o2ca2 import errors
from o2ca2.interface import OperationSpec

__all__ = ["invalid_argument", "invoke"]


def invalid_argument(
    exc: ValidationError, object_name: str, operation: str
) -> errors.InvalidArgument:
    """An :class:`InvalidArgument` naming the first failing field and its constraint."""
    parts = []
    for err in exc.errors()[:3]:
        field = ".".join(str(p) for p in err.get("loc", ())) or "(arguments)"
        parts.append(f"{field}: {err.get('msg', 'invalid')}")
    more = f" (+{exc.error_count() - 3} more)" if exc.error_count() > 3 else ""
    return errors.InvalidArgument(object_name, operation, "; ".join(parts) + more)


def _plan(op: OperationSpec) -> tuple[tuple[str, ...], tuple[str, ...]]:
    entry = _PLANS.get(id(op))
    if entry is None or entry[0] is not op:
        ins = tuple(p.name for p in op.parameters if p.direction != "out")
        names = (("result",) if op.has_result else ()) + op.out_names
        entry = _PLANS[id(op)] = (op, (ins, names))  # keeps op alive: the id stays unique
    return entry[1]


_PLANS: dict[int, tuple[OperationSpec, tuple[tuple[str, ...], tuple[str, ...]]]] = {}


def invoke(obj: Any, op: OperationSpec, args: BaseModel, object_name: str) -> BaseModel | None:
    """Call ``obj``'s method for ``op`` with ``args``; return the reply model (None if oneway).

    Exceptions from the method propagate unchanged; a return value that does not fit the reply
    model becomes a :class:`RemoteError` (a bug in the object, not in the caller).
    """
    ins, names = _plan(op)
    returned = getattr(obj, op.method)(*[getattr(args, n) for n in ins])
    if op.oneway:
        return None
    if not names:
        return op.reply_model()
    if len(names) == 1:
        fields = {names[0]: returned}
    else:
        if not isinstance(returned, tuple | list) or len(returned) != len(names):
            raise errors.RemoteError(
                object_name, op.name, f"{op.method}() must return a tuple of {len(names)} values"
            )
        fields = dict(zip(names, returned, strict=True))
    try:
        return op.reply_model(**fields)
    except ValidationError as exc:
        raise errors.RemoteError(
            object_name,
            op.name,
            f"{op.method}() returned a bad value: {exc.errors()[0].get('msg')}",
            "ValidationError",
            traceback.format_exc(),
        ) from None
