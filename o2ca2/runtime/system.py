"""The per-process system: configuration, clock, transport session and the objects served here.

``o2ca2.init(config)`` creates the current system (a context manager that always closes its Zenoh
session); ``o2ca2.serve`` / ``connect`` / ``watch`` use it. Without ``init`` the first use creates
one from ``$O2CA2_CONFIG`` (in-memory by default) and closes it at interpreter exit, before Python
joins the transport's threads (so an unclosed session cannot hang the process).
"""

from __future__ import annotations

import contextlib
import logging
import signal
import threading
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

from o2ca2 import errors
from o2ca2.clock import clock
from o2ca2.config import SystemConfig
from o2ca2.interface import InterfaceSpec, Skeleton, Stub
from o2ca2.runtime.periodic import OverrunPolicy
from o2ca2.runtime.priority import OTHER_THREADS_NICE, favour_other_threads
from o2ca2.runtime.servant import Servant
from o2ca2.transport.base import Handle, Transport
from o2ca2.transport.keyexpr import Keys, check_name
from o2ca2.transport.memory import MemoryBus, MemoryTransport

__all__ = ["System", "current", "init", "shutdown"]

S = TypeVar("S", bound=Stub)
_log = logging.getLogger("o2ca2.system")


def _register_exit(fn: Callable[[], None]) -> None:
    # Runs before threading._shutdown joins non-daemon threads (zenoh callback threads are
    # non-daemon: notes/zenoh.md P1); atexit would be too late.
    register = getattr(threading, "_register_atexit", None)
    if register is not None:
        try:
            register(fn)
            return
        except RuntimeError:  # interpreter already shutting down
            pass
    import atexit

    atexit.register(fn)


def _sigterm_exits() -> bool:
    """Make SIGTERM raise ``SystemExit`` in the main thread (so ``with``/exit hooks stop every
    object and close the session), unless the program installed its own handler; True when
    this call installed it."""
    if threading.current_thread() is not threading.main_thread():
        return False
    try:
        if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
            signal.signal(signal.SIGTERM, _raise_exit)
            return True
    except (ValueError, OSError):  # not the main interpreter / unsupported
        pass
    return False


@contextlib.contextmanager
def sigterm_raises() -> Iterator[None]:
    """While inside, SIGTERM raises ``SystemExit`` as after :func:`init` (so that ``finally``
    blocks run, e.g. one stopping a child process); the default handler comes back after."""
    installed = _sigterm_exits()
    try:
        yield
    finally:
        if installed:
            signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _raise_exit(signum: int, _frame: Any) -> None:
    raise SystemExit(128 + signum)


