"""A lazily connected, self-healing reference to another object (used by every onboard object).

An object that depends on another (the low-level controller on localization and the thrusters, a
thruster on its motor driver) must start even when that dependency is not up yet, and must keep
running when it goes away. A :class:`Link` holds either a ready client (a stub, or any object with
the same methods — test doubles) or the *name* of an object plus the stub class to reach it with;
it connects on first use, and after a failure it waits ``retry_s`` [s] before trying again so a
periodic thread is never blocked by repeated connection attempts.

Calls go through :meth:`Link.call`, which turns every failure into :class:`LinkDown` with a
message that names the peer, so callers handle one exception type.

A :class:`Feed` is the other way to hear from a peer: it subscribes to one of its published
attributes and keeps the newest sample, so a periodic thread reads a measurement without waiting
for a reply; a thread that must act on every sample as it comes (a vision object on each camera
frame) waits for one with :meth:`Feed.wait`.
"""

from __future__ import annotations

import contextlib
import importlib
import math
import threading
import time
from collections import deque
from collections.abc import Callable
from typing import Any, Generic, TypeVar

import o2ca2
from o2ca2.clock import clock as o2ca2_clock

__all__ = ["Feed", "Link", "LinkDown", "import_stub"]

T = TypeVar("T")


class LinkDown(Exception):
    """The peer could not be reached, or the call on it failed; the message says which and why."""


def import_stub(path: str) -> type[o2ca2.Stub]:
    """Import a stub class from ``"package.module:ClassName"``."""
    module_name, _, class_name = path.partition(":")
    if not class_name:
        raise ValueError(f"import_stub: expected 'module:Class', got {path!r}")
    return getattr(importlib.import_module(module_name), class_name)


class Link(Generic[T]):
    """A client of ``target``: a ready stub/double, or a name resolved with ``stub`` on first use.

    ``stub`` is a stub class or a ``"module:Class"`` path (imported when first needed, so the
    generated module of a peer may appear after this object was written). ``connect_timeout_s``
    bounds each connection attempt [s]; ``retry_s`` is the pause after a failed attempt [s].
    ``owner`` is the object holding the link: connections are made from the system it is served
    on (the process's current system when it is not served).
    """

    def __init__(
        self,
        target: str | T,
        stub: type[o2ca2.Stub] | str | None = None,
        *,
        connect_timeout_s: float = 0.2,
        retry_s: float = 1.0,
        now: Callable[[], float] = time.monotonic,
        owner: Any = None,
    ) -> None:
        self._name = target if isinstance(target, str) else getattr(target, "object_name", "")
        self._client: T | None = None if isinstance(target, str) else target
        if isinstance(target, str) and stub is None:
            raise ValueError(f"Link({target!r}): a stub class is needed to connect by name")
        self._stub = stub
        self._connect_timeout_s = connect_timeout_s
        self._retry_s = retry_s
        self._now = now
        self._owner = owner
        self._next_attempt = 0.0
        self.last_error = ""

    @property
    def name(self) -> str:
        return self._name or "?"

    @property
    def connected(self) -> bool:
        return self._client is not None

    @property
    def timed(self) -> bool:
        """True when calls go through a stub (a peer by name, or a stub given as the client):
        only those take a ``timeout_s``."""
        return self._client is None or isinstance(self._client, o2ca2.Stub)

    def get(self) -> T:
        """The client, connecting if needed; raises :class:`LinkDown` while unreachable."""
        if self._client is not None:
            return self._client
        now = self._now()
        if now < self._next_attempt:
            raise LinkDown(f"{self.name}: unreachable ({self.last_error or 'not connected'})")
        try:
            stub = import_stub(self._stub) if isinstance(self._stub, str) else self._stub
            assert stub is not None
            self._client = o2ca2.connect(  # type: ignore[assignment]
                self._name, stub, self._connect_timeout_s, system=self._system()
            )
        except Exception as exc:  # any failure means "down"
            self.last_error = f"{type(exc).__name__}: {exc}"
            self._next_attempt = now + self._retry_s
            raise LinkDown(f"{self.name}: unreachable ({self.last_error})") from exc
        self.last_error = ""
        assert self._client is not None
        return self._client

    def _system(self) -> o2ca2.System | None:
        """The system the owning object is served on (None: the process's current system)."""
        servant = getattr(self._owner, "_o2ca2_servant", None)
        return getattr(servant, "system", None)

    def get_or_none(self) -> T | None:
        """The client if it can be had now, else None (never raises)."""
        try:
            return self.get()
        except LinkDown:
            return None

    def call(self, method: str, *args: Any, timeout_s: float | None = None, **kwargs: Any) -> Any:
        """Call ``method`` on the peer; any failure becomes :class:`LinkDown`.

        ``timeout_s`` [s, o2ca2 clock] bounds the wait for the reply when the client is a stub
        (a test double is called as is). Declared IDL exceptions of the peer are *not*
        converted: they are answers, not failures.
        """
        client = self.get()
        if timeout_s is not None and isinstance(client, o2ca2.Stub):
            kwargs["timeout"] = timeout_s
        try:
            return getattr(client, method)(*args, **kwargs)
        except o2ca2.IdlException:
            raise
        except (o2ca2.Unavailable, o2ca2.CallTimeout, o2ca2.Stopped, o2ca2.NotFound) as exc:
            self.last_error = f"{type(exc).__name__}: {exc}"
            raise LinkDown(f"{self.name}.{method}: {self.last_error}") from exc
        except o2ca2.CallError as exc:
            self.last_error = f"{type(exc).__name__}: {exc}"
            raise LinkDown(f"{self.name}.{method}: {self.last_error}") from exc


