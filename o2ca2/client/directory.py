"""Interface-free access to objects, for tools: list, raw JSON calls, raw watches."""

from __future__ import annotations

import fnmatch
import json
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from o2ca2 import errors
from o2ca2.transport.base import Handle, NoRoute, TransportTimeout
from o2ca2.transport.codec import decode_error, decode_json

if TYPE_CHECKING:
    from o2ca2.runtime.system import System

__all__ = ["list_objects", "raw_call", "raw_watch"]


def list_objects(system: System, pattern: str = "*", timeout_s: float = 2.0) -> list[dict]:
    """Records (naming::ObjectRecord as dicts) of live objects whose name matches ``pattern``.

    Asks a name server; without one, describes every live token directly.
    """
    try:
        from naming_server import naming_stub

        return [r.model_dump() for r in naming_stub(system).list(pattern, timeout=timeout_s)]
    except errors.Unavailable:
        pass
    records = []
    for key in system.transport.liveliness_list(system.keys.tokens(), timeout_s):
        name = system.keys.name_from_token(key)
        if not fnmatch.fnmatchcase(name, pattern):
            continue
        try:
            d = system.meta(name, "describe", timeout_s)
        except errors.CallError:
            d = {
                "interface": "",
                "version_hash": "",
                "host": "",
                "pid": 0,
                "key_prefix": system.keys.object_root(name),
                "start_time_s": 0.0,
            }
        records.append(
            {
                "name": name,
                "interface_name": d["interface"],
                "version_hash": d["version_hash"],
                "host": d["host"],
                "pid": d["pid"],
                "key_prefix": d["key_prefix"],
                "state": "running" if d["interface"] else "unknown",
                "start_time_s": d["start_time_s"],
            }
        )
    return sorted(records, key=lambda r: r["name"])


def _binary_summary(value: Any) -> Any:
    if isinstance(value, bytes):
        return f"<{len(value)} bytes>"
    if isinstance(value, dict):
        return {k: _binary_summary(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_binary_summary(v) for v in value]
    return value


def raw_call(
    system: System, name: str, operation: str, arguments: dict[str, Any], timeout_s: float = 2.0
) -> Any:
    """Call ``operation`` (or ``meta/<service>``) with JSON ``arguments``; the decoded reply."""
    root = system.keys.object_root(name)
    if operation.startswith("meta/"):
        return system.meta(name, operation[5:], timeout_s)
    key = system.keys.call(root, operation)
    try:
        reply = system.transport.query(key, json.dumps(arguments).encode(), None, timeout_s)
    except NoRoute:
        raise errors.Unavailable(name, operation, "not reachable") from None
    except TransportTimeout:
        raise errors.CallTimeout(name, operation, f"no reply within {timeout_s:g} s") from None
    if not reply.ok:
        raise decode_error(reply.payload, name, operation)
    return _binary_summary(decode_json(reply.payload))


def raw_watch(
    system: System, name: str, topic: str, callback: Callable[[str, Any], None]
) -> Handle:
    """``callback(key, value)`` for each sample of an attribute or of notifications (JSON)."""
    root = system.keys.object_root(name)
    if topic == "notifications" or topic.startswith("notifications/"):
        key = system.keys.notification(root, topic.partition("/")[2] or "*")
    else:
        key = system.keys.attribute(root, topic)

    def on_sample(k: str, payload: bytes, attachment: bytes | None) -> None:
        value = _binary_summary(decode_json(payload))
        if isinstance(value, dict) and set(value) == {"result"}:
            value = value["result"]
        callback(k, value)

    return system.transport.subscribe(key, on_sample)
