"""Callers: how a stub's call reaches its object (in-process, or over a transport)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, ValidationError

from o2ca2 import errors
from o2ca2.interface import InterfaceSpec, OperationCall, OperationSpec, invalid_arguments
from o2ca2.transport.base import NoRoute, TransportTimeout
from o2ca2.transport.codec import decode_error, decoder, encoder

if TYPE_CHECKING:
    from o2ca2.runtime.servant import Servant
    from o2ca2.runtime.system import System

__all__ = ["LocalCaller", "RemoteCaller"]

_monotonic = time.monotonic


class LocalCaller:
    """Direct call into a servant of this process: no serialization, no thread hop."""

    def __init__(self, system: System, servant: Servant) -> None:
        self.system, self.servant = system, servant
        self.name = servant.name

    def call(self, op: OperationSpec, args: BaseModel, timeout_s: float | None) -> BaseModel | None:
        timeout = timeout_s if timeout_s is not None else self.system.config.default_timeout_s
        return self.servant.call_local(op, args, timeout)

    def bind(self, op: OperationSpec, object_name: str) -> OperationCall:
        """``op``'s call for a stub: validate the arguments, then :meth:`Servant.call_local`."""
        validate, call_local = op.validate_args, self.servant.call_local
        default_timeout_s = _default_timeout(self.system, op)

        def local_call(arguments: dict[str, Any], timeout_s: float | None) -> BaseModel | None:
            try:
                args = validate(arguments)
            except ValidationError as exc:
                raise invalid_arguments(exc, object_name, op.name) from None
            return call_local(op, args, timeout_s if timeout_s is not None else default_timeout_s)

        return local_call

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
        self._operations: dict[str, _RemoteOperation] = {}  # for call(): by operation name

    def call(self, op: OperationSpec, args: BaseModel, timeout_s: float | None) -> BaseModel | None:
        """Send ``op`` with validated ``args`` (the :class:`~o2ca2.interface.Caller` protocol)."""
        operation = self._operations.get(op.name)
        if operation is None or operation.op is not op:
            operation = self._operations[op.name] = _RemoteOperation(self, op)
        return operation.send(args, timeout_s)

    def bind(self, op: OperationSpec, object_name: str) -> OperationCall:
        """``op``'s call for a stub (see :class:`_RemoteOperation`)."""
        return _RemoteOperation(self, op, object_name).call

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


class _RemoteOperation:
    """One operation of one remote object, prepared once: its validator, encoder and decoder,
    key, selector parameters and default timeout. :meth:`call` is what a stub calls."""

    __slots__ = (
        "caller",
        "clock",
        "decode",
        "encode",
        "key",
        "name",
        "object_name",
        "oneway",
        "op",
        "params",
        "query",
        "timeout_s",
        "validate",
    )

    def __init__(self, caller: RemoteCaller, op: OperationSpec, object_name: str = "") -> None:
        system = caller.system
        self.caller, self.op, self.name, self.oneway = caller, op, op.name, op.oneway
        self.object_name = object_name or caller.name  # (in argument errors)
        self.validate = op.validate_args
        self.encode = encoder(op.args_model)
        self.decode = decoder(op.reply_model)
        self.key = caller._keys.get(op.name) or system.keys.call(caller.root, op.name)
        self.params = caller._params
        self.timeout_s = _default_timeout(system, op)
        self.clock = system.clock
        self.query = system.transport.query

    def call(self, arguments: dict[str, Any], timeout_s: float | None) -> BaseModel | None:
        """Validate the ``in``/``inout`` ``arguments`` here, then :meth:`send` them."""
        try:
            args = self.validate(arguments)  # = op.args_model(**arguments)
        except ValidationError as exc:
            raise invalid_arguments(exc, self.object_name, self.name) from None
        return self.send(args, timeout_s)

    def send(self, args: BaseModel, timeout_s: float | None) -> BaseModel | None:
        """Encode ``args``, query the object, decode its reply (None: a oneway operation)."""
        timeout = timeout_s if timeout_s is not None else self.timeout_s
        payload = self.encode(args)
        key, caller = self.key, self.caller
        if self.oneway:
            tr = caller.system.transport
            caller._retry(
                lambda remaining: tr.send_oneway(key, payload, None) or _no_route(),
                self.name,
                timeout,
            )
            return None
        params, query = self.params, self.query
        # the first attempt is made here (the common case); _retry takes over when the object
        # is not visible yet, with the deadline counted from now
        wall_timeout = self.clock.wall_duration(timeout)
        started = _monotonic()
        try:
            reply = query(key, payload, None, max(wall_timeout, 0.001), params)
        except NoRoute:
            reply = caller._retry(
                lambda remaining: query(key, payload, None, remaining, params),
                self.name,
                timeout,
                started,
            )
        except TransportTimeout:
            raise errors.CallTimeout(
                caller.name, self.name, f"no reply within {timeout:g} s"
            ) from None
        if reply.ok:
            return self.decode(reply.payload)
        raise decode_error(reply.payload, caller.name, self.name, caller.interface.exceptions)


def _default_timeout(system: System, op: OperationSpec) -> float:
    """The timeout of a call without ``timeout=``: the operation's ``@timeout``, else the
    system default [s, o2ca2 clock]."""
    return op.timeout_s if op.timeout_s is not None else system.config.default_timeout_s


def _no_route() -> bool:
    raise NoRoute()
