"""The transport seam: the few primitives the runtime and clients need, over Zenoh or memory.

Implementations: :class:`o2ca2.transport.memory.MemoryTransport` (unit tests, one process) and
:class:`o2ca2.transport.zenoh_transport.ZenohTransport`. Payloads are ``bytes``; encoding them is
the codec's job (``o2ca2.transport.codec``). Callbacks run on transport threads and must return
quickly (the runtime only enqueues).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple, Protocol

__all__ = [
    "Handle",
    "IncomingQuery",
    "NoRoute",
    "Publisher",
    "Reply",
    "Transport",
    "TransportTimeout",
]


class NoRoute(Exception):
    """No queryable matched the key (the object is not, or not yet, visible)."""


class TransportTimeout(Exception):
    """A queryable matched but no reply came within the timeout."""


class Reply(NamedTuple):
    """One reply: ``ok`` False means an error reply (payload = JSON error, docs/protocol.md §4).

    (A named tuple: immutable, and about three times cheaper to build than a frozen dataclass.)
    """

    ok: bool
    payload: bytes
    attachment: bytes | None = None
    key: str = ""


class IncomingQuery(Protocol):
    """A request as a queryable handler sees it; reply exactly once, from any thread."""

    key: str
    payload: bytes
    attachment: bytes | None
    parameters: str  # selector parameters, e.g. "v=<version hash>" ("" when none)

    def reply(self, payload: bytes, attachment: bytes | None = None) -> None: ...

    def reply_err(self, payload: bytes) -> None: ...


class Handle(Protocol):
    """Something declared on a transport; ``undeclare()`` removes it."""

    def undeclare(self) -> None: ...


class Publisher(Protocol):
    """Puts samples on one key (drop-if-congested for telemetry)."""

    def put(self, payload: bytes, attachment: bytes | None = None) -> None: ...

    def undeclare(self) -> None: ...


SampleCallback = Callable[[str, bytes, "bytes | None"], None]
LivelinessCallback = Callable[[str, bool], None]


class Transport(Protocol):
    """What o2ca2 needs from a network."""

    kind: str  # "memory" or "zenoh"

    def declare_queryable(
        self, key: str, handler: Callable[[IncomingQuery], None], *, direct: bool = False
    ) -> Handle:
        """``direct``: the handler only enqueues, so it may run on the transport's own thread."""
        ...

    def query(
        self,
        key: str,
        payload: bytes,
        attachment: bytes | None,
        timeout_s: float,
        parameters: str = "",
    ) -> Reply:
        """First reply; raises :class:`NoRoute` or :class:`TransportTimeout`."""
        ...

    def query_all(self, key: str, payload: bytes, timeout_s: float) -> list[Reply]: ...

    def send_oneway(self, key: str, payload: bytes, attachment: bytes | None) -> bool:
        """Send without waiting; False when no queryable matched."""
        ...

    def declare_publisher(self, key: str, *, telemetry: bool = True) -> Publisher: ...

    def subscribe(self, key: str, callback: SampleCallback) -> Handle: ...

    def declare_token(self, key: str) -> Handle: ...

    def warm_up(self, key: str, size_bytes: int) -> float:
        """Send one ``size_bytes`` message on ``key`` (so that the first real one of that size
        does not pay the session's first-time costs); returns how long it took [s, wall]."""
        ...

    def liveliness_subscribe(
        self, key: str, callback: LivelinessCallback, history: bool = True
    ) -> Handle: ...

    def liveliness_list(self, key: str, timeout_s: float = 1.0) -> list[str]: ...

    def close(self) -> None: ...
