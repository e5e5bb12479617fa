"""Subscriptions that feed the monitoring plots, (re)made whenever a relevant object appears."""

from __future__ import annotations

import logging
import threading
from typing import Any

from o2ca2.console.backend import Backend, ObjectRow
from o2ca2.console.telemetry import MonitorStore

__all__ = ["MonitorFeeds"]

_log = logging.getLogger("o2ca2.console")
_SKIP = ("frame", "image", "camera")


class MonitorFeeds:
    """Watches the published attributes of the high-level controller, the SONQL objects, the
    simulator (ground truth) and localization, and feeds them to ``store``."""

    def __init__(self, backend: Backend, store: MonitorStore) -> None:
        self.backend, self.store = backend, store
        self._handles: dict[str, list[Any]] = {}
        self._lock = threading.Lock()

    def start(self) -> MonitorFeeds:
        self.backend.on_described(self.attach)
        for row in self.backend.rows():
            if row.description is not None:
                self.attach(row)
        return self

    def attach(self, row: ObjectRow) -> None:
        """Subscribe to ``row``'s published attributes if its role is plotted."""
        role = row.role
        if role == "high_level":
            sink = lambda _k, v: self.store.on_controller(v)  # noqa: E731
        elif role == "sonql":
            sink = lambda _k, v, n=row.name: self.store.on_reward(n, v)  # noqa: E731
        elif role in ("simulator", "localization"):
            truth = role == "simulator"
            sink = lambda _k, v, n=row.name: self.store.on_pose(n, v, truth)  # noqa: E731
        else:
            return
        attrs = [a for a in row.published if not any(w in a.lower() for w in _SKIP)]
        with self._lock:
            for handle in self._handles.pop(row.name, []):
                try:
                    handle.undeclare()
                except Exception:
                    _log.debug("undeclare failed", exc_info=True)
            self._handles[row.name] = [self.backend.watch(row.name, a, sink) for a in attrs]
