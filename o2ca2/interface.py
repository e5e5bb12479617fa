"""What generated code is made of: the contract between the IDL compiler and the runtime.

The compiler emits, per IDL interface, an :class:`InterfaceSpec` constant, an ``XxxSkeleton``
subclass of :class:`Skeleton` and an ``XxxStub`` subclass of :class:`Stub`. The runtime dispatches
requests from the spec's operations table; stubs delegate every call to a :class:`Caller`, which the
transport layer provides (in-process, in-memory or Zenoh). Nothing here knows about any transport.

Operation argument and reply encoding:

* ``OperationSpec.args_model`` is a pydantic model with one field per ``in`` and ``inout``
  parameter, in declaration order; validating a request is ``args_model.model_validate(...)``.
* ``OperationSpec.reply_model`` has a field ``result`` (absent for ``void``) followed by one field
  per ``inout`` and ``out`` parameter, in declaration order.
* A stub returns, as the CORBA Python mapping does: nothing for ``void`` without outs; the result
  alone when there are no outs; otherwise a tuple ``(result, out1, out2, ...)`` (without ``result``
  for ``void``); a single out of a ``void`` operation is returned alone.
* Attributes become operations named ``_get_<attr>`` (and ``_set_<attr>`` when not readonly), as in
  CORBA; the skeleton method for ``_get_x`` is ``x()`` and for ``_set_x`` is ``set_x(value)``.
"""

from __future__ import annotations

import abc
import functools
import logging
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, Literal, Protocol

from pydantic import BaseModel, ValidationError

from o2ca2.errors import IdlException

__all__ = [
    "Caller",
    "InterfaceSpec",
    "OperationCall",
    "OperationSpec",
    "ParameterSpec",
    "Skeleton",
    "Stub",
    "Tick",
    "bind_operation",
    "invalid_arguments",
    "unpack_reply",
]

Direction = Literal["in", "out", "inout"]
OperationKind = Literal["operation", "getter", "setter"]


@dataclass(frozen=True)
class ParameterSpec:
    """One operation parameter: its name, direction and Python type annotation."""

    name: str
    direction: Direction
    annotation: Any


@dataclass(frozen=True)
class OperationSpec:
    """One callable entry of an interface's operations table."""

    name: str  # wire name: "set_velocity", "_get_reading", "_set_gain"
    method: str  # skeleton method the runtime calls: "set_velocity", "reading", "set_gain"
    kind: OperationKind
    parameters: tuple[ParameterSpec, ...]
    args_model: type[BaseModel]  # in + inout parameters
    reply_model: type[BaseModel]  # "result" (unless void) + inout + out parameters
    has_result: bool
    raises: tuple[type[IdlException], ...] = ()
    oneway: bool = False
    timeout_s: float | None = None  # from @timeout; None = the system default
    allowed_when_disabled: bool = False  # getters are always allowed when disabled
    doc: str = ""

    @functools.cached_property
    def out_names(self) -> tuple[str, ...]:
        """Names of the values that come back besides the result (inout then out, in order)."""
        return tuple(p.name for p in self.parameters if p.direction != "in")

    @functools.cached_property
    def validate_args(self) -> Callable[[dict[str, Any]], BaseModel]:
        """``args_model``'s own validator (what ``args_model(**kwargs)`` runs), looked up once:
        ``validate_args(kwargs)`` builds the same validated model without a Python frame."""
        model = self.args_model
        if not model.__pydantic_complete__:
            model.model_rebuild()  # the real validator, not pydantic's placeholder
        return model.__pydantic_validator__.validate_python  # type: ignore[no-any-return]


@dataclass(frozen=True)
class InterfaceSpec:
    """Everything the runtime and clients need to know about one IDL interface."""

    name: str  # fully scoped: "actuators::Thruster"
    idl_text: str  # normalized IDL text of the interface and the types it uses
    version_hash: str  # hash of idl_text: changes with any type or signature change
    operations: Mapping[str, OperationSpec]
    period_s: float | None = None  # @period: the periodic thread's default period
    priority: int | None = None  # @priority: default priority of the object's threads
    published: tuple[str, ...] = ()  # @published attributes, published after every step
    bases: tuple[str, ...] = ()  # fully scoped names of inherited interfaces
    exceptions: Mapping[str, type[IdlException]] = field(default_factory=dict)
    doc: str = ""

    @property
    def periodic(self) -> bool:
        """True when the interface declares a periodic thread (``@period``)."""
        return self.period_s is not None


@dataclass(frozen=True)
class Tick:
    """What the periodic thread passes to ``step``: times on the o2ca2 clock [s]."""

    index: int  # step number, from 0
    scheduled_s: float  # the deadline this step was released at
    actual_s: float  # when it really started
    period_s: float

    @property
    def lateness_s(self) -> float:
        """How late the step started [s] (never negative)."""
        return max(0.0, self.actual_s - self.scheduled_s)


