"""``check_object``: does an object implement its skeleton correctly (gymnasium check_env-like)?"""

from __future__ import annotations

import inspect

from o2ca2.interface import Skeleton

__all__ = ["check_object"]


def check_object(obj: object, *, step: bool = True) -> list[str]:
    """Raise ``AssertionError`` listing every problem; return notes (warnings) otherwise.

    Checks: it is a ``Skeleton`` with an interface; every operation's method exists, is callable
    and takes the IDL's ``in``/``inout`` parameters; a periodic interface has ``step(tick)``, and
    (with ``step=True``) one step on a fresh tick returns without raising.
    """
    problems: list[str] = []
    notes: list[str] = []
    cls = type(obj)
    if not isinstance(obj, Skeleton) or not hasattr(cls, "interface"):
        raise AssertionError(f"{cls.__name__} does not implement a generated skeleton")
    spec = cls.interface
    for op in spec.operations.values():
        method = getattr(obj, op.method, None)
        if not callable(method):
            problems.append(f"{op.name}: no method {op.method}()")
            continue
        if getattr(method, "__isabstractmethod__", False):
            problems.append(f"{op.name}: {op.method}() is abstract")
        try:
            sig = inspect.signature(method)
        except (TypeError, ValueError):
            continue
        wanted = [p.name for p in op.parameters if p.direction != "out"]
        params = [
            p
            for p in sig.parameters.values()
            if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
        ]
        varargs = any(p.kind == p.VAR_POSITIONAL for p in sig.parameters.values())
        required = [p for p in params if p.default is p.empty]
        if not varargs and (len(params) < len(wanted) or len(required) > len(wanted)):
            problems.append(f"{op.name}: {op.method}{sig} does not take ({', '.join(wanted)})")
        elif [p.name for p in params[: len(wanted)]] != wanted and not varargs:
            notes.append(f"{op.name}: parameter names differ from the IDL ({', '.join(wanted)})")
    if spec.periodic:
        if not callable(getattr(obj, "step", None)):
            problems.append("periodic interface but no step(tick)")
        elif step:
            from o2ca2.interface import Tick

            try:
                obj.step(Tick(0, 0.0, 0.0, spec.period_s or 0.1))  # type: ignore[attr-defined]
            except Exception as exc:
                problems.append(f"step(tick) raised {type(exc).__name__}: {exc}")
    if problems:
        raise AssertionError(f"{cls.__name__} ({spec.name}):\n  " + "\n  ".join(problems))
    return notes
