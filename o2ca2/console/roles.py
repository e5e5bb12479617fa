"""What each object is to the console, and which of its operations the console calls.

The console knows no generated stub: it classifies objects by interface name (from the name
server's records or ``meta/describe``) and finds its operations by name in ``describe``'s
operation list, reading parameter names from the IDL text the object describes itself with. So
it works with whatever objects exist, and with the generic meta-services where an object has no
operation of its own.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

__all__ = [
    "MOVER_ROLES",
    "Call",
    "behaviour_call",
    "idl_params",
    "role_of",
    "switch_calls",
    "teleop_call",
]

# Roles whose enable/disable can make the robot move (the UI asks for confirmation).
MOVER_ROLES = frozenset({"thruster", "low_level", "high_level", "sonql"})

_ROLE_PATTERNS: tuple[tuple[str, str], ...] = (
    ("naming", r"naming|nameserver"),
    ("thruster", r"thruster"),
    ("low_level", r"low_?level"),
    ("high_level", r"high_?level"),
    ("sonql", r"sonql"),
    ("simulator", r"simulat|ground_?truth"),
    ("localization", r"locali[sz]ation"),
    ("tracking", r"target_?tracking|tracker"),
    ("leak", r"leak"),
)


def role_of(name: str, interface: str = "") -> str:
    """``thruster``, ``low_level``, ``high_level``, ``sonql``, ``simulator``, ``localization``,
    ``tracking``, ``leak``, ``naming`` or ``other``: from the interface name, else the name."""
    for text in (interface, name):
        lowered = text.lower()
        if not lowered:
            continue
        for role, pattern in _ROLE_PATTERNS:
            if re.search(pattern, lowered):
                return role
    return "other"


@dataclass(frozen=True)
class Call:
    """One call the console makes: ``op`` is an IDL operation or ``meta/<service>``."""

    op: str
    args: dict[str, Any]

    @property
    def is_meta(self) -> bool:
        return self.op.startswith("meta/")

    def __str__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self.args.items())
        return f"{self.op}({inner})"


_PARAM = re.compile(r"^\s*(in|out|inout)\s+(.+?)\s+(\w+)\s*$")


def idl_params(idl_text: str, op: str) -> list[tuple[str, str, str]] | None:
    """``[(direction, type, name), ...]`` of operation ``op`` in ``idl_text``; None if absent."""
    match = re.search(rf"\b{re.escape(op)}\s*\(([^)]*)\)", idl_text or "")
    if match is None:
        return None
    params: list[tuple[str, str, str]] = []
    for part in match.group(1).split(","):
        found = _PARAM.match(part.replace("\n", " "))
        if found:
            params.append((found.group(1), found.group(2).strip(), found.group(3)))
    return params


def _first(operations: list[str], candidates: tuple[str, ...]) -> str | None:
    for candidate in candidates:
        if candidate in operations:
            return candidate
    return None


def switch_calls(role: str, operations: list[str], enable: bool) -> list[Call]:
    """The calls that enable (or disable) an object of ``role``, in order.

    Enabling first re-enables the object's servant (``meta/enable``) and then its own operation
    (a thruster's ``enable``, a controller's ``enable_control``); disabling uses the object's own
    operation when it has one (a disabled thruster drives its motor to 0 and keeps answering),
    else ``meta/disable``.
    """
    verb = "enable" if enable else "disable"
    own = _first(operations, (f"{verb}_control", f"{verb}_controller", verb))
    if role == "naming":
        own = None
    if enable:
        return [Call("meta/enable", {})] + ([Call(own, {})] if own else [])
    return [Call(own, {})] if own else [Call("meta/disable", {})]


def behaviour_call(
    operations: list[str], idl_text: str, behaviour: str, enable: bool
) -> Call | None:
    """The call that enables or disables one behaviour of a high-level controller, if any."""
    for op in ("set_behaviour_enabled", "set_behavior_enabled", "enable_behaviour_flag"):
        if op in operations:
            params = [p for p in idl_params(idl_text, op) or [] if p[0] != "out"]
            args: dict[str, Any] = {}
            for _, typ, pname in params:
                args[pname] = enable if typ == "boolean" else behaviour
            return Call(op, args or {"name": behaviour, "enabled": enable})
    verb = "enable" if enable else "disable"
    for op in (f"{verb}_behaviour", f"{verb}_behavior"):
        if op in operations:
            params = [p for p in idl_params(idl_text, op) or [] if p[0] != "out"]
            pname = params[0][2] if params else "name"
            return Call(op, {pname: behaviour})
    return None


_TELEOP_OPS = (
    "teleoperate",
    "teleoperation",
    "set_teleoperation",
    "teleop",
    "set_teleop",
    "teleoperation_command",
    "teleop_command",
)


def teleop_call(operations: list[str], idl_text: str, surge: float, yaw: float) -> Call | None:
    """The teleoperation command of a high-level controller with normalized ``surge``, ``yaw``."""
    op = _first(operations, _TELEOP_OPS) or next((o for o in operations if "teleop" in o), None)
    if op is None:
        return None
    params = idl_params(idl_text, op)
    if not params:
        return Call(op, {"surge": surge, "yaw": yaw})
    args: dict[str, Any] = {}
    for direction, typ, pname in params:
        if direction == "out":
            continue
        lowered = pname.lower()
        if typ == "boolean":
            args[pname] = True
        elif "surge" in lowered or lowered in ("x", "forward", "u"):
            args[pname] = surge
        elif "yaw" in lowered or lowered in ("r", "turn"):
            args[pname] = yaw
        elif typ in ("double", "float"):
            args[pname] = 0.0
        else:
            args[pname] = ""
    return Call(op, args)
