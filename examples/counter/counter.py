# Generated from examples/counter/counter.idl by o2ca2 0.1 — do not edit.
"""A counter: the smallest object with both threads (README, "The framework in one example")."""

from __future__ import annotations

from abc import abstractmethod
from typing import Annotated

from pydantic import Field

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct, Int32
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub, Tick

__all__ = [
    "COUNTER_INTERFACE",
    "CounterSkeleton",
    "CounterStub",
    "Reading",
    "Step",
    "TooBig",
    "TooBigFields",
]


class TooBigFields(IdlStruct):
    """Members of the IDL exception ``examples::TooBig``."""

    count: Int32 = 0
    """the count before the addition"""
    limit: Int32 = 0
    """the largest count allowed"""


class TooBig(IdlException):
    """An addition that would pass the counter's limit (it is refused, the count unchanged)."""

    idl_name = "examples::TooBig"
    fields_model = TooBigFields
    count: Int32
    limit: Int32


Step = Annotated[Int32, Field(ge=-100, le=100)]
"""What one addition may add."""


class Reading(IdlStruct):
    """What the counter publishes after each period."""

    count: Int32 = 0
    rate_per_s: float = 0.0
    """additions over the last period [1/s]"""
    stamp_s: float = 0.0
    """o2ca2 clock time of the reading [s]"""


class _Counter_add_Args(IdlStruct):
    """Arguments of ``examples::Counter::add``."""

    n: Step


class _Counter_add_Reply(IdlStruct):
    """Reply of ``examples::Counter::add``."""

    result: Int32


class _Counter_reset_Args(IdlStruct):
    """Arguments of ``examples::Counter::reset``."""


class _Counter_reset_Reply(IdlStruct):
    """Reply of ``examples::Counter::reset``."""


class _Counter_get_reading_Args(IdlStruct):
    """Arguments of ``examples::Counter::_get_reading``."""


class _Counter_get_reading_Reply(IdlStruct):
    """Reply of ``examples::Counter::_get_reading``."""

    result: Reading


_COUNTER_IDL = (
    "@period(value=0.5) interface examples::Counter {\n"
    "  int32 add(in examples::Step n) raises (examples::TooBig);\n"
    "  void reset();\n"
    "  @published readonly attribute examples::Reading reading;\n"
    "};\n"
    "struct examples::Reading {\n"
    "  int32 count;\n"
    "  double rate_per_s;\n"
    "  double stamp_s;\n"
    "};\n"
    "@range(max=100, min=-100) typedef int32 examples::Step;\n"
    "exception examples::TooBig {\n"
    "  int32 count;\n"
    "  int32 limit;\n"
    "};\n"
)

COUNTER_INTERFACE = InterfaceSpec(
    name="examples::Counter",
    idl_text=_COUNTER_IDL,
    version_hash="039e3c7dbf8d95a7",
    operations={
        "add": OperationSpec(
            name="add",
            method="add",
            kind="operation",
            parameters=(ParameterSpec("n", "in", Step),),
            args_model=_Counter_add_Args,
            reply_model=_Counter_add_Reply,
            has_result=True,
            raises=(TooBig,),
            doc="Add n to the count; returns the new count.",
        ),
        "reset": OperationSpec(
            name="reset",
            method="reset",
            kind="operation",
            parameters=(),
            args_model=_Counter_reset_Args,
            reply_model=_Counter_reset_Reply,
            has_result=False,
            doc="Set the count back to 0.",
        ),
        "_get_reading": OperationSpec(
            name="_get_reading",
            method="reading",
            kind="getter",
            parameters=(),
            args_model=_Counter_get_reading_Args,
            reply_model=_Counter_get_reading_Reply,
            has_result=True,
            allowed_when_disabled=True,
            doc="Published after every period (`o2ca2 watch counter reading`).",
        ),
    },
    period_s=0.5,
    published=("reading",),
    exceptions={
        "examples::TooBig": TooBig,
    },
)


class CounterSkeleton(Skeleton):
    """IDL interface ``examples::Counter``.

    Periodic thread: default period 0.5 s.
    """

    interface = COUNTER_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def add(self, n: Step) -> Int32:
        """Add n to the count; returns the new count.

        Raises: TooBig.
        """

    @abstractmethod
    def reset(self) -> None:
        """Set the count back to 0."""

    @abstractmethod
    def reading(self) -> Reading:
        """Published after every period (`o2ca2 watch counter reading`)."""


class CounterStub(Stub):
    """IDL interface ``examples::Counter``."""

    interface = COUNTER_INTERFACE

    def add(self, n: Step, *, timeout: float | None = None) -> Int32:
        """Add n to the count; returns the new count.

        Raises: TooBig.
        """
        return self._call["add"]({"n": n}, timeout).result

    def reset(self, *, timeout: float | None = None) -> None:
        """Set the count back to 0."""
        self._call["reset"]({}, timeout)

    def reading(self, *, timeout: float | None = None) -> Reading:
        """Published after every period (`o2ca2 watch counter reading`)."""
        return self._call["_get_reading"]({}, timeout).result
