"""Running one operation on an object: argument unpacking, reply building, error mapping."""

from __future__ import annotations

import operator
import traceback
from typing import Any

from pydantic import BaseModel, ValidationError

from o2ca2 import errors
from o2ca2.interface import OperationSpec
from o2ca2.transport.codec import decoder, encoder

__all__ = ["Dispatch", "dispatch", "invalid_argument", "invoke"]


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


class Dispatch:
    """One operation as a served object runs it, prepared once: the decoder of its request,
    the skeleton method and how its arguments are taken from the model, how the reply is built
    and validated, and the encoder of that reply."""

    __slots__ = (
        "decode",
        "encode",
        "getter",
        "method",
        "n_in",
        "name",
        "names",
        "oneway",
        "op",
        "run",
        "validate",
    )

    def __init__(self, op: OperationSpec) -> None:
        ins = tuple(p.name for p in op.parameters if p.direction != "out")
        self.op = op  # (also keeps op alive, so that its id stays unique in _DISPATCH)
        self.name, self.method, self.oneway = op.name, op.method, op.oneway
        self.n_in = len(ins)
        self.getter = operator.attrgetter(*ins) if ins else None
        self.names = (("result",) if op.has_result else ()) + op.out_names
        self.validate = op.reply_model.__pydantic_validator__.validate_python
        self.decode = decoder(op.args_model)  # payload -> args model
        self.encode = encoder(op.reply_model)  # reply model -> payload
        # run(obj, args, object_name): the shortest form for this operation's shape
        self.run = self._run_one if self.n_in == 1 and len(self.names) == 1 else self._run_any
        if self.oneway:
            self.run = self._run_any

    def _run_one(self, obj: Any, args: BaseModel, object_name: str) -> BaseModel | None:
        # one argument, one value back (e.g. ``long add(in long n)``): _run_any, in short
        returned = getattr(obj, self.method)(self.getter(args))  # type: ignore[misc]
        try:
            return self.validate({self.names[0]: returned})  # type: ignore[no-any-return]
        except ValidationError as exc:
            raise self._bad_value(exc, object_name) from None

    def _run_any(self, obj: Any, args: BaseModel, object_name: str) -> BaseModel | None:
        """Call ``obj``'s method with ``args``; return the reply model (None if oneway).

        Exceptions from the method propagate unchanged; a return value that does not fit the
        reply model becomes a :class:`RemoteError` (a bug in the object, not in the caller).
        """
        method = getattr(obj, self.method)
        n_in = self.n_in
        if n_in == 1:
            returned = method(self.getter(args))  # type: ignore[misc]
        elif n_in:
            returned = method(*self.getter(args))  # type: ignore[misc]
        else:
            returned = method()
        if self.oneway:
            return None
        names = self.names
        if len(names) == 1:
            fields = {names[0]: returned}
        elif not names:
            fields = {}
        else:
            if not isinstance(returned, tuple | list) or len(returned) != len(names):
                raise errors.RemoteError(
                    object_name,
                    self.name,
                    f"{self.method}() must return a tuple of {len(names)} values",
                )
            fields = dict(zip(names, returned, strict=True))
        try:
            return self.validate(fields)  # type: ignore[no-any-return]
        except ValidationError as exc:
            raise self._bad_value(exc, object_name) from None

    def _bad_value(self, exc: ValidationError, object_name: str) -> errors.RemoteError:
        return errors.RemoteError(
            object_name,
            self.name,
            f"{self.method}() returned a bad value: {exc.errors()[0].get('msg')}",
            "ValidationError",
            traceback.format_exc(),
        )


_DISPATCH: dict[int, Dispatch] = {}


def dispatch(op: OperationSpec) -> Dispatch:
    """The :class:`Dispatch` of ``op`` (made once per operation)."""
    found = _DISPATCH.get(id(op))
    if found is None or found.op is not op:
        found = _DISPATCH[id(op)] = Dispatch(op)
    return found


def invoke(obj: Any, op: OperationSpec, args: BaseModel, object_name: str) -> BaseModel | None:
    """Call ``obj``'s method for ``op`` with ``args``; return the reply model (None if oneway).

    See :meth:`Dispatch._run_any`."""
    found = _DISPATCH.get(id(op))
    if found is None or found.op is not op:
        found = dispatch(op)
    return found.run(obj, args, object_name)
