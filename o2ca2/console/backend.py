"""The console's link to the system: directory, statuses, notifications and calls, off the UI.

A :class:`Backend` keeps, on its own threads, a picture of the system that the UI reads at its own
pace (:meth:`Backend.rows`, :meth:`Backend.feed`): the objects the name server lists (or, while
no name server answers, the live liveliness tokens), each one's ``describe`` and ``status``, and
every notification any object publishes. Calls the operator asks for go to a small worker pool
and return futures, each with a finite timeout, so a dead or slow object never blocks the UI.
Nothing here waits on the robot's objects beyond a call timeout, and nothing the objects do waits
on the console: it only subscribes to published samples (telemetry is drop-if-congested).
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from o2ca2 import errors
from o2ca2.client.directory import raw_call, raw_watch
from o2ca2.console.roles import Call, role_of

if TYPE_CHECKING:
    from o2ca2.runtime.system import System
    from o2ca2.transport.base import Handle

__all__ = ["Backend", "FeedEntry", "ObjectRow"]

_log = logging.getLogger("o2ca2.console")

_ERROR_KINDS = ("leak", "fault", "error", "estop", "alarm")
_WARNING_KINDS = ("deadline", "missed", "disabled", "gone", "timeout", "unreachable")
# Notifications the console replaces with its own liveliness events (appeared/disappeared).
_SKIPPED_KINDS = frozenset({"registered", "departed"})


@dataclass(frozen=True)
class FeedEntry:
    """One line of the notifications feed."""

    seq: int
    wall_s: float  # UNIX time it was received [s]
    object: str
    kind: str
    message: str
    severity: str = "info"  # info | warning | error
    data: dict[str, Any] = field(default_factory=dict)


def severity_of(kind: str) -> str:
    """``error``, ``warning`` or ``info`` from a notification kind."""
    lowered = kind.lower()
    if any(word in lowered for word in _ERROR_KINDS):
        return "error"
    if any(word in lowered for word in _WARNING_KINDS):
        return "warning"
    return "info"


@dataclass
class ObjectRow:
    """What the console knows of one object (copies are handed to the UI)."""

    name: str
    interface: str = ""
    host: str = ""
    pid: int = 0
    record_state: str = "unknown"
    status: dict[str, Any] | None = None
    status_error: str = ""
    status_age_s: float = float("inf")  # since the last successful status [s]
    description: dict[str, Any] | None = None
    gone_s: float | None = None  # monotonic time it disappeared (kept a while, shown as gone)
    _status_at: float = 0.0

    @property
    def role(self) -> str:
        return role_of(self.name, self.interface)

    @property
    def operations(self) -> list[str]:
        return list((self.description or {}).get("operations", []))

    @property
    def published(self) -> list[str]:
        return list((self.description or {}).get("published", []))

    @property
    def idl_text(self) -> str:
        return str((self.description or {}).get("idl_text", ""))

    @property
    def state(self) -> str:
        """``running``/``stopped`` from status; ``unreachable`` when it stopped answering;
        ``gone`` once its liveliness token disappeared (crash, shutdown or network cut)."""
        if self.gone_s is not None:
            return "gone"
        if self.status_error and (self.status is None or self.status_age_s > 3.0):
            return "unreachable"
        if self.status is not None:
            return str(self.status.get("state", self.record_state))
        return self.record_state

    @property
    def enabled(self) -> bool | None:
        return None if self.status is None else bool(self.status.get("enabled"))


class Backend:
    """Directory, statuses, feed and calls of one system, kept up to date by background threads.

    ``poll_s`` [s] is the period of the directory and status refresh; ``status_timeout_s`` [s]
    bounds each status call; ``call_timeout_s`` [s] is the default timeout of operator calls;
    an object that disappears stays listed as ``gone`` for ``keep_gone_s`` [s].
    """

    def __init__(
        self,
        system: System,
        *,
        poll_s: float = 1.0,
        status_timeout_s: float = 0.5,
        call_timeout_s: float = 1.0,
        feed_size: int = 500,
        keep_gone_s: float = 30.0,
    ) -> None:
        self.system = system
        self.poll_s = poll_s
        self.status_timeout_s = status_timeout_s
        self.call_timeout_s = call_timeout_s
        self.keep_gone_s = keep_gone_s
        self._lock = threading.Lock()
        self._rows: dict[str, ObjectRow] = {}
        self._feed: deque[FeedEntry] = deque(maxlen=feed_size)
        self._seq = itertools.count(1)
        self.naming_ok: bool | None = None  # None until the first directory refresh
        self.generation = 0  # bumped whenever the set of objects or a description changes
        self._stop = threading.Event()
        self._wake = threading.Event()
        self._pool = ThreadPoolExecutor(max_workers=4, thread_name_prefix="console-call")
        self._status_pool = ThreadPoolExecutor(max_workers=4, thread_name_prefix="console-status")
        self._thread = threading.Thread(target=self._run, name="console-poll", daemon=True)
        self._handles: list[Handle] = []
        self._listeners: list[Callable[[ObjectRow], None]] = []

    # ------------------------------------------------------------------------------ lifetime

    def start(self) -> Backend:
        """Subscribe to notifications and liveliness and start polling."""
        self._handles.append(raw_watch(self.system, "*", "notifications", self._on_notification))
        self._handles.append(
            self.system.transport.liveliness_subscribe(self.system.keys.tokens(), self._on_token)
        )
        self._thread.start()
        return self

    def close(self) -> None:
        """Stop the threads and undeclare every subscription (the system stays open)."""
        self._stop.set()
        self._wake.set()
        for handle in self._handles:
            try:
                handle.undeclare()
            except Exception:
                _log.debug("undeclare failed", exc_info=True)
        self._handles.clear()
        if self._thread.ident is not None:
            self._thread.join(3.0)
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._status_pool.shutdown(wait=False, cancel_futures=True)

    def __enter__(self) -> Backend:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def on_described(self, listener: Callable[[ObjectRow], None]) -> None:
        """Call ``listener(row)`` (on a backend thread) when an object's description arrives."""
        self._listeners.append(listener)

    def refresh_once(self) -> None:
        """Refresh the directory, statuses and descriptions once, now, on this thread."""
        self._refresh_directory()
        self._refresh_statuses()
        with self._lock:
            pending = any(r.description is None for r in self._rows.values())
        if pending:
            self._refresh_statuses()

    def refresh_now(self) -> None:
        """Refresh the directory and statuses now rather than at the next poll."""
        self._wake.set()

    # ------------------------------------------------------------------------------ reading

    def rows(self, include_gone: bool = True) -> list[ObjectRow]:
        """Copies of every known object's row, sorted by name."""
        now = time.monotonic()
        with self._lock:
            out = []
            for row in sorted(self._rows.values(), key=lambda r: r.name):
                if row.gone_s is not None and not include_gone:
                    continue
                age = now - row._status_at if row._status_at else float("inf")
                out.append(replace(row, status_age_s=age))
            return out

    def row(self, name: str) -> ObjectRow | None:
        """A copy of one row."""
        return next((r for r in self.rows() if r.name == name), None)

    def by_role(self, role: str) -> list[ObjectRow]:
        """Rows of one role (``thruster``, ``high_level``…)."""
        return [r for r in self.rows(include_gone=False) if r.role == role]

    def feed(self, after: int = 0) -> list[FeedEntry]:
        """Feed entries with ``seq > after``, oldest first."""
        with self._lock:
            return [e for e in self._feed if e.seq > after]

    def add_feed(
        self, obj: str, kind: str, message: str, severity: str | None = None, **data: Any
    ) -> FeedEntry:
        """Append a console-generated entry (e.g. an operator action) to the feed."""
        entry = FeedEntry(
            next(self._seq), time.time(), obj, kind, message, severity or severity_of(kind), data
        )
        with self._lock:
            self._feed.append(entry)
        return entry

    # ------------------------------------------------------------------------------ calling

    def call_sync(self, name: str, call: Call, timeout_s: float | None = None) -> Any:
        """Make ``call`` on ``name`` now (blocking, bounded by the timeout)."""
        timeout = timeout_s if timeout_s is not None else self.call_timeout_s
        if call.is_meta:
            return self.system.meta(name, call.op[5:], timeout)
        return raw_call(self.system, name, call.op, call.args, timeout)

    def call(self, name: str, call: Call, timeout_s: float | None = None) -> Future[Any]:
        """Make ``call`` on ``name`` on the worker pool; the future holds the reply or error."""
        return self._pool.submit(self.call_sync, name, call, timeout_s)

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future[Any]:
        """Run ``fn(*args)`` on the worker pool."""
        return self._pool.submit(fn, *args)

    def watch(self, name: str, topic: str, callback: Callable[[str, Any], None]) -> Handle:
        """Subscribe to a published attribute (``callback(key, value)``, JSON-decoded)."""
        handle = raw_watch(self.system, name, topic, callback)
        self._handles.append(handle)
        return handle

    # ------------------------------------------------------------------------------ threads

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                self._refresh_directory()
                self._refresh_statuses()
            except Exception:
                _log.exception("console refresh failed")
            self._wake.wait(self.poll_s)
            self._wake.clear()

    def _list_records(self) -> list[dict[str, Any]] | None:
        from naming_server import naming_stub

        try:
            records = naming_stub(self.system).list("*", timeout=self.status_timeout_s)
        except errors.CallError:
            return None
        return [r.model_dump() for r in records]

    def _live_names(self) -> set[str] | None:
        try:
            keys = self.system.transport.liveliness_list(self.system.keys.tokens(), 0.5)
        except Exception:
            return None
        return {self.system.keys.name_from_token(k) for k in keys}

    def _refresh_directory(self) -> None:
        records = self._list_records()
        live = self._live_names()
        was_ok, self.naming_ok = self.naming_ok, records is not None
        if was_ok is not None and was_ok != self.naming_ok:
            if self.naming_ok:
                self.add_feed("naming", "naming_back", "name server answers again", "info")
            else:
                self.add_feed("naming", "naming_unreachable", "no name server answers", "warning")
        names: dict[str, dict[str, Any]] = {}
        for record in records or []:
            if live is None or record["name"] in live:
                names[record["name"]] = record
        for name in live or set():
            names.setdefault(name, {"name": name})
        if records is None and live is None:
            return  # network cut: keep the last picture; statuses will show unreachable
        changed = False
        now = time.monotonic()
        with self._lock:
            for name in set(self._rows) - set(names):
                row = self._rows[name]
                if row.gone_s is None:
                    row.gone_s = now
                elif now - row.gone_s > self.keep_gone_s:
                    del self._rows[name]
                changed = True
            for name, record in names.items():
                row = self._rows.get(name)
                if row is None:
                    row = self._rows[name] = ObjectRow(name)
                    changed = True
                elif row.gone_s is not None:
                    row.gone_s, row.description = None, None  # back (maybe restarted)
                    changed = True
                if record.get("interface_name"):
                    row.interface = record["interface_name"]
                    row.host = record.get("host", row.host)
                    row.pid = int(record.get("pid", row.pid) or 0)
                    row.record_state = record.get("state", row.record_state)
        if changed:
            self.generation += 1

    def _refresh_statuses(self) -> None:
        with self._lock:
            names = [n for n, r in self._rows.items() if r.gone_s is None]
            undescribed = {n for n in names if self._rows[n].description is None}
        futures = [(n, self._status_pool.submit(self._status_of, n)) for n in names]
        futures += [(n, self._status_pool.submit(self._describe, n)) for n in undescribed]
        for _, future in futures:
            with contextlib.suppress(Exception):
                future.result(timeout=self.status_timeout_s * 4 + 1.0)

    def _status_of(self, name: str) -> None:
        try:
            status = self.system.meta(name, "status", self.status_timeout_s)
        except errors.CallError as exc:
            with self._lock:
                if name in self._rows:
                    self._rows[name].status_error = str(exc)
            return
        with self._lock:
            row = self._rows.get(name)
            if row is not None:
                row.status, row.status_error, row._status_at = status, "", time.monotonic()

    def _describe(self, name: str) -> None:
        try:
            desc = self.system.meta(name, "describe", self.status_timeout_s)
        except errors.CallError:
            return
        with self._lock:
            row = self._rows.get(name)
            if row is None:
                return
            row.description = desc
            row.interface = desc.get("interface", row.interface)
            row.host = desc.get("host", row.host) or row.host
            row.pid = int(desc.get("pid", row.pid) or 0)
            copy = replace(row)
        self.generation += 1
        for listener in self._listeners:
            try:
                listener(copy)
            except Exception:
                _log.exception("description listener failed")

    def _on_notification(self, key: str, value: Any) -> None:
        if not isinstance(value, dict):
            return
        kind = str(value.get("kind") or key.rsplit("/", 1)[-1])
        if kind in _SKIPPED_KINDS:
            return
        obj = str(value.get("object") or key.split("/")[-3])
        data = value.get("data") if isinstance(value.get("data"), dict) else {}
        self.add_feed(obj, kind, str(value.get("message", "")), None, **(data or {}))

    def _on_token(self, key: str, alive: bool) -> None:
        name = self.system.keys.name_from_token(key)
        if alive:
            self.add_feed(name, "appeared", f"{name} appeared", "info")
        else:
            self.add_feed(name, "gone", f"{name} disappeared", "warning")
            with self._lock:
                row = self._rows.get(name)
                if row is not None and row.gone_s is None:
                    row.gone_s = time.monotonic()
                    self.generation += 1
        self._wake.set()
