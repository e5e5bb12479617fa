"""JSON Schema of every type an IDL file declares (``o2ca2 idl schema``).

The document is ``{"$schema": ..., "title": <idl path>, "$defs": {<scoped name>: schema}}``;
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

__all__ = ["file_schema", "module_schemas"]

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


def file_schema(path: Path | str, include_dirs: Sequence[Path | str] = ()) -> dict[str, Any]:
    """The JSON Schema document of the IDL file at ``path``."""
    from o2ca2.compiler import Compiler, load

    idl = Compiler(include_dirs).parse(path)
    module = load(path, include_dirs)
    return {"$schema": DRAFT, "title": source_label(idl), "$defs": module_schemas(module)}
