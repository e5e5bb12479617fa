"""The annotations the compiler knows (OMG IDL 4.2 §8.3 standard ones, and O²CA²'s own).

Each known annotation lists the declarations it applies to. An unknown annotation, or a known one
in a place where it means nothing, produces a warning, not an error. The standard annotations
that do not change the Python mapping (``@id``, ``@extensibility``, ``@verbatim``, ...) are
accepted and ignored.
"""

from __future__ import annotations

from typing import Any

from o2ca2.compiler import model as m
from o2ca2.compiler.diagnostics import Diagnostics

__all__ = ["KNOWN", "annotation_value", "check_annotations"]

_DATA = (m.Member,)
_TYPES = (m.Struct, m.Union_, m.Enum, m.Typedef, m.ExceptionDef)
_ANYWHERE = (m.Decl,)

# name -> declarations it applies to (what it means is in docs/idl.md).
KNOWN: dict[str, tuple[type, ...]] = {
    # standard annotations that change the generated types
    "default": (*_DATA, m.Typedef),
    "range": (*_DATA, m.Typedef),
    "min": (*_DATA, m.Typedef),
    "max": (*_DATA, m.Typedef),
    "optional": _DATA,
    "key": _DATA,
    "unit": (*_DATA, m.Typedef, m.Parameter, m.Attribute, m.Const),
    "value": (m.Enumerator,),
    # standard annotations accepted and ignored
    "verbatim": _ANYWHERE,
    "id": _ANYWHERE,
    "autoid": _ANYWHERE,
    "hashid": _ANYWHERE,
    "extensibility": _ANYWHERE,
    "final": _ANYWHERE,
    "appendable": _ANYWHERE,
    "mutable": _ANYWHERE,
    "nested": _ANYWHERE,
    "topic": _ANYWHERE,
    "must_understand": _ANYWHERE,
    "external": _ANYWHERE,
    "bit_bound": _ANYWHERE,
    "default_literal": _ANYWHERE,
    "non_serialized": _ANYWHERE,
    "data_representation": _ANYWHERE,
    "service": _ANYWHERE,
    "oneway": _ANYWHERE,
    "ami": _ANYWHERE,
    "ignore_literal_names": _ANYWHERE,
    "position": _ANYWHERE,
    # O²CA²
    "period": (m.Interface,),
    "priority": (m.Interface,),
    "timeout": (m.Operation, m.Attribute, m.Interface),
    "published": (m.Attribute,),
    "allowed_when_disabled": (m.Operation,),
}


def check_annotations(decl: m.Decl, diagnostics: Diagnostics) -> None:
    """Warn about unknown or misplaced annotations on ``decl``."""
    for annotation in decl.annotations:
        places = KNOWN.get(annotation.name)
        if places is None:
            diagnostics.warn(annotation.pos, f"unknown annotation '@{annotation.name}' ignored")
        elif not isinstance(decl, places):
            kind = type(decl).__name__.rstrip("_").lower()
            diagnostics.warn(
                annotation.pos, f"annotation '@{annotation.name}' has no effect on a {kind}"
            )


def annotation_value(decl: m.Decl, name: str, key: str = "value", default: Any = None) -> Any:
    """The evaluated parameter ``key`` of annotation ``name`` on ``decl``, or ``default``."""
    annotation = decl.annotation(name)
    if annotation is None:
        return default
    return annotation.values.get(key, default)
