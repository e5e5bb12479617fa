"""Keeps a :class:`Registry` equal to the set of live objects, from Zenoh liveliness tokens.

A liveliness subscriber with history replays every live token at start (so a restarted name server
recovers the whole registry) and then reports appearances and departures (a killed process's token
disappears at once; a hung one after the link lease). Appearances are described (``meta/describe``)
on a worker thread, never in the transport callback.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from typing import TYPE_CHECKING

from naming_server.interface import ObjectRecord
from naming_server.registry import Registry
from o2ca2 import errors

if TYPE_CHECKING:
    from o2ca2.runtime.system import System
    from o2ca2.transport.base import Handle

__all__ = ["Tracker"]

_log = logging.getLogger("o2ca2.naming")


class Tracker:
    """Liveliness → registry. ``on_change(kind, record)`` is told of registrations/departures."""

    def __init__(self, system: System, registry: Registry, on_change=None) -> None:
        self.system, self.registry, self.on_change = system, registry, on_change
        self._events: queue.Queue[tuple[str, bool] | None] = queue.Queue()
        self._alive: set[str] = set()
        self._thread = threading.Thread(target=self._run, name="naming:tracker", daemon=True)
        self._sub: Handle | None = None
        self._stopping = False

    def start(self) -> None:
        self._thread.start()
        keys = self.system.keys
        self._sub = self.system.transport.liveliness_subscribe(
            keys.tokens(), lambda key, alive: self._events.put((keys.name_from_token(key), alive))
        )

    def stop(self) -> None:
        self._stopping = True
        if self._sub is not None:
            self._sub.undeclare()
            self._sub = None
        self._events.put(None)
        if self._thread.ident is not None and self._thread is not threading.current_thread():
            self._thread.join(2.0)

    def _run(self) -> None:
        while (event := self._events.get()) is not None:
            name, alive = event
            try:
                if alive:
                    self._alive.add(name)
                    self._register(name)
                else:
                    self._alive.discard(name)
                    record = self.registry.remove(name)
                    if record is not None and self.on_change:
                        self.on_change("departed", record)
            except Exception:  # keep tracking
                if not self._stopping:  # (while stopping, the session may already be closed)
                    _log.exception("tracking %s failed", name)

    def _register(self, name: str) -> None:
        record = None
        for attempt in range(5):
            if name not in self._alive:
                return
            try:
                d = self.system.meta(name, "describe", timeout_s=0.5)
                record = ObjectRecord(
                    name=name,
                    interface_name=d["interface"],
                    version_hash=d["version_hash"],
                    host=d["host"],
                    pid=d["pid"],
                    key_prefix=d["key_prefix"],
                    state="running",
                    start_time_s=d["start_time_s"],
                )
                break
            except errors.CallError:
                time.sleep(0.05 * (attempt + 1))
        if record is None:
            record = ObjectRecord(
                name=name,
                interface_name="",
                version_hash="",
                host="",
                pid=0,
                key_prefix=self.system.keys.object_root(name),
                state="unknown",
                start_time_s=0.0,
            )
        if self.registry.put(record) and self.on_change:
            self.on_change("registered", record)
