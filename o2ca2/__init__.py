"""O²CA²: a distributed-object framework for robot control (thesis §6.4.1).

The facade: everything an object author or a client needs.

    system = o2ca2.init(o2ca2.SystemConfig.loopback(7447))   # or in-memory by default
    handle = o2ca2.serve(Thruster(...), name="thruster_x1")   # periodic + requests threads
    x1 = o2ca2.connect("thruster_x1", ThrusterStub)           # same call in-process or remote
    o2ca2.watch("thruster_x1", "reading", print)              # published attributes
    o2ca2.clock.now()                                         # scaled system time [s]
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from o2ca2.clock import Clock, clock
from o2ca2.config import NamingConfig, SystemConfig, ZenohConfig
from o2ca2.errors import (
    Busy,
    CallError,
    CallTimeout,
    ConfigError,
    Disabled,
    IdlError,
    IdlException,
    InterfaceMismatch,
    InvalidArgument,
    NameTaken,
    NotFound,
    O2ca2Error,
    RemoteError,
    Stopped,
    Unavailable,
)
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub, Tick
from o2ca2.runtime.meta import Description, Notification, Status
from o2ca2.runtime.servant import Servant
from o2ca2.runtime.system import System, current, init, shutdown
from o2ca2.transport.base import Handle

__all__ = [
    "Busy",
    "CallError",
    "CallTimeout",
    "Clock",
    "ConfigError",
    "Description",
    "Disabled",
    "Handle",
    "IdlError",
    "IdlException",
    "InterfaceMismatch",
    "InterfaceSpec",
    "InvalidArgument",
    "NameTaken",
    "NamingConfig",
    "NotFound",
    "Notification",
    "O2ca2Error",
    "OperationSpec",
    "RemoteError",
    "Servant",
    "Skeleton",
    "Status",
    "Stopped",
    "Stub",
    "System",
    "SystemConfig",
    "Tick",
    "Unavailable",
    "ZenohConfig",
    "clock",
    "connect",
    "current",
    "init",
    "meta",
    "serve",
    "shutdown",
    "watch",
]

S = TypeVar("S", bound=Stub)


def serve(
    obj: Skeleton,
    name: str,
    *,
    period_s: float | None = None,
    priority: int | None = None,
    overrun: str = "skip",
    queue_size: int | None = None,
    enabled: bool = True,
    system: System | None = None,
) -> Servant:
    """Run ``obj`` as object ``name`` on the current system until stopped.

    ``period_s`` overrides the IDL ``@period`` (o2ca2 seconds), ``priority`` the ``@priority``
    (1..99); ``overrun`` is ``"skip"`` (default) or ``"catch_up"``. The handle is a context
    manager with ``stop(timeout) -> bool``, ``wait()``, ``status()``, ``describe()``.
    Raises :class:`NameTaken` when a live object already holds ``name``.
    """
    return (system or current()).serve(
        obj,
        name,
        period_s=period_s,
        priority=priority,
        overrun=overrun,  # type: ignore[arg-type]
        queue_size=queue_size,
        enabled=enabled,
    )


def connect(
    name: str, stub_cls: type[S], timeout_s: float | None = None, *, system: System | None = None
) -> S:
    """A typed stub for ``name``: direct calls in-process, Zenoh calls otherwise.

    Checks the interface name and version hash (:class:`InterfaceMismatch`), waits up to
    ``timeout_s`` for the object to be reachable, else raises :class:`NotFound` ("did you mean").
    """
    return (system or current()).connect(name, stub_cls, timeout_s)


def watch(
    target: str | Stub,
    topic: str,
    callback: Callable[[Any], None],
    *,
    interface: InterfaceSpec | None = None,
    system: System | None = None,
) -> Handle:
    """Subscribe to a published attribute, or ``"notifications"`` / ``"notifications/<kind>"``."""
    return (system or current()).watch(target, topic, callback, interface)


def meta(name: str, service: str, *, system: System | None = None) -> dict[str, Any]:
    """Call a built-in meta-service of ``name``: describe, status, enable, disable, shutdown."""
    return (system or current()).meta(name, service)
