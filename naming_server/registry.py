"""The registry: live object records by name (a dict and a lock, no I/O)."""

from __future__ import annotations

import difflib
import fnmatch
import threading

from naming_server.interface import NameNotFound, ObjectRecord

__all__ = ["Registry"]


class Registry:
    """Records of live objects; thread-safe."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._records: dict[str, ObjectRecord] = {}

    def put(self, record: ObjectRecord) -> bool:
        """Add or replace; True when the name was not registered before."""
        with self._lock:
            new = record.name not in self._records
            self._records[record.name] = record
            return new

    def remove(self, name: str) -> ObjectRecord | None:
        with self._lock:
            return self._records.pop(name, None)

    def get(self, name: str) -> ObjectRecord:
        with self._lock:
            record = self._records.get(name)
            names = list(self._records)
        if record is None:
            close = difflib.get_close_matches(name, names, n=3, cutoff=0.5)
            raise NameNotFound(name=name, suggestions=", ".join(close))
        return record

    def match(self, pattern: str) -> list[ObjectRecord]:
        with self._lock:
            records = list(self._records.values())
        return sorted(
            (r for r in records if fnmatch.fnmatchcase(r.name, pattern or "*")),
            key=lambda r: r.name,
        )

    def __len__(self) -> int:
        with self._lock:
            return len(self._records)
