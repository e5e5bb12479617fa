"""Zenoh transport (eclipse-zenoh 1.10), following the verified rules of notes/zenoh.md.

- RPC: ``get`` with ``ConsolidationMode.NONE`` and the first reply (P2), through cached
  ``Querier`` objects (about 40 % cheaper than ``Session.get``); every query is answered and then
  dropped explicitly, from whatever thread replies.
- An empty reply set means "no queryable known" and raises :class:`NoRoute` at once (P3); callers
  retry with backoff until their timeout.
- Every callback is wrapped: an exception never escapes into zenoh (P7).
- Telemetry publishers use ``CongestionControl.DROP`` and a low priority, so they never delay
  control traffic; RPC uses the default (reliable, ``DATA`` priority).
- ``close()`` undeclares every entity, then closes the session (P1). Never fork after opening (P4).
"""

from __future__ import annotations

import contextlib
import logging
import math
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from typing import Any

import zenoh

from o2ca2 import errors
from o2ca2.config import ZenohConfig
from o2ca2.transport.base import (
    IncomingQuery,
    LivelinessCallback,
    NoRoute,
    Reply,
    SampleCallback,
    TransportTimeout,
)

__all__ = ["ZenohTransport"]

_log = logging.getLogger("o2ca2.transport.zenoh")
_NONE = zenoh.ConsolidationMode.NONE
_QUERIER_CACHE = 512
_new_tuple = tuple.__new__  # Reply(...) without the named tuple's Python-level __new__


class _ZQuery:
    """Adapter of a ``zenoh.Query`` to :class:`IncomingQuery`; replying also drops the query."""

    __slots__ = ("_key_expr", "_q", "attachment", "key", "parameters", "payload")

    def __init__(self, q: zenoh.Query) -> None:
        self._q: zenoh.Query | None = q
        self._key_expr = key_expr = q.key_expr  # replies go on the query's own key
        self.key = str(key_expr)
        self.parameters = str(q.parameters)
        payload = q.payload
        self.payload = payload.to_bytes() if payload is not None else b""
        attachment = q.attachment
        self.attachment = attachment.to_bytes() if attachment is not None else None

    def reply(self, payload: bytes, attachment: bytes | None = None) -> None:
        q = self._q
        if q is not None:
            self._q = None
            try:
                if attachment is None:  # (o2ca2's own replies: protocol 2 sends none)
                    q.reply(self._key_expr, payload)
                else:
                    q.reply(self._key_expr, payload, attachment=attachment)
            finally:
                try:  # (_finalize, inlined: the common path of every call)  # noqa: SIM105
                    q.drop()
                except zenoh.ZError:
                    pass

    def reply_err(self, payload: bytes) -> None:
        q = self._q
        if q is not None:
            self._q = None
            try:
                q.reply_err(payload, encoding=zenoh.Encoding.APPLICATION_JSON)
            finally:
                _finalize(q)

    def drop(self) -> None:
        q, self._q = self._q, None
        if q is not None:
            _finalize(q)


def _finalize(q: zenoh.Query) -> None:
    """Drop a query: that ends the caller's get (notes P2)."""
    # (the session may be closing; a try block, because contextlib.suppress costs 3 frames)
    try:  # noqa: SIM105
        q.drop()
    except zenoh.ZError:
        pass


class _Entity:
    """A declared zenoh entity that the transport also undeclares at close."""

    def __init__(self, owner: ZenohTransport, entity: Any) -> None:
        self._owner, self._entity = owner, entity

    def undeclare(self) -> None:
        entity, self._entity = self._entity, None
        if entity is not None:
            self._owner._entities.discard(self)
            with contextlib.suppress(zenoh.ZError):  # session already closed
                entity.undeclare()


class _Publisher(_Entity):
    def __init__(self, owner: ZenohTransport, publisher: zenoh.Publisher) -> None:
        super().__init__(owner, publisher)
        self._pub = publisher

    def put(self, payload: bytes, attachment: bytes | None = None) -> None:
        self._pub.put(payload, attachment=attachment)


