"""Where process output goes: the terminal, prefixed with ``host/object``, and one file per process.

A :class:`LogSink` is shared by every process of one launcher. Each line a child prints is written
to the terminal as ``onboard/thruster_x1 | <line>`` and, unprefixed, to
``<log_dir>/<host>/<name>.log``.
The last lines of each process are kept in memory for error reports.
"""

from __future__ import annotations

import collections
import sys
import threading
import time
from pathlib import Path
from typing import IO, TextIO

__all__ = ["LogSink", "ProcessLog"]

_TAIL_LINES = 40


class ProcessLog:
    """The output of one process (across restarts): its file and its last lines."""

    def __init__(self, sink: LogSink, label: str, path: Path | None) -> None:
        self.sink = sink
        self.label = label
        self.path = path
        self._tail: collections.deque[str] = collections.deque(maxlen=_TAIL_LINES)
        self._tail_lock = threading.Lock()  # the pump appends while the launcher reads
        self._file: IO[str] | None = None
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            self._file = path.open("a", buffering=1)

    def line(self, text: str) -> None:
        """Record one line of the process's own output."""
        text = text.rstrip("\n")
        with self._tail_lock:
            self._tail.append(text)
        with self.sink.lock:
            if self._file is not None:
                self._file.write(text + "\n")
            self.sink.echo(f"{self.label} | {text}")

    def event(self, text: str) -> None:
        """Record a launcher event about this process (start, exit, restart)."""
        stamp = time.strftime("%H:%M:%S")
        with self.sink.lock:
            if self._file is not None:
                self._file.write(f"--- {stamp} {text}\n")
            self.sink.echo(f"{self.label} | --- {text}")

    def follow(self, stream: IO[bytes]) -> threading.Thread:
        """Copy ``stream`` (a child's stdout) line by line into this log, on a daemon thread."""

        def pump() -> None:
            for raw in iter(stream.readline, b""):
                self.line(raw.decode("utf-8", "replace"))
            stream.close()

        thread = threading.Thread(target=pump, name=f"log-{self.label}", daemon=True)
        thread.start()
        return thread

    def last_lines(self, count: int = 10) -> list[str]:
        """The last ``count`` lines the process printed."""
        with self._tail_lock:
            return list(self._tail)[-count:]

    def said(self, text: str) -> bool:
        """Whether one of the last lines the process printed contains ``text``."""
        return any(text in line for line in self.last_lines(_TAIL_LINES))

    def close(self) -> None:
        with self.sink.lock:
            if self._file is not None:
                self._file.close()
                self._file = None


class LogSink:
    """Terminal output shared by all processes (``stream=None``: files only)."""

    def __init__(self, log_dir: Path | None, stream: TextIO | None = sys.stdout) -> None:
        self.log_dir = log_dir
        self.stream = stream
        self.lock = threading.Lock()

    def open(self, host: str, name: str) -> ProcessLog:
        """The log of process ``name`` on ``host``."""
        path = None if self.log_dir is None else self.log_dir / host / f"{name}.log"
        return ProcessLog(self, f"{host}/{name}", path)

    def echo(self, text: str) -> None:
        """Print one line to the terminal (caller holds :attr:`lock`)."""
        if self.stream is not None:
            try:
                self.stream.write(text + "\n")
                self.stream.flush()
            except (OSError, ValueError):
                pass

    def say(self, text: str) -> None:
        """A launcher message, prefixed ``launch |``."""
        with self.lock:
            self.echo(f"launch | {text}")
