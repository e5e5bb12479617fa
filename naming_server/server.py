"""The name server object: resolve, list and count the live objects of a system."""

from __future__ import annotations

from naming_server.interface import NamingServerSkeleton, ObjectRecord
from naming_server.registry import Registry
from naming_server.tracker import Tracker

__all__ = ["NamingServer"]


class NamingServer(NamingServerSkeleton):
    """Registry rebuilt from liveliness; serve it with :func:`naming_server.serve_naming`."""

    def __init__(self) -> None:
        self.registry = Registry()
        self._tracker: Tracker | None = None

    def on_start(self) -> None:
        servant = self._o2ca2_servant
        self._tracker = Tracker(servant.system, self.registry, self._changed)
        self._tracker.start()

    def on_stop(self) -> None:
        if self._tracker is not None:
            self._tracker.stop()

    def _changed(self, kind: str, record: ObjectRecord) -> None:
        self.notify(kind, f"{record.name} {kind}", **record.model_dump())

    def resolve(self, name: str) -> ObjectRecord:
        return self.registry.get(name)

    def list(self, pattern: str) -> list[ObjectRecord]:
        return self.registry.match(pattern)

    def count(self) -> int:
        return len(self.registry)
