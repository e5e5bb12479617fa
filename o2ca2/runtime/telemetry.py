"""What a servant publishes: attribute samples and notifications (drop-if-congested)."""

from __future__ import annotations

import logging
import time
from typing import TYPE_CHECKING, Any

from o2ca2.runtime.dispatch import invoke
from o2ca2.runtime.meta import Notification
from o2ca2.transport.base import Publisher
from o2ca2.transport.codec import encode_model

if TYPE_CHECKING:
    from o2ca2.runtime.servant import Servant

__all__ = ["Telemetry"]


class Telemetry:
    """Publishers of one object, created on first use; deadline misses logged at most 1/s."""

    def __init__(self, servant: Servant) -> None:
        self.servant = servant
        self._publishers: dict[str, Publisher] = {}
        self._last_miss_log = -1e9  # time.monotonic() of the last deadline-miss log line
        self._missed_unlogged = 0  # misses since that line, logged with the next one or at stop
        self._last_unlogged = ""  # the message of the last of them

    def close(self) -> None:
        for pub in self._publishers.values():
            pub.undeclare()
        self._publishers.clear()

    def _publisher(self, key: str) -> Publisher:
        pub = self._publishers.get(key)
        if pub is None:
            transport = self.servant.system.transport
            pub = self._publishers[key] = transport.declare_publisher(key)
        return pub

    def publish(self, attribute: str) -> None:
        """Publish an attribute's current value on ``attr/<attribute>`` (drop if congested)."""
        sv = self.servant
        op = sv.spec.operations.get(f"_get_{attribute}")
        if op is None:
            raise KeyError(f"{sv.name}: no attribute {attribute!r} in {sv.spec.name}")
        with sv.lock:
            reply = invoke(sv.obj, op, op.args_model(), sv.name)
        assert reply is not None
        payload = encode_model(reply)
        key = sv.system.keys.attribute(sv.root, attribute)
        self._publisher(key).put(payload)

    def publish_all(self) -> None:
        """Publish every ``@published`` attribute (after each step)."""
        for attribute in self.servant.spec.published:
            try:
                self.publish(attribute)
            except Exception:
                self.servant.log.exception("publishing %s failed", attribute)

    def notify(self, kind: str, message: str, **data: Any) -> None:
        """Publish a notification on ``notify/<kind>`` and log it."""
        sv = self.servant
        logged: str | None = message
        if kind == "deadline_missed":  # at most one log line a second
            now = time.monotonic()
            if now - self._last_miss_log < 1.0:
                self._missed_unlogged += 1
                self._last_unlogged, logged = message, None
            else:
                if self._missed_unlogged:
                    logged = f"{message} (+{self._missed_unlogged} more)"
                self._last_miss_log, self._missed_unlogged = now, 0
        elif kind == "stopped" and self._missed_unlogged:  # the misses no later line counted
            n, self._missed_unlogged = self._missed_unlogged, 0
            more = f" (+{n - 1} more)" if n > 1 else ""
            sv.log.warning("%s%s, not logged until the stop", self._last_unlogged, more)
        if logged is not None:
            level = logging.WARNING if kind in ("deadline_missed", "step_error") else logging.INFO
            sv.log.log(level, "%s", logged)
        if sv.state == "stopped" and kind != "stopped":
            return
        note = Notification(
            object=sv.name, kind=kind, message=message, time_s=sv.clock.now(), data=data
        )
        try:
            payload = encode_model(note)
            self._publisher(sv.system.keys.notification(sv.root, kind)).put(payload)
        except Exception:
            sv.log.debug("notification %s not published", kind, exc_info=True)