class Feed(Generic[T]):
    """The latest value a peer publishes on one attribute, received by subscription.

    Reading it never blocks and never makes a call: a periodic thread that needs another
    object's measurement (the controllers: localization and target tracking, published after
    each of their steps) takes the newest sample it has, and judges it by its own time stamp.
    ``target`` is the peer's name; ``stub`` (class or ``"module:Class"``) gives the interface
    that decodes the samples; ``owner`` is the object holding the feed (the subscription is
    made on the system it is served on, or on ``system`` when given). The subscription is
    declared on the first :meth:`latest` (so the owner may be constructed before it is served)
    and again ``retry_s`` [s] after a failure. ``keep`` > 1 also keeps the last ``keep``
    samples for :meth:`drain` (a consumer that must see every sample, e.g. every camera frame).
    Each sample's arrival time on the o2ca2 clock [s] is kept with it (:meth:`latest_timed`,
    :meth:`drain_timed`): how long a sample took to get here is measured from it (a peer that
    publishes an unchanged value again, e.g. after a periodic step with nothing new, does not
    make the latest value look newer).

    A ready client (a stub or a test double) cannot be watched: :attr:`watching` is False and
    the caller reads it with :class:`Link` calls instead.
    """

    def __init__(
        self,
        target: str | Any,
        attribute: str,
        stub: type[o2ca2.Stub] | str,
        *,
        owner: Any = None,
        keep: int = 1,
        retry_s: float = 1.0,
        now: Callable[[], float] = time.monotonic,
        system: o2ca2.System | None = None,
    ) -> None:
        self.watching = isinstance(target, str)
        self._system = system
        self._name = target if isinstance(target, str) else getattr(target, "object_name", "")
        self._attribute = attribute
        self._stub = stub
        self._owner = owner
        self._retry_s = retry_s
        self._now = now
        self._next_attempt = 0.0
        self._handle: Any = None
        self._subscribing = threading.Lock()
        self._lock = threading.Lock()
        self._arrived = threading.Condition(self._lock)
        self._latest: Any = None
        self._latest_at = math.nan
        self._queue: deque[tuple[Any, float]] = deque(maxlen=max(1, keep))
        self.received = 0
        self.last_error = ""

    @property
    def name(self) -> str:
        return self._name or "?"

    def _subscribe(self) -> bool:
        if self._handle is not None:
            return True
        with self._subscribing:  # two threads reading at once would make two subscriptions
            return self._handle is not None or self._declare()

    def _declare(self) -> bool:
        now = self._now()
        if now < self._next_attempt:
            return False
        try:
            stub = import_stub(self._stub) if isinstance(self._stub, str) else self._stub
            servant = getattr(self._owner, "_o2ca2_servant", None)
            self._handle = o2ca2.watch(
                self._name,
                self._attribute,
                self._on_sample,
                interface=stub.interface,
                system=self._system or getattr(servant, "system", None),
            )
        except Exception as exc:  # any failure: try again later
            self.last_error = f"cannot watch {self.name}.{self._attribute}: {exc}"
            self._next_attempt = now + self._retry_s
            return False
        return True

    def _on_sample(self, value: Any) -> None:  # transport thread
        arrived_s = o2ca2_clock.now()
        with self._lock:
            if value != self._latest:  # a value published again keeps its first arrival time
                self._latest_at = arrived_s
            self._latest = value
            self._queue.append((value, arrived_s))
            self.received += 1
            self._arrived.notify_all()

    def latest(self) -> Any:
        """The newest sample, or None (nothing received yet; reason in :attr:`last_error`)."""
        return self.latest_timed()[0]

    def latest_timed(self) -> tuple[Any, float]:
        """The newest sample and its arrival time [s, o2ca2 clock]; (None, NaN) before the
        first (reason in :attr:`last_error`)."""
        if not self._subscribe():
            return None, math.nan
        with self._lock:
            value, arrived_s = self._latest, self._latest_at
        if value is None:
            self.last_error = f"{self.name}: no {self._attribute} received yet"
        return value, arrived_s

    def drain(self) -> list[Any]:
        """Every sample received since the last drain (at most ``keep``), oldest first."""
        return [value for value, _ in self.drain_timed()]

    def drain_timed(self) -> list[tuple[Any, float]]:
        """:meth:`drain` with each sample's arrival time [s, o2ca2 clock]."""
        if not self._subscribe():
            return []
        with self._lock:
            values = list(self._queue)
            self._queue.clear()
        return values

    def wait(self, timeout_s: float) -> bool:
        """Block until a sample not yet drained is queued, at most ``timeout_s`` [s, wall];
        True if there is one. Subscribes first if needed (while it cannot: sleeps ``timeout_s``,
        False)."""
        if not self._subscribe():
            time.sleep(timeout_s)
            return False
        with self._lock:
            return self._arrived.wait_for(lambda: bool(self._queue), timeout_s)

    def close(self) -> None:
        """Stop watching (the owner's ``on_stop``)."""
        handle, self._handle = self._handle, None
        if handle is not None:
            with contextlib.suppress(Exception):  # a transport that is already closed
                handle.undeclare()
