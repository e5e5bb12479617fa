"""A served object: its requests thread, periodic thread, lock, lifecycle and meta-services.

Transport callbacks only call :meth:`Servant.handle_query`, which answers meta-services at once and
enqueues operations into a bounded queue (a full queue answers *busy*). The requests thread decodes
and validates the arguments, runs the operation under the object's lock and replies. In-process
callers use :meth:`call_local`: the same checks and lock, no serialization, no thread hop.
"""

from __future__ import annotations

import difflib
import logging
import os
import queue
import threading
import time
import traceback
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, ValidationError

from o2ca2 import errors
from o2ca2.interface import OperationSpec, Skeleton, Tick
from o2ca2.runtime.dispatch import dispatch, invalid_argument, invoke
from o2ca2.runtime.meta import Description, Status
from o2ca2.runtime.periodic import OverrunPolicy, PeriodicThread
from o2ca2.runtime.priority import apply_thread_priority
from o2ca2.runtime.requests import BoundedQueue, Request, Stats
from o2ca2.runtime.telemetry import Telemetry
from o2ca2.transport.base import Handle, IncomingQuery
from o2ca2.transport.codec import PROTOCOL_VERSION, encode_error

if TYPE_CHECKING:
    from o2ca2.runtime.system import System

__all__ = ["MAX_REQUEST_BYTES", "Servant"]

MAX_REQUEST_BYTES = 64 * 1024 * 1024  # larger requests are refused without decoding [bytes]


