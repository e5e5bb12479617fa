"""Built-in meta-services every object answers (docs/protocol.md §5): their reply models."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, Field

from o2ca2.runtime.stats import Summary

__all__ = ["META_SERVICES", "Description", "Notification", "Status"]

META_SERVICES = ("describe", "status", "enable", "disable", "shutdown")


class Description(BaseModel):
    """``meta/describe``: what the object is and where it runs."""

    name: str
    interface: str  # fully scoped IDL name
    version_hash: str
    idl_text: str = ""
    host: str
    pid: int
    start_time_s: float  # o2ca2 clock [s]
    start_epoch: float  # UNIX time [s] of the system's clock zero
    key_prefix: str  # root of every key of the object
    operations: list[str] = Field(default_factory=list)
    published: list[str] = Field(default_factory=list)
    bases: list[str] = Field(default_factory=list)  # inherited interfaces
    protocol: int = 1  # docs/protocol.md version the object speaks (absent before version 2)


class Status(BaseModel):
    """``meta/status``: state and statistics (durations in seconds)."""

    name: str
    state: str  # created | running | stopped
    enabled: bool
    period_s: float | None
    priority: int | None
    priority_applied: str = ""
    steps: int = 0
    overruns: int = 0  # steps that ended after their deadline
    missed_periods: int = 0  # periods skipped after overruns (skip policy)
    step_errors: int = 0
    lateness: Summary = Summary()  # start lateness of each step
    execution: Summary = Summary()  # duration of each step
    requests: int = 0
    request_errors: int = 0
    busy_rejections: int = 0
    request_latency: Summary = Summary()  # enqueue -> reply
    queue_depth: int = 0
    uptime_s: float = 0.0


class Notification(BaseModel):
    """A notification an object publishes on ``notify/<kind>`` (e.g. ``deadline_missed``)."""

    object: str
    kind: str
    message: str
    time_s: float  # o2ca2 clock [s]
    data: dict[str, Any] = Field(default_factory=dict)
