"""IDL types → Python type expressions, zero values and literals (the Python mapping).

``sequence<octet>`` → ``bytes``; other sequences → ``list[T]`` (``MaxLen`` for bounds); arrays →
nested fixed-length lists (``Len``); integer kinds → the named ``int`` ranges of
:mod:`o2ca2.generated_runtime`; float / double / long double → ``float``; strings → ``str``
(``MaxLen``); boolean → ``bool``; enums → ``enum.IntEnum``; named types → their Python name.
"""

from __future__ import annotations

from typing import Any

from o2ca2.compiler import model as m
from o2ca2.compiler.annotations import annotation_value
from o2ca2.compiler.codegen import py_name, python_literal
from o2ca2.compiler.constants import underlying
from o2ca2.compiler.naming import NameTable

__all__ = ["TypeMapper"]

_INTEGER_NAMES = {
    "int8": "Int8",
    "uint8": "UInt8",
    "int16": "Int16",
    "uint16": "UInt16",
    "int32": "Int32",
    "uint32": "UInt32",
    "int64": "Int64",
    "uint64": "UInt64",
    "octet": "Octet",
}


class TypeMapper:
    """Writes type expressions and default values for one generated module."""

    def __init__(self, names: NameTable) -> None:
        self.names = names

    # -- type expressions --------------------------------------------------------------------
    def expr(
        self, type_: m.TypeNode | None, dims: list[int] | None = None, evaluated: bool = False
    ) -> str:
        """The Python type of ``type_`` (with array ``dims``, outermost first).

        ``evaluated``: the text is evaluated at import time (a typedef alias, a ParameterSpec),
        not a (lazy) annotation, so a type used before its definition is quoted.
        """
        text = self._base(type_, evaluated)
        for size in reversed(dims or []):
            text = self._annotated(f"list[{text}]", f"{self.names.rt('Len')}({size}, {size})")
        return text

    def _annotated(self, inner: str, *metadata: str) -> str:
        self.names.typing.add("Annotated")
        return f"Annotated[{inner}, {', '.join(metadata)}]"

    def _base(self, type_: m.TypeNode | None, evaluated: bool = False) -> str:
        if type_ is None:
            return "None"
        if isinstance(type_, m.BasicType):
            if type_.kind in _INTEGER_NAMES:
                return self.names.rt(_INTEGER_NAMES[type_.kind])
            if type_.kind in m.FLOAT_KINDS:
                return "float"
            if type_.kind == "boolean":
                return "bool"
            return self.names.rt("Char" if type_.kind == "char" else "WChar")
        if isinstance(type_, m.StringType):
            if type_.bound is None:
                return "str"
            return self._annotated("str", f"{self.names.rt('MaxLen')}({type_.bound})")
        if isinstance(type_, m.SequenceType):
            element = underlying(type_.element)
            if isinstance(element, m.BasicType) and element.kind == "octet":
                inner = "bytes"
            else:
                inner = f"list[{self._base(type_.element, evaluated)}]"
            if type_.bound is None:
                return inner
            return self._annotated(inner, f"{self.names.rt('MaxLen')}({type_.bound})")
        assert type_.target is not None
        name = self.names.ref(type_.target)
        # A type used before its definition is quoted: the alias is evaluated at import time.
        forward = type_.before_definition and self.names.is_local(type_.target)
        return f'"{name}"' if evaluated and forward else name

    def member(
        self, member: m.Decl, type_: m.TypeNode | None, dims: list[int], evaluated: bool = False
    ) -> str:
        """The annotation of a struct member: its type with ``@range`` and ``@optional``."""
        text = self.expr(type_, dims, evaluated)
        low = annotation_value(member, "range", "min", annotation_value(member, "min"))
        high = annotation_value(member, "range", "max", annotation_value(member, "max"))
        if low is not None or high is not None:
            self.names.typing.add("Field")
            limits = [f"ge={python_literal(low)}"] if low is not None else []
            limits += [f"le={python_literal(high)}"] if high is not None else []
            text = self._annotated(text, f"Field({', '.join(limits)})")
        if member.annotation("optional") is not None:
            text = f"{text} | None"
        return text

    # -- values ------------------------------------------------------------------------------
    def value(self, value: Any) -> str:
        """A constant value as Python source (enumerators as ``Enum.NAME``)."""
        if isinstance(value, m.EnumValue):
            return f"{self.names.ref(value.enum)}.{py_name(value.enumerator.name)}"
        return python_literal(value)

    def default(self, member: m.Decl, type_: m.TypeNode | None, dims: list[int]) -> str | None:
        """The default of a struct member: ``= x`` source, a ``Field(...)``, or None (required)."""
        if member.annotation("optional") is not None:
            return "None"
        if member.annotation("default") is not None and not dims:
            return self.value(annotation_value(member, "default"))
        zero = self.zero(type_, dims)
        if zero is None or _immutable(zero):
            return zero
        self.names.typing.add("Field")
        if zero == "list()":
            factory = "list"
        elif zero.endswith("()") and zero[:-2].isidentifier():
            factory = zero[:-2]
        else:
            factory = f"lambda: {zero}"
        return f"Field(default_factory={factory})"

    def zero(self, type_: m.TypeNode | None, dims: list[int] | None = None) -> str | None:
        """Source of the zero value of a type (None when it has none, e.g. some unions)."""
        inner = self._zero_base(type_)
        if inner is None:
            return None
        for i, size in enumerate(reversed(dims or [])):
            if i == 0 and _immutable(inner):
                inner = f"[{inner}] * {size}"
            else:
                inner = f"[{inner} for _ in range({size})]"
        return inner

    def _zero_base(self, type_: m.TypeNode | None) -> str | None:
        target = underlying(type_)
        if isinstance(target, m.BasicType):
            if target.kind in m.FLOAT_KINDS:
                return "0.0"
            if target.kind == "boolean":
                return "False"
            if target.kind in m.CHAR_KINDS:
                return '"\\x00"'
            return "0"
        if isinstance(target, m.StringType):
            return '""'
        if isinstance(target, m.SequenceType):
            element = underlying(target.element)
            octets = isinstance(element, m.BasicType) and element.kind == "octet"
            return 'b""' if octets else "list()"
        if isinstance(target, m.Typedef):  # a typedef of an array
            return self.zero(target.type, target.dims)
        if isinstance(target, m.Enum):
            first = min(target.enumerators, key=lambda e: e.value)
            return f"{self.names.ref(target)}.{py_name(first.name)}"
        if isinstance(target, (m.Struct, m.Union_)):
            return f"{self.names.ref(target)}()"
        return None


def _immutable(source: str) -> bool:
    """True when the zero value can be shared (not a list or a model instance)."""
    return "[" not in source and not source.endswith("()")
