"""Build an :class:`InterfaceSpec` by hand, in the shape the IDL compiler generates.

For tests and examples that must not depend on generated code. ``op()`` takes the parameters as
``(name, direction, annotation)`` triples; the args and reply models are made with pydantic.
"""

from __future__ import annotations

import hashlib
from typing import Any

from pydantic import BaseModel, ConfigDict, create_model

from o2ca2.errors import IdlException
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec

__all__ = ["interface", "op"]


class _Args(BaseModel):
    model_config = ConfigDict(extra="forbid")


def op(
    name: str,
    params: tuple[tuple[str, str, Any], ...] = (),
    result: Any = None,
    *,
    method: str | None = None,
    kind: str = "operation",
    raises: tuple[type[IdlException], ...] = (),
    oneway: bool = False,
    timeout_s: float | None = None,
    allowed_when_disabled: bool = False,
) -> OperationSpec:
    """One operation; ``params`` annotations may be ``Annotated[...]`` with pydantic constraints."""
    parameters = tuple(ParameterSpec(n, d, a) for n, d, a in params)  # type: ignore[arg-type]
    ins = {p.name: (p.annotation, ...) for p in parameters if p.direction != "out"}
    outs = {p.name: (p.annotation, ...) for p in parameters if p.direction != "in"}
    reply_fields = ({"result": (result, ...)} if result is not None else {}) | outs
    title = "".join(w.capitalize() for w in name.strip("_").split("_"))
    args_model = create_model(f"{title}Args", __base__=_Args, **ins)  # type: ignore[call-overload]
    reply_model = create_model(f"{title}Reply", __base__=_Args, **reply_fields)  # type: ignore[call-overload]
    return OperationSpec(
        name=name,
        method=method or name,
        kind=kind,  # type: ignore[arg-type]
        parameters=parameters,
        args_model=args_model,
        reply_model=reply_model,
        has_result=result is not None,
        raises=raises,
        oneway=oneway,
        timeout_s=timeout_s,
        allowed_when_disabled=allowed_when_disabled,
    )


def attribute(name: str, annotation: Any, readonly: bool = True) -> list[OperationSpec]:
    """The getter (and setter) operations of an attribute."""
    ops = [op(f"_get_{name}", (), annotation, method=name, kind="getter")]
    if not readonly:
        ops.append(
            op(f"_set_{name}", (("value", "in", annotation),), method=f"set_{name}", kind="setter")
        )
    return ops


def interface(
    name: str,
    operations: list[OperationSpec],
    *,
    period_s: float | None = None,
    priority: int | None = None,
    published: tuple[str, ...] = (),
    exceptions: tuple[type[IdlException], ...] = (),
    idl_text: str = "",
) -> InterfaceSpec:
    """An interface; the version hash is derived from the operation signatures."""
    text = idl_text or "\n".join(
        f"{o.name}({', '.join(f'{p.direction} {p.annotation} {p.name}' for p in o.parameters)})"
        for o in operations
    )
    return InterfaceSpec(
        name=name,
        idl_text=text,
        version_hash=hashlib.sha256(f"{name}\n{text}".encode()).hexdigest()[:16],
        operations={o.name: o for o in operations},
        period_s=period_s,
        priority=priority,
        published=published,
        exceptions={e.idl_name: e for e in exceptions},
    )