class System:
    """One process's membership in an o2ca2 system. Use as a context manager or call close()."""

    def __init__(
        self,
        config: SystemConfig | None = None,
        *,
        bus: MemoryBus | None = None,
        transport: Transport | None = None,
        configure_clock: bool = True,
    ) -> None:
        self.config = config or SystemConfig()
        self.keys = Keys(self.config.prefix)
        self.clock = clock
        if configure_clock:
            clock.configure(self.config.time_scale, self.config.start_epoch)
        if transport is not None:
            self.transport: Any = transport
        elif self.config.transport == "memory":
            self.transport = MemoryTransport(bus)
        else:
            from o2ca2.transport.zenoh_transport import ZenohTransport

            self.transport = ZenohTransport(self.config.zenoh)
        self._servants: dict[str, Servant] = {}
        self.resolved: dict[str, str] = {}  # name -> key prefix, from a name server
        self._lock = threading.Lock()
        self._closed = False
        self._started_once = False  # _before_first_start ran (the first object's start)
        _register_exit(self.close)

    # ------------------------------------------------------------------------------ objects

    def serve(
        self,
        obj: Skeleton,
        name: str,
        *,
        period_s: float | None = None,
        priority: int | None = None,
        overrun: OverrunPolicy = "skip",
        queue_size: int | None = None,
        enabled: bool = True,
        start_periodic: bool = True,
    ) -> Servant:
        """Run ``obj`` as ``name`` until stopped; returns its handle (see :func:`o2ca2.serve`).

        ``start_periodic=False``: the object is reachable but its periodic thread waits for
        :meth:`Servant.start_periodic` (how a host starts a process's objects together)."""
        check_name(name)
        if self._closed:
            raise errors.Stopped(name, "", "the system is closed")
        if not isinstance(obj, Skeleton) or not hasattr(type(obj), "interface"):
            raise TypeError(f"{name}: {type(obj).__name__} does not implement a generated skeleton")
        with self._lock:
            if name in self._servants:
                raise errors.NameTaken(name, "", "already served in this process")
            taken = self.transport.liveliness_list(self.keys.token(name), 0.5)
            if taken:
                raise errors.NameTaken(name, "", "the name is held by a live object")
            servant = Servant(
                self,
                obj,
                name,
                period_s=period_s,
                priority=priority,
                overrun=overrun,
                queue_size=queue_size,
            )
            servant.enabled = enabled
            self._servants[name] = servant
        self._before_first_start()
        try:
            return servant.start(start_periodic=start_periodic)
        except BaseException:
            servant.stop(1.0)
            raise

    def _before_first_start(self) -> None:
        """Once, before the first object starts: the process's other threads favoured
        (:func:`~o2ca2.runtime.priority.favour_other_threads`), then the session's warm-up."""
        if self._started_once:
            return
        self._started_once = True
        favoured = favour_other_threads(self.config.priorities)
        if favoured:
            _log.debug("%d threads of the process at nice %d", favoured, OTHER_THREADS_NICE)
        self._warm_up()

    def _warm_up(self) -> None:
        """The session's first large message (``SystemConfig.warm_up_bytes``), sent before any
        periodic thread of the process is running."""
        if self.config.warm_up_bytes == 0:
            return
        try:
            took_s = self.transport.warm_up(self.keys.warm_up(), self.config.warm_up_bytes)
        except Exception as exc:  # best effort: the objects start anyway
            _log.warning("warm-up of the %s session failed: %s", self.transport.kind, exc)
            return
        _log.debug("warm-up: %d bytes in %.1f ms", self.config.warm_up_bytes, 1e3 * took_s)

    def local_servant(self, name: str) -> Servant | None:
        """The servant of ``name`` if it runs in this process."""
        return self._servants.get(name)

    def servants(self) -> list[Servant]:
        with self._lock:
            return list(self._servants.values())

    def _forget(self, servant: Servant) -> None:
        with self._lock:
            if self._servants.get(servant.name) is servant:
                del self._servants[servant.name]

    # ------------------------------------------------------------------------------ clients

    def connect(
        self, name: str, stub_cls: type[S], timeout_s: float | None = None, *, check: bool = True
    ) -> S:
        """A stub for object ``name`` (see :func:`o2ca2.connect`)."""
        from o2ca2.client.connect import connect

        return connect(self, name, stub_cls, timeout_s, check=check)

    def watch(
        self,
        target: str | Stub,
        topic: str,
        callback: Callable[[Any], None],
        interface: InterfaceSpec | None = None,
    ) -> Handle:
        """Subscribe to an attribute or to notifications (see :func:`o2ca2.watch`)."""
        from o2ca2.client.connect import watch

        return watch(self, target, topic, callback, interface)

    def meta(self, name: str, service: str, timeout_s: float | None = None) -> dict[str, Any]:
        """Call a built-in meta-service (describe, status, enable, disable, shutdown) by name."""
        from o2ca2.client.caller import RemoteCaller
        from o2ca2.client.connect import resolve_root

        servant = self.local_servant(name)
        if servant is not None:
            return servant.meta(service)
        caller = RemoteCaller(self, name, resolve_root(self, name), _NO_INTERFACE)
        return caller.meta(service, timeout_s)

    # ------------------------------------------------------------------------------ lifetime

    def close(self, timeout: float = 5.0) -> bool:
        """Stop every object served here and close the transport; True if all threads joined."""
        if self._closed:
            return True
        self._closed = True
        ok = True
        for servant in self.servants():
            ok = servant.stop(timeout) and ok
        try:
            self.transport.close()
        except Exception:
            _log.warning("closing the transport failed", exc_info=True)
        global _current
        if _current is self:
            _current = None
        return ok

    @property
    def closed(self) -> bool:
        return self._closed

    def __enter__(self) -> System:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


_NO_INTERFACE = InterfaceSpec(name="", idl_text="", version_hash="", operations={})
_current: System | None = None
_current_lock = threading.Lock()


def init(config: SystemConfig | dict[str, Any] | None = None, **kwargs: Any) -> System:
    """Create this process's current system (closing a previous one) and return it."""
    global _current
    if isinstance(config, dict):
        config = SystemConfig.from_dict(config)
    if config is None:
        config = SystemConfig.from_env()
    if kwargs:
        config = config.model_copy(update=kwargs)
    with _current_lock:
        previous, _current = _current, None
    if previous is not None:
        previous.close()
    system = System(config, **({"bus": MemoryBus()} if config.transport == "memory" else {}))
    with _current_lock:
        _current = system
    _sigterm_exits()
    return system


def current() -> System:
    """The current system, created from ``$O2CA2_CONFIG`` on first use."""
    global _current
    with _current_lock:
        if _current is None or _current.closed:
            _current = System(SystemConfig.from_env())
            _sigterm_exits()
        return _current


def shutdown() -> None:
    """Close the current system, if any."""
    with _current_lock:
        system = _current
    if system is not None:
        system.close()
