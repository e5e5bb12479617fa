"""JSON Schema of every type an IDL file declares (``o2ca2 idl schema``).

The document is ``{"$schema", "title": <idl path>, "$defs": {<name>: schema}, "operations"}``;
each schema is pydantic's (draft 2020-12) for the generated model, so any JSON a generated
model accepts validates, and non-Python clients can check their messages before sending.
"""

from __future__ import annotations

import enum
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pydantic import BaseModel, TypeAdapter

from o2ca2.compiler.emit_python import source_label
from o2ca2.interface import InterfaceSpec

__all__ = ["file_schema", "module_schemas", "operation_schemas"]

DRAFT = "https://json-schema.org/draft/2020-12/schema"


def module_schemas(module: Any) -> dict[str, Any]:
    """Schemas of the models, enums and type aliases a generated module exports, by name."""
    schemas: dict[str, Any] = {}
    for name in getattr(module, "__all__", []):
        value = getattr(module, name)
        if isinstance(value, type) and issubclass(value, BaseModel):
            schemas[name] = value.model_json_schema()
        elif _is_enum(value) or _is_alias(value):
            schemas[name] = TypeAdapter(value).json_schema()
    return schemas


def _is_enum(value: Any) -> bool:
    return isinstance(value, type) and issubclass(value, enum.Enum)


def _is_alias(value: Any) -> bool:
    """A typedef: an ``Annotated[...]`` alias or a generic alias such as ``list[float]``."""
    return not isinstance(value, (type, int, float, str, bool)) and (
        hasattr(value, "__metadata__") or hasattr(value, "__origin__")
    )


def operation_schemas(module: Any) -> dict[str, Any]:
    """Per interface (scoped name), per operation: the schemas of its request and reply."""
    interfaces: dict[str, Any] = {}
    for name in getattr(module, "__all__", []):
        spec = getattr(module, name)
        if isinstance(spec, InterfaceSpec):
            interfaces[spec.name] = {
                op_name: {
                    "request": op.args_model.model_json_schema(),
                    "reply": op.reply_model.model_json_schema(),
                    "oneway": op.oneway,
                }
                for op_name, op in spec.operations.items()
            }
    return interfaces


def file_schema(path: Path | str, include_dirs: Sequence[Path | str] = ()) -> dict[str, Any]:
    """The JSON Schema document of the IDL file at ``path``.

    ``$defs`` holds every type by Python name; ``operations`` holds, per interface and operation,
    the schema of the request payload (``in``/``inout`` arguments) and of the reply payload.
    """
    from o2ca2.compiler import Compiler, load

    idl = Compiler(include_dirs).parse(path)
    module = load(path, include_dirs)
    return {
        "$schema": DRAFT,
        "title": source_label(idl),
        "$defs": module_schemas(module),
        "operations": operation_schemas(module),
    }
