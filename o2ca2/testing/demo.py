"""A small demo object exercising every feature of the runtime (tests, benchmarks, docs).

Interface ``demo::Counter`` (written by hand in the generated shape; see ``testing/spec.py``):

    exception TooBig { long value; long limit; };
    @period(0.05) interface Counter {
      long add(in long n /* -1000..1000 */) raises (TooBig);   // count += n, returns count
      void reset();
      oneway void poke(in string note);
      double divide(in double a, in double b, out double remainder);
      void sleep(in double seconds);                           // holds the object [s]
      sequence<octet> echo(in sequence<octet> data);
      void fail(in string message);                            // raises an undeclared error
      @allowed_when_disabled string hello(in string who);
      @published readonly attribute long count;
      attribute double gain;
    };
"""

from __future__ import annotations

import abc
import time
from typing import Annotated, ClassVar

from pydantic import BaseModel, Field

from o2ca2.errors import IdlException
from o2ca2.interface import InterfaceSpec, Skeleton, Stub, Tick
from o2ca2.testing.spec import attribute, interface, op

__all__ = ["COUNTER", "Counter", "CounterSkeleton", "CounterStub", "Relay", "TooBig"]


class _TooBigFields(BaseModel):
    value: int
    limit: int


class TooBig(IdlException):
    """demo::TooBig"""

    idl_name = "demo::TooBig"
    fields_model = _TooBigFields


COUNTER = interface(
    "demo::Counter",
    [
        op("add", (("n", "in", Annotated[int, Field(ge=-1000, le=1000)]),), int, raises=(TooBig,)),
        op("reset"),
        op("poke", (("note", "in", str),), oneway=True),
        op("divide", (("a", "in", float), ("b", "in", float), ("remainder", "out", float)), float),
        op("sleep", (("seconds", "in", Annotated[float, Field(ge=0, le=60)]),), timeout_s=5.0),
        op("echo", (("data", "in", bytes),), bytes),
        op("fail", (("message", "in", str),)),
        op("hello", (("who", "in", str),), str, allowed_when_disabled=True),
        *attribute("count", int),
        *attribute("gain", float, readonly=False),
    ],
    period_s=0.05,
    published=("count",),
    exceptions=(TooBig,),
)


class CounterSkeleton(Skeleton):
    """What the compiler would generate for demo::Counter."""

    interface: ClassVar[InterfaceSpec] = COUNTER

    @abc.abstractmethod
    def add(self, n: int) -> int: ...
    @abc.abstractmethod
    def reset(self) -> None: ...
    @abc.abstractmethod
    def poke(self, note: str) -> None: ...
    @abc.abstractmethod
    def divide(self, a: float, b: float) -> tuple[float, float]: ...
    @abc.abstractmethod
    def sleep(self, seconds: float) -> None: ...
    @abc.abstractmethod
    def echo(self, data: bytes) -> bytes: ...
    @abc.abstractmethod
    def fail(self, message: str) -> None: ...
    @abc.abstractmethod
    def hello(self, who: str) -> str: ...
    @abc.abstractmethod
    def count(self) -> int: ...
    @abc.abstractmethod
    def gain(self) -> float: ...
    @abc.abstractmethod
    def set_gain(self, value: float) -> None: ...
    @abc.abstractmethod
    def step(self, tick: Tick) -> None: ...


class CounterStub(Stub):
    """What the compiler would generate for demo::Counter."""

    interface: ClassVar[InterfaceSpec] = COUNTER

    def add(self, n: int, *, timeout: float | None = None) -> int:
        return self._call["add"]({"n": n}, timeout).result

    def reset(self, *, timeout: float | None = None) -> None:
        self._call["reset"]({}, timeout)

    def poke(self, note: str, *, timeout: float | None = None) -> None:
        self._call["poke"]({"note": note}, timeout)

    def divide(self, a: float, b: float, *, timeout: float | None = None) -> tuple[float, float]:
        reply = self._call["divide"]({"a": a, "b": b}, timeout)
        return reply.result, reply.remainder

    def sleep(self, seconds: float, *, timeout: float | None = None) -> None:
        self._call["sleep"]({"seconds": seconds}, timeout)

    def echo(self, data: bytes, *, timeout: float | None = None) -> bytes:
        return self._call["echo"]({"data": data}, timeout).result

    def fail(self, message: str, *, timeout: float | None = None) -> None:
        self._call["fail"]({"message": message}, timeout)

    def hello(self, who: str, *, timeout: float | None = None) -> str:
        return self._call["hello"]({"who": who}, timeout).result

    def _get_count(self, *, timeout: float | None = None) -> int:
        return self._call["_get_count"]({}, timeout).result

    @property
    def count(self) -> int:
        return self._get_count()

    @property
    def gain(self) -> float:
        return self._call["_get_gain"]({}, None).result

    @gain.setter
    def gain(self, value: float) -> None:
        self._call["_set_gain"]({"value": value}, None)


class Counter(CounterSkeleton):
    """The demo implementation: a counter, stepped every period (``steps`` counts them)."""

    # arguments for the generated stub tests (o2ca2.testing.stubtests); fail() always raises
    o2ca2_examples: ClassVar[dict] = {"divide": {"a": 7.0, "b": 2.0}, "fail": None}

    def __init__(self, limit: int = 500, step_work_s: float = 0.0) -> None:
        self._count = 0
        self._gain = 1.0
        self.limit = limit
        self.step_work_s = step_work_s  # busy time per step [s, wall]: to provoke overruns
        self.steps = 0
        self.pokes: list[str] = []

    def add(self, n: int) -> int:
        if abs(self._count + n) > self.limit:
            raise TooBig(value=self._count + n, limit=self.limit)
        self._count += n
        return self._count

    def reset(self) -> None:
        self._count = 0

    def poke(self, note: str) -> None:
        self.pokes.append(note)

    def divide(self, a: float, b: float) -> tuple[float, float]:
        return a // b, a % b

    def sleep(self, seconds: float) -> None:
        time.sleep(seconds)

    def echo(self, data: bytes) -> bytes:
        return data

    def fail(self, message: str) -> None:
        raise ValueError(message)

    def hello(self, who: str) -> str:
        return f"hello {who}"

    def count(self) -> int:
        return self._count

    def gain(self) -> float:
        return self._gain

    def set_gain(self, value: float) -> None:
        self._gain = value

    def step(self, tick: Tick) -> None:
        self.steps += 1
        if self.step_work_s:
            end = time.perf_counter() + self.step_work_s
            while time.perf_counter() < end:
                pass


class Relay(Counter):
    """A counter whose ``add`` forwards to another counter (a call made from a request)."""

    def __init__(self, peer: CounterStub) -> None:
        super().__init__()
        self.peer = peer

    def add(self, n: int) -> int:
        return self.peer.add(n)
