"""The requests side of a servant: its bounded queue, queued requests and counters."""

from __future__ import annotations

import queue
from dataclasses import dataclass, field

from pydantic import BaseModel

from o2ca2.interface import OperationSpec
from o2ca2.runtime.stats import DurationStats
from o2ca2.transport.base import IncomingQuery

__all__ = ["BoundedQueue", "Request", "Stats"]


@dataclass
class Stats:
    steps: int = 0
    overruns: int = 0
    missed_periods: int = 0
    step_errors: int = 0
    requests: int = 0
    request_errors: int = 0
    busy: int = 0
    lateness: DurationStats = field(default_factory=DurationStats)
    execution: DurationStats = field(default_factory=DurationStats)
    latency: DurationStats = field(default_factory=DurationStats)


class Request:
    """One queued request (a slotted class: built on the transport thread for every call)."""

    __slots__ = ("args", "enqueued", "op", "query")

    def __init__(
        self,
        op: OperationSpec,
        query: IncomingQuery | None,  # None: an in-process oneway call
        args: BaseModel | None,  # already validated (in-process) or None (decode from query)
        enqueued: float,  # perf_counter [s]
    ) -> None:
        self.op, self.query, self.args, self.enqueued = op, query, args, enqueued


class BoundedQueue(queue.SimpleQueue):  # type: ignore[type-arg]
    """A bounded FIFO: ``queue.SimpleQueue`` (C, about twice as fast to wake as ``Queue``, and
    its ``get`` runs without a Python frame) plus a size limit on ``put_nowait``."""

    def __init__(self, maxsize: int) -> None:
        super().__init__()
        self.maxsize = maxsize

    def put_nowait(self, item: Request | None) -> None:
        """Enqueue, or raise ``queue.Full`` (``None``, the stop marker, always fits)."""
        if item is not None and self.qsize() >= self.maxsize:
            raise queue.Full
        self.put(item)
