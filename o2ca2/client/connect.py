"""``connect``: resolve a name to a stub, check its interface, wait until it is reachable."""

from __future__ import annotations

import difflib
import json
import logging
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

from o2ca2 import errors
from o2ca2.client.caller import LocalCaller, RemoteCaller
from o2ca2.interface import InterfaceSpec, Stub
from o2ca2.runtime.meta import Description, Notification
from o2ca2.transport.base import Handle, NoRoute, TransportTimeout
from o2ca2.transport.codec import PROTOCOL_VERSION, decode_json, decode_model
from o2ca2.transport.keyexpr import check_name

if TYPE_CHECKING:
    from o2ca2.runtime.system import System

__all__ = ["check_interface", "connect", "did_you_mean", "resolve_root", "watch"]

S = TypeVar("S", bound=Stub)
_log = logging.getLogger("o2ca2.client")


def did_you_mean(system: System, name: str) -> str:
    """`` (did you mean a, b?)`` from the live object names, or ``""``."""
    try:
        names = [
            system.keys.name_from_token(k)
            for k in system.transport.liveliness_list(system.keys.tokens(), 0.5)
        ]
    except Exception:
        names = []
    close = difflib.get_close_matches(name, names, n=3, cutoff=0.5)
    return f" (did you mean {', '.join(close)}?)" if close else ""


def check_interface(name: str, desc: Description | dict[str, Any], wanted: InterfaceSpec) -> None:
    """Raise :class:`InterfaceMismatch` unless the object implements ``wanted`` exactly and
    speaks this o2ca2's protocol version."""
    d = desc if isinstance(desc, Description) else Description.model_validate(desc)
    if d.protocol != PROTOCOL_VERSION:
        raise errors.InterfaceMismatch(
            name,
            "",
            f"the object speaks o2ca2 protocol {d.protocol}, this client {PROTOCOL_VERSION} "
            "(run both with the same o2ca2 version)",
        )
    if d.interface == wanted.name:
        if d.version_hash != wanted.version_hash:
            raise errors.InterfaceMismatch(
                name,
                "",
                f"interface {wanted.name} version {wanted.version_hash[:12]} expected, "
                f"object has {d.version_hash[:12]} (regenerate the stub or restart the object)",
            )
        return
    if wanted.name not in d.bases:
        raise errors.InterfaceMismatch(name, "", f"is a {d.interface}, not a {wanted.name}")


def resolve_root(system: System, name: str) -> str:
    """The key prefix of ``name``: from a name server when one answers, else the key scheme.

    Cached per system: object keys depend on the name only, so a resolution stays valid across
    restarts of the object and of the name server.
    """
    cached = system.resolved.get(name)
    if cached is not None:
        return cached
    root = system.keys.object_root(name)
    ns_key = system.keys.call(
        system.keys.naming_root(system.config.naming.service_prefix), "resolve"
    )
    try:
        reply = system.transport.query(
            ns_key,
            json.dumps({"name": name}).encode(),
            None,
            system.config.naming.resolve_timeout_s,
        )
    except (NoRoute, TransportTimeout):
        if system.config.naming.required:
            raise errors.Unavailable("naming", "resolve", "no name server answers") from None
        return root
    if reply.ok:
        try:
            root = str(json.loads(reply.payload)["result"]["key_prefix"]) or root
        except (ValueError, KeyError, TypeError):
            return root
        system.resolved[name] = root  # only a name server's answer is cached
    return root


def connect(
    system: System,
    name: str,
    stub_cls: type[S],
    timeout_s: float | None = None,
    *,
    check: bool = True,
) -> S:
    """A stub for ``name``; in-process objects are called directly. See :func:`o2ca2.connect`."""
    check_name(name)
    timeout = timeout_s if timeout_s is not None else system.config.default_timeout_s
    servant = system.local_servant(name)
    if servant is not None:
        if check:
            check_interface(name, servant.describe(), stub_cls.interface)
        return stub_cls(LocalCaller(system, servant), name)
    caller = RemoteCaller(system, name, resolve_root(system, name), stub_cls.interface)
    try:
        desc = caller.meta("describe", timeout)
    except errors.Unavailable:
        raise errors.NotFound(
            name, "", f"no object named {name!r} within {timeout:g} s{did_you_mean(system, name)}"
        ) from None
    if check:
        check_interface(name, desc, stub_cls.interface)
    return stub_cls(caller, name)


def watch(
    system: System,
    target: str | Stub,
    topic: str,
    callback: Callable[[Any], None],
    interface: InterfaceSpec | None = None,
) -> Handle:
    """Call ``callback`` for every sample of an attribute, or of notifications.

    ``topic`` is an attribute name (callback gets its value, decoded with ``interface`` or the
    stub's; a JSON dict otherwise), ``"notifications"`` (every kind) or ``"notifications/<kind>"``
    (callback gets a :class:`Notification`). Returns a handle: ``undeclare()`` stops watching.
    """
    if isinstance(target, Stub):
        name, interface = target.object_name, interface or target.interface
    else:
        name = target
    root = system.keys.object_root(check_name(name))
    if topic == "notifications" or topic.startswith("notifications/"):
        kind = topic.partition("/")[2] or "*"
        key = system.keys.notification(root, kind)

        def decode(payload: bytes, attachment: bytes | None) -> Any:
            return Notification.model_validate_json(payload)
    else:
        key = system.keys.attribute(root, topic)
        op = interface.operations.get(f"_get_{topic}") if interface is not None else None
        if interface is not None and op is None:
            raise KeyError(f"{name}: {interface.name} has no attribute {topic!r}")

        def decode(payload: bytes, attachment: bytes | None) -> Any:
            if op is None:
                return decode_json(payload).get("result")
            return getattr(decode_model(op.reply_model, payload), "result", None)

    def on_sample(_key: str, payload: bytes, attachment: bytes | None) -> None:
        try:
            value = decode(payload, attachment)
        except Exception:
            _log.warning("watch %s/%s: undecodable sample", name, topic, exc_info=True)
            return
        try:
            callback(value)
        except Exception:
            _log.exception("watch %s/%s: callback raised", name, topic)

    return system.transport.subscribe(key, on_sample)
