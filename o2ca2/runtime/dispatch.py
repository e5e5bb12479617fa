"""Running one operation on an object: argument unpacking, reply building, error mapping."""

from __future__ import annotations

import operator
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


class _Plan:
    """What :func:`invoke` needs about one operation, computed once."""

    __slots__ = ("getter", "n_in", "names", "op", "validate")

    def __init__(self, op: OperationSpec) -> None:
        ins = tuple(p.name for p in op.parameters if p.direction != "out")
        self.op = op  # keeps op alive, so that its id stays unique
        self.n_in = len(ins)
        self.getter = operator.attrgetter(*ins) if ins else None
        self.names = (("result",) if op.has_result else ()) + op.out_names
        self.validate = op.reply_model.__pydantic_validator__.validate_python


_PLANS: dict[int, _Plan] = {}


def _plan(op: OperationSpec) -> _Plan:
    plan = _PLANS.get(id(op))
    if plan is None or plan.op is not op:
        plan = _PLANS[id(op)] = _Plan(op)
    return plan


def invoke(obj: Any, op: OperationSpec, args: BaseModel, object_name: str) -> BaseModel | None:
    """Call ``obj``'s method for ``op`` with ``args``; return the reply model (None if oneway).

    Exceptions from the method propagate unchanged; a return value that does not fit the reply
    model becomes a :class:`RemoteError` (a bug in the object, not in the caller).
    """
    plan = _PLANS.get(id(op))
    if plan is None or plan.op is not op:
        plan = _plan(op)
    method = getattr(obj, op.method)
    n_in = plan.n_in
    if n_in == 1:
        returned = method(plan.getter(args))  # type: ignore[misc]
    elif n_in:
        returned = method(*plan.getter(args))  # type: ignore[misc]
    else:
        returned = method()
    if op.oneway:
        return None
    names = plan.names
    if len(names) == 1:
        fields = {names[0]: returned}
    elif not names:
        fields = {}
    else:
        if not isinstance(returned, tuple | list) or len(returned) != len(names):
            raise errors.RemoteError(
                object_name, op.name, f"{op.method}() must return a tuple of {len(names)} values"
            )
        fields = dict(zip(names, returned, strict=True))
    try:
        return plan.validate(fields)  # type: ignore[no-any-return]
    except ValidationError as exc:
        raise errors.RemoteError(
            object_name,
            op.name,
            f"{op.method}() returned a bad value: {exc.errors()[0].get('msg')}",
            "ValidationError",
            traceback.format_exc(),
        ) from None
