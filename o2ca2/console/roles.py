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
    "idl_enum",
    "idl_params",
    "release_call",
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


def idl_enum(idl_text: str, type_name: str) -> dict[str, int] | None:
    """Members of enum ``type_name`` (scoped or not) in ``idl_text``: ``{NAME: value}``."""
    short = type_name.rsplit("::", 1)[-1]
    for match in re.finditer(r"\benum\s+([\w:]+)\s*\{([^}]*)\}", idl_text or ""):
        if match.group(1).rsplit("::", 1)[-1] != short:
            continue
        members: dict[str, int] = {}
        for index, part in enumerate(p.strip() for p in match.group(2).split(",")):
            if not part:
                continue
            name, _, value = part.partition("=")
            members[name.strip()] = int(value) if value.strip() else index
        return members
    return None


def _behaviour_value(idl_text: str, typ: str, behaviour: str) -> Any:
    """``behaviour`` as the operation expects it: a string, or an enum member's value."""
    if typ in ("string", "str", "<class 'str'>"):
        return behaviour
    members = idl_enum(idl_text, typ)
    if not members:
        return behaviour
    wanted = behaviour.upper()
    for name, value in members.items():
        if name == wanted or name.endswith("_" + wanted):
            return value
    return behaviour


def behaviour_call(
    operations: list[str], idl_text: str, behaviour: str, enable: bool
) -> Call | None:
    """The call that enables or disables one behaviour of a high-level controller, if any.

    Knows ``set_behaviour_enabled(name, enabled)`` and ``enable_behaviour(b)`` /
    ``disable_behaviour(b)``, where the behaviour is a string or an IDL enum whose member names
    end with the behaviour's name (``BEHAVIOUR_WALL_AVOIDANCE`` for ``wall_avoidance``).
    """
    for op in ("set_behaviour_enabled", "set_behavior_enabled"):
        if op in operations:
            params = [p for p in idl_params(idl_text, op) or [] if p[0] != "out"]
            args: dict[str, Any] = {}
            for _, typ, pname in params:
                if typ in ("boolean", "bool", "<class 'bool'>"):
                    args[pname] = enable
                else:
                    args[pname] = _behaviour_value(idl_text, typ, behaviour)
            return Call(op, args or {"name": behaviour, "enabled": enable})
    verb = "enable" if enable else "disable"
    for op in (f"{verb}_behaviour", f"{verb}_behavior"):
        if op in operations:
            params = [p for p in idl_params(idl_text, op) or [] if p[0] != "out"]
            if not params:
                return Call(op, {"name": behaviour})
            _, typ, pname = params[0]
            return Call(op, {pname: _behaviour_value(idl_text, typ, behaviour)})
    return None


def release_call(operations: list[str]) -> Call | None:
    """The controller's "joystick released" operation, if it has one."""
    op = _first(operations, ("release_teleoperation", "release_teleop", "teleop_release"))
    return Call(op, {}) if op else None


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