class Servant:
    """Runs one object in this process. Returned by :func:`o2ca2.serve`; a context manager."""

    def __init__(
        self,
        system: System,
        obj: Skeleton,
        name: str,
        *,
        period_s: float | None = None,
        priority: int | None = None,
        overrun: OverrunPolicy = "skip",
        queue_size: int | None = None,
    ) -> None:
        spec = type(obj).interface
        self.system, self.obj, self.name, self.spec = system, obj, name, spec
        self.period_s = period_s if period_s is not None else spec.period_s
        self.priority = priority if priority is not None else spec.priority
        self.clock = system.clock
        self.root = system.keys.object_root(name)
        self._version_param = f"v={spec.version_hash}"
        # full call key -> the operation's Dispatch: the lookup of the common path of handle_query
        self._calls = {
            system.keys.call(self.root, n): dispatch(op) for n, op in spec.operations.items()
        }
        # (in memory the "transport thread" is the caller's own: never inline there)
        self._inline = system.config.inline_requests and system.transport.kind == "zenoh"
        self.log = logging.getLogger(f"o2ca2.object.{name}")
        self.lock = threading.RLock()
        self.state = "created"
        self.enabled = True
        self.stats = Stats()
        self.priority_applied: dict[str, str] = {}
        self.start_time_s = self.clock.now()
        self._queue = BoundedQueue(queue_size or system.config.request_queue_size)
        self._requests = threading.Thread(
            target=self._serve_requests, name=f"{name}:requests", daemon=True
        )
        self._periodic = (
            PeriodicThread(self, self.period_s, overrun) if self.period_s is not None else None
        )
        self._declared: list[Handle] = []
        self.telemetry = Telemetry(self)
        self._stopped = threading.Event()
        self._state_lock = threading.Lock()
        self._joined = False
        if self._periodic is not None and not callable(getattr(obj, "step", None)):
            raise TypeError(f"{name}: a periodic object needs a step(tick) method")
        object.__setattr__(obj, "_o2ca2_servant", self)

    # ----------------------------------------------------------------------------- lifecycle

    def start(self, start_periodic: bool = True) -> Servant:
        """Start both threads, then make the object reachable (queryable, then token).

        ``start_periodic=False`` leaves the periodic thread to :meth:`start_periodic` (a host serves
        all its objects first: a declaration can hold the interpreter lock for tens of ms).
        """
        tr = self.system.transport
        on_start = getattr(self.obj, "on_start", None)
        if callable(on_start):
            with self.lock:
                on_start()
        self.state = "running"
        self._requests.start()
        if start_periodic:
            self.start_periodic()
        # One queryable: its callback only enqueues operations (or answers an error at once) and
        # answers meta-services inline. (direct=True, on zenoh's own thread, measured no faster.)
        self._declared.append(tr.declare_queryable(f"{self.root}/**", self.handle_query))
        self._declared.append(tr.declare_token(self.system.keys.token(self.name)))
        self.log.info("%s (%s) running", self.name, self.spec.name)
        return self

    def start_periodic(self) -> None:
        """Start the periodic thread, once, while the object runs (none: nothing to do)."""
        with self._state_lock:
            if self._periodic is None or self.state != "running":
                return
            if self._periodic.thread.ident is None:
                self._periodic.start()

    def stop(self, timeout: float = 5.0) -> bool:
        """Stop the object; True when both threads joined within ``timeout`` [s, wall]."""
        with self._state_lock:
            if self.state == "stopped" or self._stopped.is_set():
                return self._joined
            self.state = "stopped"
        for handle in reversed(self._declared):
            try:
                handle.undeclare()
            except Exception:
                self.log.debug("undeclare failed", exc_info=True)
        self._declared.clear()
        if self._periodic is not None:
            self._periodic.stop()
        self._drain_queue()
        deadline = time.monotonic() + timeout
        me = threading.current_thread()
        joined = True
        threads = [self._requests] + ([self._periodic.thread] if self._periodic else [])
        for thread in threads:
            if thread is not me and thread.ident is not None:
                thread.join(max(0.0, deadline - time.monotonic()))
                joined = joined and not thread.is_alive()
        on_stop = getattr(self.obj, "on_stop", None)
        if callable(on_stop):
            try:
                with self.lock:
                    on_stop()
            except Exception:
                self.log.exception("%s.on_stop raised", self.name)
        self.notify("stopped", f"{self.name} stopped")
        self.telemetry.close()
        self._joined = joined
        self.system._forget(self)
        self._stopped.set()
        return joined

    def _drain_queue(self) -> None:
        """Refuse the queued requests; queued lifecycle hooks still run, then the thread ends."""
        hooks = []
        while True:
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                break
            if isinstance(item, _Hook):
                hooks.append(item)
            elif item is not None and item[1] is not None:
                self._reply_error(
                    item[1], errors.Stopped(self.name, item[0].name, "object stopped")
                )
        for hook in hooks:
            self._queue.put(hook)
        self._queue.put_nowait(None)

    def wait(self, timeout: float | None = None) -> bool:
        """Block until the object stops (Ctrl-C still works); True if it stopped."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while not self._stopped.wait(0.2):
            if deadline is not None and time.monotonic() >= deadline:
                return False
        return True

    @property
    def stopped(self) -> bool:
        return self._stopped.is_set()

    def __enter__(self) -> Servant:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def __repr__(self) -> str:
        return f"<Servant {self.name} ({self.spec.name}) {self.state}>"

    # ----------------------------------------------------------------------------- meta

    def describe(self) -> Description:
        return Description(
            name=self.name,
            interface=self.spec.name,
            version_hash=self.spec.version_hash,
            idl_text=self.spec.idl_text,
            host=self.system.config.host,
            pid=os.getpid(),
            start_time_s=self.start_time_s,
            start_epoch=self.clock.start_epoch,
            key_prefix=self.root,
            operations=sorted(self.spec.operations),
            published=list(self.spec.published),
            bases=list(self.spec.bases),
            protocol=PROTOCOL_VERSION,
        )

    def status(self) -> Status:
        s = self.stats
        return Status(
            name=self.name,
            state=self.state,
            enabled=self.enabled,
            period_s=self.period_s,
            priority=self.priority,
            priority_applied=", ".join(f"{k}: {v}" for k, v in self.priority_applied.items()),
            steps=s.steps,
            overruns=s.overruns,
            missed_periods=s.missed_periods,
            step_errors=s.step_errors,
            lateness=s.lateness.summary(),
            execution=s.execution.summary(),
            requests=s.requests,
            request_errors=s.request_errors,
            busy_rejections=s.busy,
            request_latency=s.latency.summary(),
            queue_depth=self._queue.qsize(),
            uptime_s=self.clock.now() - self.start_time_s,
        )

    def enable(self) -> None:
        """Enable at once; the object's ``on_enable()`` runs right after (see :meth:`_hook`)."""
        if not self.enabled:
            self.enabled = True
            self.notify("enabled", f"{self.name} enabled")
            self._hook("on_enable")

    def disable(self) -> None:
        """Disable at once; the object's ``on_disable()`` runs right after (see :meth:`_hook`)."""
        if self.enabled:
            self.enabled = False
            self.notify("disabled", f"{self.name} disabled")
            self._hook("on_disable")

    def _hook(self, hook: str) -> None:
        """Queue the object's lifecycle ``hook`` (if it defines one) for the requests thread.

        Never run here: meta-services are answered on the transport's callback thread, and a
        hook may call other objects. On the requests thread it runs under the object lock, in
        order with the requests queued before it; the queue's size limit does not apply to it.
        """
        if callable(getattr(self.obj, hook, None)):
            self._queue.put(_Hook(self, hook))

    def _run_hook(self, hook: str) -> None:
        """Run a lifecycle hook under the object lock; an exception is logged and notified."""
        try:
            with self.lock:
                getattr(self.obj, hook)()
        except Exception as exc:
            self.log.exception("%s.%s raised", self.name, hook)
            self.notify("hook_error", f"{self.name}.{hook}: {type(exc).__name__}: {exc}", hook=hook)

    def shutdown(self) -> None:
        """Stop from another thread (so a meta-service reply can go out first)."""
        threading.Thread(target=self.stop, name=f"{self.name}:shutdown", daemon=True).start()

    def meta(self, service: str) -> dict[str, Any]:
        """Run a meta-service by name; returns its JSON-able reply."""
        if service == "describe":
            return self.describe().model_dump()
        if service == "status":
            return self.status().model_dump()
        if service == "enable":
            self.enable()
        elif service == "disable":
            self.disable()
        elif service == "shutdown":
            self.shutdown()
            return {"stopping": True}
        else:
            raise errors.NotFound(
                self.name,
                service,
                "no such meta-service (describe, status, enable, disable, shutdown)",
            )
        return {"enabled": self.enabled}

    # ----------------------------------------------------------------------------- requests

    def serve_alias(self, root: str) -> None:
        """Also answer on ``<root>/**`` (e.g. the shared name-server key)."""
        handle = self.system.transport.declare_queryable(
            f"{root}/**", lambda q: self.handle_query(q, root)
        )
        self._declared.insert(0, handle)

    def handle_query(self, q: IncomingQuery, root: str | None = None) -> None:
        """Transport callback: never blocks, always replies (or enqueues to reply later)."""
        try:
            d = self._calls.get(q.key) if root is None else None
            if d is None:
                kind, _, rest = q.key[len(root or self.root) + 1 :].partition("/")
                if kind == "meta":
                    import json

                    q.reply(json.dumps(self.meta(rest)).encode())
                    return
                if kind != "call":
                    raise errors.NotFound(self.name, rest or kind, f"no such key {q.key!r}")
                op = self.spec.operations.get(rest)
                if op is None:
                    close = difflib.get_close_matches(rest, list(self.spec.operations), n=3)
                    hint = f" (did you mean {', '.join(close)}?)" if close else ""
                    raise errors.NotFound(self.name, rest, f"no such operation{hint}")
                d = dispatch(op)
            if self.state != "running":
                raise errors.Stopped(self.name, d.name, "object stopped")
            params = q.parameters
            if params != self._version_param and params and "v=" in params:
                self._check_version(d.name, params)
            if len(q.payload) + len(q.attachment or b"") > MAX_REQUEST_BYTES:
                raise errors.InvalidArgument(
                    self.name, d.name, f"request of {len(q.payload)} bytes exceeds the limit"
                )
            if (
                self._inline
                and not d.oneway
                and not self._queue.qsize()
                and self.lock.acquire(blocking=False)
            ):
                try:  # idle object: run it here, saving the hand-off to the requests thread
                    self._serve_one((d, q, None, time.perf_counter()))
                finally:
                    self.lock.release()
                return
            try:
                self._queue.put_nowait((d, q, None, time.perf_counter()))
            except queue.Full:
                self.stats.busy += 1
                raise errors.Busy(
                    self.name, d.name, f"request queue full ({self._queue.maxsize})"
                ) from None
        except Exception as exc:
            self._reply_error(q, exc, traceback.format_exc())

    def _check_version(self, operation: str, params: str) -> None:
        for item in params.split(";"):
            key, _, value = item.partition("=")
            if key == "v" and value and value != self.spec.version_hash:
                raise errors.InterfaceMismatch(
                    self.name,
                    operation,
                    f"caller has {self.spec.name} version {value[:12]}, object has "
                    f"{self.spec.version_hash[:12]} (regenerate the stub or restart the object)",
                )

    def _reply_error(self, q: IncomingQuery, exc: BaseException, tb: str = "") -> None:
        operation = getattr(exc, "operation", "") or q.key.rsplit("/", 1)[-1]
        try:
            q.reply_err(encode_error(exc, self.name, operation, tb))
        except Exception:
            self.log.debug("could not send error reply", exc_info=True)

    def _serve_requests(self) -> None:
        self.priority_applied["requests"] = apply_thread_priority(
            self.priority, self.name, self.system.config.priorities
        )
        while (item := self._queue.get()) is not None:
            if item.__class__ is tuple:  # a Request
                self._serve_one(item)
            else:  # a lifecycle hook
                item.run()

    def _serve_one(self, req: Request) -> None:
        d, q, args, enqueued = req
        stats = self.stats
        stats.requests += 1
        replied = False  # (a reply, ok or error, also finalizes the query)
        try:
            if args is None:  # (then q is not None: a remote request)
                try:  # (_decode, inlined)
                    args = d.decode(q.payload)  # type: ignore[union-attr]
                except ValidationError as exc:
                    raise invalid_argument(exc, self.name, d.name) from None
                except (ValueError, UnicodeDecodeError) as exc:
                    raise errors.InvalidArgument(
                        self.name, d.name, f"malformed request: {exc}"
                    ) from None
            if not self.enabled:
                self._check_enabled(d.op)
            with self.lock:
                reply = d.run(self.obj, args, self.name)
            if reply is not None and q is not None:  # (None: a oneway operation)
                q.reply(d.encode(reply))
                replied = True
        except Exception as exc:
            stats.request_errors += 1
            if not isinstance(exc, errors.CallError | errors.IdlException):
                self.log.warning("%s.%s raised %s: %s", self.name, d.name, type(exc).__name__, exc)
            if q is not None and not d.oneway and not replied:
                replied = True
                self._reply_error(q, exc, traceback.format_exc())
        finally:
            stats.latency.add(time.perf_counter() - enqueued)
            if not replied:
                drop = getattr(q, "drop", None)
                if drop is not None:
                    drop()

    def _check_enabled(self, op: OperationSpec) -> None:
        if not self.enabled and not (op.allowed_when_disabled or op.kind == "getter"):
            raise errors.Disabled(self.name, op.name, "object is disabled")

    def call_local(self, op: OperationSpec, args: BaseModel, timeout_s: float) -> BaseModel | None:
        """An in-process call: same checks and lock as a remote one, no serialization."""
        if self.state != "running":
            raise errors.Stopped(self.name, op.name, "object stopped")
        if op.oneway:
            try:
                self._queue.put_nowait((dispatch(op), None, args, time.perf_counter()))
            except queue.Full:
                self.stats.busy += 1
                raise errors.Busy(self.name, op.name, "request queue full") from None
            return None
        if not self.enabled:
            self._check_enabled(op)
        t0 = time.perf_counter()
        self.stats.requests += 1
        lock = self.lock
        if not (lock.acquire(False) or lock.acquire(timeout=timeout_s / self.clock.scale)):
            self.stats.request_errors += 1
            raise errors.CallTimeout(
                self.name, op.name, f"object busy for more than {timeout_s:g} s"
            )
        try:
            return invoke(self.obj, op, args, self.name)
        except (errors.CallError, errors.IdlException):
            self.stats.request_errors += 1
            raise
        except Exception as exc:
            self.stats.request_errors += 1
            raise errors.RemoteError(
                self.name,
                op.name,
                f"{type(exc).__name__}: {exc}",
                type(exc).__name__,
                traceback.format_exc(),
            ) from exc
        finally:
            lock.release()
            self.stats.latency.add(time.perf_counter() - t0)

    # ----------------------------------------------------------------------------- periodic

    def run_step(self, tick: Tick) -> None:
        """One ``step`` under the object lock; an exception is logged, counted and notified."""
        try:
            with self.lock:
                self.obj.step(tick)  # type: ignore[attr-defined]
        except Exception as exc:  # the periodic thread keeps going
            self.stats.step_errors += 1
            n = self.stats.step_errors
            if n <= 3 or n % 100 == 0:  # the traceback of the first few, then every 100th
                self.log.exception("%s.step raised (error %d)", self.name, n)
            self.notify(
                "step_error", f"{self.name}.step: {type(exc).__name__}: {exc}", step=tick.index
            )

    # ----------------------------------------------------------------------------- publishing

    def publish(self, attribute: str) -> None:
        """Publish an attribute's current value now (see :class:`Telemetry`)."""
        self.telemetry.publish(attribute)

    def publish_all(self) -> None:
        """Publish every ``@published`` attribute (after each step)."""
        self.telemetry.publish_all()

    def notify(self, kind: str, message: str, **data: Any) -> None:
        """Publish a notification on ``notify/<kind>`` and log it."""
        self.telemetry.notify(kind, message, **data)


class _Hook:
    """A lifecycle hook (``on_enable`` / ``on_disable``) waiting in the request queue."""

    __slots__ = ("hook", "servant")

    def __init__(self, servant: Servant, hook: str) -> None:
        self.servant, self.hook = servant, hook

    def run(self) -> None:
        self.servant._run_hook(self.hook)