class ZenohTransport:
    """One Zenoh session, owned and closed by an o2ca2 :class:`~o2ca2.runtime.system.System`."""

    kind = "zenoh"

    def __init__(self, config: ZenohConfig) -> None:
        self.config = config
        try:
            self.session = zenoh.open(config.to_zenoh())
        except zenoh.ZError as exc:
            where = ", ".join(config.connect or config.listen) or "no endpoint"
            raise errors.Unavailable(
                "zenoh", "open", f"cannot open a {config.mode} session ({where}): {exc}"
            ) from None
        self._entities: set[_Entity] = set()
        self._queriers: OrderedDict[tuple[str, float], zenoh.Querier] = OrderedDict()
        # (key, exact timeout) -> querier: the lock-free hit path of _querier (emptied on evictions)
        self._hot: dict[tuple[str, float], zenoh.Querier] = {}
        self._lock = threading.Lock()
        self._closed = False

    def _keep(self, entity: Any) -> _Entity:
        handle = _Entity(self, entity)
        self._entities.add(handle)
        return handle

    # ------------------------------------------------------------------------------- queries

    def declare_queryable(
        self, key: str, handler: Callable[[IncomingQuery], None], *, direct: bool = False
    ) -> _Entity:
        """Serve ``key``; ``direct`` runs ``handler`` on zenoh's own thread (it must only
        enqueue: any blocking there stalls the session), saving one thread hop per query."""

        def on_query(q: zenoh.Query) -> None:
            zq = None
            try:
                zq = _ZQuery(q)
                handler(zq)
            except Exception as exc:
                _log.exception("queryable %s: handler raised", key)
                if zq is not None:
                    zq.reply_err(
                        f'{{"code":"remote_error","message":"{type(exc).__name__}"}}'.encode()
                    )

        callback: Any = zenoh.handlers.Callback(on_query, indirect=False) if direct else on_query
        return self._keep(self.session.declare_queryable(key, callback))

    def _querier(self, key: str, timeout_s: float) -> zenoh.Querier:
        querier = self._hot.get((key, timeout_s))
        if querier is not None:
            return querier
        # timeouts rounded up to 10 ms, so that a few queriers per key serve every call
        rounded = math.ceil(timeout_s * 100) / 100
        cache_key = (key, rounded)
        with self._lock:
            querier = self._queriers.get(cache_key)
            if querier is not None:
                self._queriers.move_to_end(cache_key)
            else:
                querier = self.session.declare_querier(key, timeout=rounded, consolidation=_NONE)
                self._queriers[cache_key] = querier
                while len(self._queriers) > _QUERIER_CACHE:
                    _, old = self._queriers.popitem(last=False)
                    self._hot.clear()
                    old.undeclare()
            if len(self._hot) >= 4 * _QUERIER_CACHE:  # retries with odd timeouts: start over
                self._hot.clear()
            self._hot[(key, timeout_s)] = querier
            return querier

    def query(
        self,
        key: str,
        payload: bytes,
        attachment: bytes | None,
        timeout_s: float,
        parameters: str = "",
    ) -> Reply:
        if timeout_s >= 0.05:  # stable timeouts (per-operation): cached queriers
            querier = self._hot.get((key, timeout_s))
            if querier is None:
                querier = self._querier(key, timeout_s)
            if attachment is None:  # (o2ca2's own calls: protocol 2 sends none)
                handler = querier.get(payload=payload, parameters=parameters or None)
            else:
                handler = querier.get(
                    payload=payload, attachment=attachment, parameters=parameters or None
                )
        else:  # the tail of a retried call: one-off get
            handler = self.session.get(
                f"{key}?{parameters}" if parameters else key,
                payload=payload,
                attachment=attachment,
                timeout=timeout_s,
                consolidation=_NONE,
            )
        for reply in handler:
            ok = reply.ok
            if ok is not None:  # (the common case of _convert, inlined)
                att = ok.attachment
                blob = att.to_bytes() if att is not None else None
                return _new_tuple(Reply, (True, ok.payload.to_bytes(), blob, key))
            return self._convert(reply, key)
        raise NoRoute(key)

    @staticmethod
    def _convert(reply: zenoh.Reply, key: str) -> Reply:
        ok = reply.ok
        if ok is not None:
            att = ok.attachment
            return Reply(
                True,
                ok.payload.to_bytes(),
                att.to_bytes() if att is not None else None,
                str(ok.key_expr),
            )
        err = reply.err
        payload = err.payload.to_bytes() if err is not None else b""
        if payload == b"Timeout":
            raise TransportTimeout(key)
        return Reply(False, payload, None, key)

    def query_all(self, key: str, payload: bytes, timeout_s: float) -> list[Reply]:
        replies = []
        handler = self.session.get(
            key,
            payload=payload,
            timeout=timeout_s,
            consolidation=_NONE,
            target=zenoh.QueryTarget.ALL,
        )
        for reply in handler:
            with contextlib.suppress(TransportTimeout):
                replies.append(self._convert(reply, key))
        return replies

    def send_oneway(self, key: str, payload: bytes, attachment: bytes | None) -> bool:
        querier = self._querier(key, 1.0)
        if not querier.matching_status.matching:
            return False
        querier.get(payload=payload, attachment=attachment)  # replies are discarded
        return True

    # ------------------------------------------------------------------------------- pub/sub

    def declare_publisher(self, key: str, *, telemetry: bool = True) -> _Publisher:
        pub = self.session.declare_publisher(
            key,
            congestion_control=zenoh.CongestionControl.DROP
            if telemetry
            else zenoh.CongestionControl.BLOCK,
            priority=zenoh.Priority.DATA_LOW if telemetry else zenoh.Priority.DATA,
        )
        handle = _Publisher(self, pub)
        self._entities.add(handle)
        return handle

    def warm_up(self, key: str, size_bytes: int) -> float:
        started = time.perf_counter()
        publisher = self.declare_publisher(key)
        try:
            publisher.put(bytes(size_bytes))
        finally:
            publisher.undeclare()
        return time.perf_counter() - started

    def subscribe(self, key: str, callback: SampleCallback) -> _Entity:
        def on_sample(sample: zenoh.Sample) -> None:
            try:
                att = sample.attachment
                callback(
                    str(sample.key_expr),
                    sample.payload.to_bytes(),
                    att.to_bytes() if att is not None else None,
                )
            except Exception:
                _log.exception("subscriber %s: callback raised", key)

        return self._keep(self.session.declare_subscriber(key, on_sample))

    # ------------------------------------------------------------------------------- liveliness

    def declare_token(self, key: str) -> _Entity:
        return self._keep(self.session.liveliness().declare_token(key))

    def liveliness_subscribe(
        self, key: str, callback: LivelinessCallback, history: bool = True
    ) -> _Entity:
        def on_change(sample: zenoh.Sample) -> None:
            try:
                callback(str(sample.key_expr), sample.kind == zenoh.SampleKind.PUT)
            except Exception:
                _log.exception("liveliness subscriber %s: callback raised", key)

        return self._keep(
            self.session.liveliness().declare_subscriber(key, on_change, history=history)
        )

    def liveliness_list(self, key: str, timeout_s: float = 1.0) -> list[str]:
        keys = set()
        for reply in self.session.liveliness().get(key, timeout=timeout_s):
            if reply.ok is not None:
                keys.add(str(reply.ok.key_expr))
        return sorted(keys)

    # ------------------------------------------------------------------------------- lifetime

    def close(self) -> None:
        """Undeclare everything, then close the session (idempotent)."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            queriers = list(self._queriers.values())
            self._queriers.clear()
            self._hot.clear()
        for entity in list(self._entities):
            entity.undeclare()
        for querier in queriers:
            with contextlib.suppress(zenoh.ZError):
                querier.undeclare()
        self.session.close()
