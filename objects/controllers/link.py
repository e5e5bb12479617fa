"""A lazily connected, self-healing reference to another object (used by every onboard object).

An object that depends on another (the low-level controller on localization and the thrusters, a
thruster on its motor driver) must start even when that dependency is not up yet, and must keep
running when it goes away. A :class:`Link` holds either a ready client (a stub, or any object with
the same methods — test doubles) or the *name* of an object plus the stub class to reach it with;
it connects on first use, and after a failure it waits ``retry_s`` [s] before trying again so a
periodic thread is never blocked by repeated connection attempts.

Calls go through :meth:`Link.call`, which turns every failure into :class:`LinkDown` with a
message that names the peer, so callers handle one exception type.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from typing import Any, Generic, TypeVar

import o2ca2

__all__ = ["Link", "LinkDown", "import_stub"]

T = TypeVar("T")


class LinkDown(Exception):
    """The peer could not be reached, or the call on it failed; the message says which and why."""


def import_stub(path: str) -> type[o2ca2.Stub]:
    """Import a stub class from ``"package.module:ClassName"``."""
    module_name, _, class_name = path.partition(":")
    if not class_name:
        raise ValueError(f"import_stub: expected 'module:Class', got {path!r}")
    return getattr(importlib.import_module(module_name), class_name)


class Link(Generic[T]):
    """A client of ``target``: a ready stub/double, or a name resolved with ``stub`` on first use.

    ``stub`` is a stub class or a ``"module:Class"`` path (imported when first needed, so the
    generated module of a peer may appear after this object was written). ``connect_timeout_s``
    bounds each connection attempt [s]; ``retry_s`` is the pause after a failed attempt [s].
    ``owner`` is the object holding the link: connections are made from the system it is served
    on (the process's current system when it is not served).
    """

    def __init__(
        self,
        target: str | T,
        stub: type[o2ca2.Stub] | str | None = None,
        *,
        connect_timeout_s: float = 0.2,
        retry_s: float = 1.0,
        now: Callable[[], float] = time.monotonic,
        owner: Any = None,
    ) -> None:
        self._name = target if isinstance(target, str) else getattr(target, "object_name", "")
        self._client: T | None = None if isinstance(target, str) else target
        if isinstance(target, str) and stub is None:
            raise ValueError(f"Link({target!r}): a stub class is needed to connect by name")
        self._stub = stub
        self._connect_timeout_s = connect_timeout_s
        self._retry_s = retry_s
        self._now = now
        self._owner = owner
        self._next_attempt = 0.0
        self.last_error = ""

    @property
    def name(self) -> str:
        return self._name or "?"

    @property
    def connected(self) -> bool:
        return self._client is not None

    def get(self) -> T:
        """The client, connecting if needed; raises :class:`LinkDown` while unreachable."""
        if self._client is not None:
            return self._client
        now = self._now()
        if now < self._next_attempt:
            raise LinkDown(f"{self.name}: unreachable ({self.last_error or 'not connected'})")
        try:
            stub = import_stub(self._stub) if isinstance(self._stub, str) else self._stub
            assert stub is not None
            self._client = o2ca2.connect(  # type: ignore[assignment]
                self._name, stub, self._connect_timeout_s, system=self._system()
            )
        except Exception as exc:  # any failure means "down"
            self.last_error = f"{type(exc).__name__}: {exc}"
            self._next_attempt = now + self._retry_s
            raise LinkDown(f"{self.name}: unreachable ({self.last_error})") from exc
        self.last_error = ""
        assert self._client is not None
        return self._client

    def _system(self) -> o2ca2.System | None:
        """The system the owning object is served on (None: the process's current system)."""
        servant = getattr(self._owner, "_o2ca2_servant", None)
        return getattr(servant, "system", None)

    def get_or_none(self) -> T | None:
        """The client if it can be had now, else None (never raises)."""
        try:
            return self.get()
        except LinkDown:
            return None

    def call(self, method: str, *args: Any, **kwargs: Any) -> Any:
        """Call ``method`` on the peer; any failure becomes :class:`LinkDown`.

        Declared IDL exceptions of the peer are *not* converted: they are answers, not failures.
        """
        client = self.get()
        try:
            return getattr(client, method)(*args, **kwargs)
        except o2ca2.IdlException:
            raise
        except (o2ca2.Unavailable, o2ca2.CallTimeout, o2ca2.Stopped, o2ca2.NotFound) as exc:
            self.last_error = f"{type(exc).__name__}: {exc}"
            raise LinkDown(f"{self.name}.{method}: {self.last_error}") from exc
        except o2ca2.CallError as exc:
            self.last_error = f"{type(exc).__name__}: {exc}"
            raise LinkDown(f"{self.name}.{method}: {self.last_error}") from exc
