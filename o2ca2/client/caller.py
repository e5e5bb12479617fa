"""Callers: how a stub's call reaches its object (in-process, or over a transport)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel

from o2ca2 import errors
from o2ca2.interface import InterfaceSpec, OperationSpec
from o2ca2.transport.base import NoRoute, TransportTimeout
from o2ca2.transport.codec import decode_error, decode_model, encode_model

if TYPE_CHECKING:
    from o2ca2.runtime.servant import Servant
    from o2ca2.runtime.system import System

__all__ = ["LocalCaller", "RemoteCaller"]


class LocalCaller:
    """Direct call into a servant of this process: no serialization, no thread hop."""

    def __init__(self, system: System, servant: Servant) -> None:
        self.system, self.servant = system, servant
        self.name = servant.name

    def call(self, op: OperationSpec, args: BaseModel, timeout_s: float | None) -> BaseModel | None:
        timeout = timeout_s if timeout_s is not None else self.system.config.default_timeout_s
        return self.servant.call_local(op, args, timeout)

    def meta(self, service: str, timeout_s: float | None = None) -> dict[str, Any]:
        return self.servant.meta(service)


class RemoteCaller:
    """A call over the system's transport to ``<root>/call/<op>``.

    A call whose object is not (or not yet) visible is retried with a short backoff until its
    timeout, then fails with :class:`Unavailable`; a matched call without a reply fails with
    :class:`CallTimeout`. Timeouts are o2ca2-clock seconds.
    """

    def __init__(self, system: System, name: str, root: str, interface: InterfaceSpec) -> None:
        self.system, self.name, self.root, self.interface = system, name, root, interface
        keys = system.keys
        self._keys = {op: keys.call(root, op) for op in interface.operations}
        # every call carries the caller's version hash: a replaced object answers a mismatch
        self._params = f"v={interface.version_hash}" if interface.version_hash else ""

    def call(self, op: OperationSpec, args: BaseModel, timeout_s: float | None) -> BaseModel | None:
        system = self.system
        timeout = timeout_s if timeout_s is not None else system.config.default_timeout_s
        payload, attachment = encode_model(args)
        key = self._keys.get(op.name) or system.keys.call(self.root, op.name)
        tr = system.transport
        if op.oneway:
            self._retry(
                lambda remaining: tr.send_oneway(key, payload, attachment) or _no_route(),
                op.name,
                timeout,
            )
            return None
        params = self._params
        # the first attempt is made here (the common case); _retry takes over when the object
        # is not visible yet, with the deadline counted from now
        wall_timeout = system.clock.wall_duration(timeout)
        started = time.monotonic()
        try:
            reply = tr.query(key, payload, attachment, max(wall_timeout, 0.001), params)
        except NoRoute:
            reply = self._retry(
                lambda remaining: tr.query(key, payload, attachment, remaining, params),
                op.name,
                timeout,
                started,
            )
        except TransportTimeout:
            raise errors.CallTimeout(self.name, op.name, f"no reply within {timeout:g} s") from None
        if reply.ok:
            return decode_model(op.reply_model, reply.payload, reply.attachment)
        raise decode_error(reply.payload, self.name, op.name, self.interface.exceptions)

    def meta(self, service: str, timeout_s: float | None = None) -> dict[str, Any]:
        """Call a built-in meta-service; returns its JSON reply as a dict."""
        import json

        timeout = timeout_s if timeout_s is not None else self.system.config.default_timeout_s
        key = self.system.keys.meta(self.root, service)
        tr = self.system.transport
        reply = self._retry(lambda remaining: tr.query(key, b"", None, remaining), service, timeout)
        if not reply.ok:
            raise decode_error(reply.payload, self.name, service)
        return json.loads(reply.payload)

    def _retry(
        self, attempt: Any, operation: str, timeout_s: float, failed_at: float | None = None
    ) -> Any:
        """Run ``attempt(remaining_wall_s)`` until it does not raise :class:`NoRoute` or the
        timeout passes; ``failed_at``: monotonic start of a first attempt that already failed."""
        wall_timeout = self.system.clock.wall_duration(timeout_s)
        failed = failed_at is not None
        deadline = (failed_at if failed_at is not None else time.monotonic()) + wall_timeout
        backoff = 0.002
        while True:
            remaining = deadline - time.monotonic()
            if failed:  # no route yet: wait a little longer each time, until the deadline
                if remaining <= backoff:
                    raise errors.Unavailable(
                        self.name, operation, f"not reachable within {timeout_s:g} s"
                    ) from None
                time.sleep(backoff)
                backoff = min(backoff * 2, 0.05)
                remaining = deadline - time.monotonic()
            try:
                return attempt(max(remaining, 0.001))
            except NoRoute:
                failed = True
            except TransportTimeout:
                raise errors.CallTimeout(
                    self.name, operation, f"no reply within {timeout_s:g} s"
                ) from None


def _no_route() -> bool:
    raise NoRoute()
