"""In-memory transport: the Zenoh primitives inside one process, for unit tests.

Several :class:`MemoryTransport` instances on one :class:`MemoryBus` behave like several processes
on one Zenoh network: queries reach queryables of any of them, tokens vanish when their transport
closes (or ``crash()``-es), and subscribers receive on their own thread (a bounded queue that drops
when full, like a congested telemetry link).
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from o2ca2.transport.base import (
    IncomingQuery,
    LivelinessCallback,
    NoRoute,
    Reply,
    SampleCallback,
    TransportTimeout,
)
from o2ca2.transport.keyexpr import intersects

__all__ = ["MemoryBus", "MemoryTransport", "default_bus"]

_log = logging.getLogger("o2ca2.transport.memory")
_ids = itertools.count(1)


class _Query:
    def __init__(
        self, key: str, payload: bytes, attachment: bytes | None, parameters: str = ""
    ) -> None:
        self.key, self.payload, self.attachment = key, payload, attachment
        self.parameters = parameters
        self._done = threading.Event()
        self.result: Reply | None = None
        self.sent_s = time.monotonic()
        self.replied_s = 0.0

    def reply(self, payload: bytes, attachment: bytes | None = None) -> None:
        if not self._done.is_set():
            self.result = Reply(True, bytes(payload), attachment, self.key)
            self.replied_s = time.monotonic()
            self._done.set()

    def reply_err(self, payload: bytes) -> None:
        if not self._done.is_set():
            self.result = Reply(False, bytes(payload), None, self.key)
            self.replied_s = time.monotonic()
            self._done.set()

    def wait(self, timeout_s: float) -> Reply:
        # a reply that came after the deadline is a timeout, even when this thread was stalled
        # past it and finds the reply already there when it wakes
        if not self._done.wait(timeout_s) or self.replied_s - self.sent_s > timeout_s:
            raise TransportTimeout(self.key)
        assert self.result is not None
        return self.result


class _Subscription:
    """Delivers samples on its own daemon thread; drops when its queue is full."""

    def __init__(self, key: str, callback: Callable[..., None], capacity: int = 256) -> None:
        self.key = key
        self._callback = callback
        self._queue: queue.Queue[tuple | None] = queue.Queue(capacity)
        self._thread = threading.Thread(target=self._run, name=f"mem-sub:{key}", daemon=True)
        self._thread.start()

    def push(self, *item: object) -> None:
        with contextlib.suppress(queue.Full):  # drop-if-congested
            self._queue.put_nowait(item)

    def _run(self) -> None:
        while (item := self._queue.get()) is not None:
            try:
                self._callback(*item)
            except Exception:
                _log.exception("subscriber callback on %s raised", self.key)

    def close(self) -> None:
        try:
            self._queue.put_nowait(None)
        except queue.Full:
            self._queue.get_nowait()
            self._queue.put_nowait(None)


@dataclass
class MemoryBus:
    """The shared "network" of memory transports."""

    lock: threading.RLock = field(default_factory=threading.RLock)
    queryables: dict[int, tuple[str, Callable[[IncomingQuery], None], int]] = field(
        default_factory=dict
    )
    subscribers: dict[int, tuple[_Subscription, int]] = field(default_factory=dict)
    tokens: dict[int, tuple[str, int]] = field(default_factory=dict)
    live_subs: dict[int, tuple[_Subscription, int]] = field(default_factory=dict)

    def match_queryables(self, key: str) -> list[Callable[[IncomingQuery], None]]:
        with self.lock:
            return [h for k, h, _ in self.queryables.values() if intersects(k, key)]

    def token_event(self, key: str, alive: bool) -> None:
        with self.lock:
            subs = [s for s, _ in self.live_subs.values() if intersects(s.key, key)]
        for sub in subs:
            sub.push(key, alive)


_DEFAULT_BUS = MemoryBus()


def default_bus() -> MemoryBus:
    """The process-wide bus that memory systems share unless given their own."""
    return _DEFAULT_BUS


class _Handle:
    def __init__(self, undeclare: Callable[[], None]) -> None:
        self._undeclare: Callable[[], None] | None = undeclare

    def undeclare(self) -> None:
        fn, self._undeclare = self._undeclare, None
        if fn is not None:
            fn()


class _Publisher:
    def __init__(self, transport: MemoryTransport, key: str) -> None:
        self._transport, self._key = transport, key

    def put(self, payload: bytes, attachment: bytes | None = None) -> None:
        self._transport.put(self._key, payload, attachment)

    def undeclare(self) -> None:
        pass


class MemoryTransport:
    """One "session" on a :class:`MemoryBus`."""

    kind = "memory"

    def __init__(self, bus: MemoryBus | None = None) -> None:
        self.bus = bus or _DEFAULT_BUS
        self.id = next(_ids)
        self.closed = False

    def _add(self, table: dict, value: tuple) -> int:
        ident = next(_ids)
        with self.bus.lock:
            table[ident] = value
        return ident

    def declare_queryable(
        self, key: str, handler: Callable[[IncomingQuery], None], *, direct: bool = False
    ) -> _Handle:
        ident = self._add(self.bus.queryables, (key, handler, self.id))
        return _Handle(lambda: self.bus.queryables.pop(ident, None))

    def query(
        self,
        key: str,
        payload: bytes,
        attachment: bytes | None,
        timeout_s: float,
        parameters: str = "",
    ) -> Reply:
        handlers = self.bus.match_queryables(key)
        if not handlers:
            raise NoRoute(key)
        q = _Query(key, payload, attachment, parameters)
        self._deliver(handlers[0], q)
        return q.wait(timeout_s)

    def query_all(self, key: str, payload: bytes, timeout_s: float) -> list[Reply]:
        queries = []
        for handler in self.bus.match_queryables(key):
            q = _Query(key, payload, None)
            self._deliver(handler, q)
            queries.append(q)
        replies = []
        for q in queries:
            with contextlib.suppress(TransportTimeout):
                replies.append(q.wait(timeout_s))
        return replies

    def send_oneway(self, key: str, payload: bytes, attachment: bytes | None) -> bool:
        handlers = self.bus.match_queryables(key)
        if handlers:
            self._deliver(handlers[0], _Query(key, payload, attachment))
        return bool(handlers)

    @staticmethod
    def _deliver(handler: Callable[[IncomingQuery], None], q: _Query) -> None:
        try:
            handler(q)
        except Exception as exc:  # a handler that raises looks like "no reply" on Zenoh
            _log.exception("queryable handler for %s raised", q.key)
            q.reply_err(f'{{"code":"error","message":"handler raised: {exc!s:.200}"}}'.encode())

    def declare_publisher(self, key: str, *, telemetry: bool = True) -> _Publisher:
        return _Publisher(self, key)

    def put(self, key: str, payload: bytes, attachment: bytes | None = None) -> None:
        with self.bus.lock:
            subs = [s for s, _ in self.bus.subscribers.values() if intersects(s.key, key)]
        for sub in subs:
            sub.push(key, payload, attachment)

    def subscribe(self, key: str, callback: SampleCallback) -> _Handle:
        sub = _Subscription(key, callback)
        ident = self._add(self.bus.subscribers, (sub, self.id))
        return _Handle(lambda: (self.bus.subscribers.pop(ident, None), sub.close()))

    def warm_up(self, key: str, size_bytes: int) -> float:
        return 0.0  # nothing to warm in memory

    def declare_token(self, key: str) -> _Handle:
        ident = self._add(self.bus.tokens, (key, self.id))
        self.bus.token_event(key, True)

        def undeclare() -> None:
            if self.bus.tokens.pop(ident, None) is not None:
                self.bus.token_event(key, False)

        return _Handle(undeclare)

    def liveliness_subscribe(
        self, key: str, callback: LivelinessCallback, history: bool = True
    ) -> _Handle:
        sub = _Subscription(key, callback)
        with self.bus.lock:
            if history:
                for token_key, _ in self.bus.tokens.values():
                    if intersects(key, token_key):
                        sub.push(token_key, True)
            ident = next(_ids)
            self.bus.live_subs[ident] = (sub, self.id)
        return _Handle(lambda: (self.bus.live_subs.pop(ident, None), sub.close()))

    def liveliness_list(self, key: str, timeout_s: float = 1.0) -> list[str]:
        with self.bus.lock:
            return sorted({k for k, _ in self.bus.tokens.values() if intersects(key, k)})

    def crash(self) -> None:
        """Simulate a killed process: drop everything this transport declared."""
        self.close()

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        with self.bus.lock:
            for table in (self.bus.queryables,):
                for ident in [i for i, v in table.items() if v[2] == self.id]:
                    del table[ident]
            for table in (self.bus.subscribers, self.bus.live_subs):
                for ident in [i for i, v in table.items() if v[1] == self.id]:
                    table.pop(ident)[0].close()
            gone = [(i, k) for i, (k, owner) in self.bus.tokens.items() if owner == self.id]
            for ident, _ in gone:
                del self.bus.tokens[ident]
        for _, key in gone:
            self.bus.token_event(key, False)