class Skeleton(abc.ABC):
    """Base of every generated ``XxxSkeleton``: an object implements it.

    Generated subclasses set ``interface`` and declare one abstract method per operation and
    attribute getter, so a class missing one cannot be instantiated. An interface with ``@period``
    also declares ``step(tick)``.
    """

    interface: ClassVar[InterfaceSpec]

    # What the runtime offers object code (set when served; harmless before). Names start with
    # a verb no IDL operation of this project uses; runtime internals use the ``_o2ca2_`` prefix.
    _o2ca2_servant: Any = None

    @property
    def object_name(self) -> str:
        """The name this object is served under ("" before it is served)."""
        servant = self._o2ca2_servant
        return servant.name if servant is not None else ""

    @property
    def clock(self) -> Any:
        """The o2ca2 clock (:class:`o2ca2.clock.Clock`): ``self.clock.now()`` [s]."""
        from o2ca2.clock import clock

        return clock

    @property
    def log(self) -> logging.Logger:
        """The object's logger: ``o2ca2.object.<name>``."""
        return logging.getLogger(f"o2ca2.object.{self.object_name or type(self).__name__}")

    def notify(self, kind: str, message: str, **data: Any) -> None:
        """Publish a notification ``kind`` (e.g. ``"leak_detected"``) with JSON-able ``data``."""
        servant = self._o2ca2_servant
        if servant is not None:
            servant.notify(kind, message, **data)
        else:
            self.log.info("%s: %s", kind, message)

    def publish(self, attribute: str) -> None:
        """Publish ``attribute`` now (``@published`` ones are also published after every step).

        ``bytes`` fields (``sequence<octet>``, e.g. camera frames) travel as raw binary.
        """
        servant = self._o2ca2_servant
        if servant is not None:
            servant.publish(attribute)


# A stub's call of one operation, bound once per stub and operation: takes the ``in`` and
# ``inout`` arguments by name (not yet validated) and the caller's timeout (None: the
# operation's own, else the system default); returns the reply model (None for oneway).
OperationCall = Callable[[dict[str, Any], float | None], BaseModel | None]


class Caller(Protocol):
    """Carries a stub's call to the object: implemented by the transports.

    A caller may also offer ``bind(op, object_name) -> OperationCall``: one operation's call
    prepared once (its validator, codec, key and timeout looked up in advance), which stubs then
    use for every call of that operation. Without it, :func:`bind_operation` builds one on
    :meth:`call`.
    """

    def call(self, op: OperationSpec, args: BaseModel, timeout_s: float | None) -> BaseModel | None:
        """Run ``op`` with validated ``args``; return the reply model (None for oneway)."""
        ...


def invalid_arguments(exc: ValidationError, object_name: str, operation: str) -> Exception:
    """The :class:`~o2ca2.errors.InvalidArgument` a stub raises for arguments that fail
    validation (naming the field and the constraint)."""
    from o2ca2.runtime.dispatch import invalid_argument

    return invalid_argument(exc, object_name or "?", operation)


def bind_operation(caller: Caller, op: OperationSpec, object_name: str) -> OperationCall:
    """``op``'s :data:`OperationCall` on ``caller``: its own ``bind`` when it has one, else the
    arguments validated here and handed to ``caller.call`` with the operation's timeout."""
    bind = getattr(caller, "bind", None)
    if bind is not None:
        return bind(op, object_name)  # type: ignore[no-any-return]
    validate, default_timeout_s, call = op.validate_args, op.timeout_s, caller.call

    def operation_call(arguments: dict[str, Any], timeout: float | None) -> BaseModel | None:
        try:
            args = validate(arguments)  # = op.args_model(**arguments)
        except ValidationError as exc:
            raise invalid_arguments(exc, object_name, op.name) from None
        return call(op, args, timeout if timeout is not None else default_timeout_s)

    return operation_call


def unpack_reply(op: OperationSpec, reply: BaseModel | None) -> Any:
    """Turn a reply model into what a stub returns (the CORBA Python mapping, see module doc)."""
    if reply is None:
        return None
    outs = op.out_names
    if not outs:  # the common case: the result alone, or nothing
        return reply.result if op.has_result else None  # type: ignore[attr-defined]
    values = [reply.result] if op.has_result else []  # type: ignore[attr-defined]
    values += [getattr(reply, name) for name in outs]
    if len(values) == 1:
        return values[0]
    return tuple(values)


class _OperationCalls(dict[str, OperationCall]):
    """A stub's bound calls by operation name, each bound on its first use."""

    __slots__ = ("_caller", "_object_name", "_operations")

    def __init__(self, caller: Caller, interface: InterfaceSpec, object_name: str) -> None:
        super().__init__()
        self._caller, self._object_name = caller, object_name
        self._operations = interface.operations

    def __missing__(self, operation: str) -> OperationCall:
        op = self._operations[operation]
        bound = self[operation] = bind_operation(self._caller, op, self._object_name)
        return bound


class Stub:
    """Base of every generated ``XxxStub``: typed methods that delegate to a :class:`Caller`.

    ``object_name`` is the name the object is registered under; it appears in every error.
    A generated method calls ``self._call["<operation>"](arguments, timeout)`` (see
    :data:`OperationCall`) and unpacks the reply model itself; hand-written stubs may use
    :meth:`_invoke` instead.
    """

    interface: ClassVar[InterfaceSpec]

    def __init__(self, caller: Caller, object_name: str = "") -> None:
        self._caller = caller
        self.object_name = object_name
        self._call: dict[str, OperationCall] = _OperationCalls(caller, self.interface, object_name)

    def _invoke(self, operation: str, timeout: float | None, /, **arguments: Any) -> Any:
        """Call ``operation`` with keyword ``arguments``; returns what a stub method returns."""
        reply = self._call[operation](arguments, timeout)
        return unpack_reply(self.interface.operations[operation], reply)

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.object_name or '?'} ({self.interface.name})>"
