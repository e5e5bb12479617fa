"""Architecture control: enable/disable objects and behaviours, and the emergency stop.

Shared by the UI and the ``o2ca2 enable | disable | estop`` commands. Each action returns
:class:`ActionResult` values naming every call made, so the UI can show them in the feed and the
commands can turn them into exit codes.
"""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from o2ca2 import errors
from o2ca2.console.backend import Backend, ObjectRow
from o2ca2.console.roles import Call, behaviour_call, role_of, switch_calls

__all__ = ["ActionResult", "estop", "set_behaviour", "switch"]


@dataclass
class ActionResult:
    """The outcome of one action on one object."""

    name: str
    calls: list[str] = field(default_factory=list)
    ok: bool = True
    error: str = ""

    def __str__(self) -> str:
        done = "; ".join(self.calls) or "nothing"
        return f"{self.name}: {done}" + ("" if self.ok else f" FAILED: {self.error}")


def _row(backend: Backend, name: str) -> ObjectRow:
    row = backend.row(name)
    if row is not None and row.description is not None:
        return row
    desc = backend.system.meta(name, "describe", backend.call_timeout_s)
    return ObjectRow(name, interface=desc.get("interface", ""), description=desc)


def _run(backend: Backend, name: str, calls: list[Call], timeout_s: float | None) -> ActionResult:
    result = ActionResult(name)
    for call in calls:
        try:
            backend.call_sync(name, call, timeout_s)
            result.calls.append(str(call))
        except errors.O2ca2Error as exc:
            result.ok, result.error = False, str(exc)
            break
    return result


def switch(
    backend: Backend, name: str, enable: bool, timeout_s: float | None = None
) -> ActionResult:
    """Enable or disable object ``name`` (its own operation where it has one, see roles)."""
    try:
        row = _row(backend, name)
    except errors.O2ca2Error as exc:
        return ActionResult(name, ok=False, error=str(exc))
    calls = switch_calls(role_of(name, row.interface), row.operations, enable)
    result = _run(backend, name, calls, timeout_s)
    if result.ok:
        backend.add_feed(name, "operator", f"{'enabled' if enable else 'disabled'} by the console")
    else:
        backend.add_feed(name, "operator_error", str(result), "error")
    return result


def set_behaviour(
    backend: Backend, controller: str, behaviour: str, enable: bool, timeout_s: float | None = None
) -> ActionResult:
    """Enable or disable one behaviour of the high-level controller ``controller``."""
    try:
        row = _row(backend, controller)
    except errors.O2ca2Error as exc:
        return ActionResult(controller, ok=False, error=str(exc))
    call = behaviour_call(row.operations, row.idl_text, behaviour, enable)
    if call is None:
        return ActionResult(
            controller, ok=False, error=f"{row.interface or controller} has no behaviour switch"
        )
    result = _run(backend, controller, [call], timeout_s)
    if result.ok:
        verb = "enabled" if enable else "disabled"
        backend.add_feed(controller, "operator", f"behaviour {behaviour} {verb}")
    else:
        backend.add_feed(controller, "operator_error", str(result), "error")
    return result


def estop(backend: Backend, timeout_s: float = 0.5) -> list[ActionResult]:
    """Emergency stop: disable every thruster (at once, in parallel), then the low-level control.

    Uses the current directory; thrusters are found by interface or name. Returns one result per
    object (an empty list means no thruster was known).
    """
    rows = backend.rows()
    thrusters = [r for r in rows if r.role == "thruster"]
    controllers = [r for r in rows if r.role == "low_level"]

    def stop(row: ObjectRow) -> ActionResult:
        calls = switch_calls(row.role, row.operations or ["disable"], enable=False)
        if row.role == "low_level" and not row.operations:
            calls = [Call("disable_control", {})]
        result = _run(backend, row.name, calls, timeout_s)
        if not result.ok and calls[0].op != "meta/disable":
            retry = _run(backend, row.name, [Call("meta/disable", {})], timeout_s)
            if retry.ok:
                result = retry
        return result

    targets = thrusters + controllers
    if not targets:
        backend.add_feed("console", "estop", "EMERGENCY STOP: no thruster known", "error")
        return []
    with ThreadPoolExecutor(max_workers=max(1, len(targets))) as pool:
        results = list(pool.map(stop, targets))
    failed = [r for r in results if not r.ok]
    message = "EMERGENCY STOP: " + (
        "thrusters disabled" if not failed else "FAILED on " + ", ".join(r.name for r in failed)
    )
    backend.add_feed("console", "estop", message, "error")
    return results
