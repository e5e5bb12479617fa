"""The IDL model: what a parsed IDL file contains, as plain dataclasses.

``build.py`` creates these nodes from the Lark tree with names and constant expressions still
unresolved; ``analyze.py`` fills in the resolved fields (``NamedType.target``, evaluated bounds,
array sizes, constant values, enumerator values, scopes). Every node keeps its source position so
that later passes can report ``path:line:col`` errors.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

__all__ = [
    "INTEGER_RANGES",
    "Annotation",
    "Attribute",
    "BasicType",
    "Case",
    "Const",
    "Decl",
    "Enum",
    "EnumValue",
    "Enumerator",
    "ExceptionDef",
    "Expr",
    "IdlFile",
    "Include",
    "Interface",
    "Member",
    "Module",
    "NamedType",
    "Operation",
    "Parameter",
    "Position",
    "SequenceType",
    "StringType",
    "Struct",
    "TypeNode",
    "Typedef",
    "Union_",
]

# Inclusive value range of every integer kind (IDL 4.2 §7.4.1.4.4.2, §7.4.13.4.4).
INTEGER_RANGES: dict[str, tuple[int, int]] = {
    "int8": (-(2**7), 2**7 - 1),
    "uint8": (0, 2**8 - 1),
    "int16": (-(2**15), 2**15 - 1),
    "uint16": (0, 2**16 - 1),
    "int32": (-(2**31), 2**31 - 1),
    "uint32": (0, 2**32 - 1),
    "int64": (-(2**63), 2**63 - 1),
    "uint64": (0, 2**64 - 1),
    "octet": (0, 2**8 - 1),
}
FLOAT_KINDS = ("float", "double", "long double")
CHAR_KINDS = ("char", "wchar")


@dataclass(frozen=True)
class Position:
    """A place in an IDL source file (line and column start at 1)."""

    path: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}"


@dataclass(eq=False)
class Expr:
    """A constant expression: ``op`` is a literal kind, ``name`` or an operator name."""

    op: str  # "int", "float", "string", "char", "bool", "name", "add", "neg", ...
    pos: Position
    value: Any = None  # literal value, or the scoped name (tuple[str, ...], absolute flag)
    operands: tuple[Expr, ...] = ()


@dataclass(eq=False)
class Annotation:
    """One applied annotation: ``@name`` or ``@name(expr)`` (key "value") or ``@name(k=expr)``."""

    name: str
    pos: Position
    params: dict[str, Expr] = field(default_factory=dict)
    values: dict[str, Any] = field(default_factory=dict)  # evaluated by analyze


# --- types ------------------------------------------------------------------------------------


@dataclass(eq=False)
class BasicType:
    """A basic type; ``kind`` is canonical: int8..uint64, octet, float, double, long double,
    char, wchar, boolean."""

    kind: str
    pos: Position


@dataclass(eq=False)
class StringType:
    """``string``/``wstring``, optionally bounded to ``bound`` characters."""

    wide: bool
    pos: Position
    bound_expr: Expr | None = None
    bound: int | None = None


@dataclass(eq=False)
class SequenceType:
    """``sequence<T>`` or ``sequence<T, N>``."""

    element: TypeNode
    pos: Position
    bound_expr: Expr | None = None
    bound: int | None = None


@dataclass(eq=False)
class NamedType:
    """A reference by name to a declared type (struct, union, enum, typedef, interface)."""

    name: tuple[str, ...]
    absolute: bool
    pos: Position
    target: Decl | None = None
    before_definition: bool = False  # names a forward-declared type before its definition

    @property
    def text(self) -> str:
        return ("::" if self.absolute else "") + "::".join(self.name)


TypeNode = Union[BasicType, StringType, SequenceType, NamedType]  # noqa: UP007


# --- declarations -----------------------------------------------------------------------------


@dataclass(eq=False)
class Decl:
    """Base of every named declaration."""

    name: str
    pos: Position
    annotations: list[Annotation] = field(default_factory=list)
    doc: str = ""
    scope: tuple[str, ...] = ()  # enclosing modules / interfaces, filled by analyze
    source: Path | None = None  # the IDL file that declares it, filled by analyze

    @property
    def scoped_name(self) -> str:
        """Fully scoped IDL name, e.g. ``common::Pose``."""
        return "::".join((*self.scope, self.name))

    def annotation(self, name: str) -> Annotation | None:
        """The applied annotation called ``name``, if any."""
        return next((a for a in self.annotations if a.name == name), None)


@dataclass(eq=False)
class Member(Decl):
    """A struct / exception member or a union branch (one declarator)."""

    type: TypeNode | None = None
    dim_exprs: list[Expr] = field(default_factory=list)
    dims: list[int] = field(default_factory=list)


@dataclass(eq=False)
class Module(Decl):
    """``module name { ... }``."""

    definitions: list[Decl] = field(default_factory=list)


@dataclass(eq=False)
class Struct(Decl):
    """``struct``; ``base`` for IDL 4 inheritance; ``forward`` for ``struct X;``."""

    base: NamedType | None = None
    members: list[Member] = field(default_factory=list)
    forward: bool = False


@dataclass(eq=False)
class Case:
    """One union case: its labels (``None`` is ``default``) and its branch."""

    label_exprs: list[Expr | None]
    member: Member
    labels: list[Any] = field(default_factory=list)  # evaluated, without the default
    is_default: bool = False


@dataclass(eq=False)
class Union_(Decl):
    """Discriminated ``union``."""

    switch: TypeNode | None = None
    cases: list[Case] = field(default_factory=list)
    forward: bool = False


@dataclass(eq=False)
class Enumerator(Decl):
    """One enumerator; ``value`` is its ordinal (or ``@value``)."""

    value: int = 0
    enum: Enum | None = None


@dataclass(eq=False)
class Enum(Decl):
    """``enum``."""

    enumerators: list[Enumerator] = field(default_factory=list)


@dataclass(frozen=True)
class EnumValue:
    """The value of a constant expression naming an enumerator."""

    enum: Enum
    enumerator: Enumerator


@dataclass(eq=False)
class Typedef(Decl):
    """``typedef T name[dims]`` (one per declarator)."""

    type: TypeNode | None = None
    dim_exprs: list[Expr] = field(default_factory=list)
    dims: list[int] = field(default_factory=list)


@dataclass(eq=False)
class Const(Decl):
    """``const T name = expr``; ``value`` is evaluated by analyze."""

    type: TypeNode | None = None
    expr: Expr | None = None
    value: Any = None


@dataclass(eq=False)
class ExceptionDef(Decl):
    """``exception name { members }``."""

    members: list[Member] = field(default_factory=list)


@dataclass(eq=False)
class Parameter(Decl):
    """An operation parameter."""

    direction: str = "in"  # "in", "out", "inout"
    type: TypeNode | None = None


@dataclass(eq=False)
class Operation(Decl):
    """An interface operation; ``result`` is ``None`` for ``void``."""

    result: TypeNode | None = None
    parameters: list[Parameter] = field(default_factory=list)
    raises: list[NamedType] = field(default_factory=list)
    oneway: bool = False


@dataclass(eq=False)
class Attribute(Decl):
    """An interface attribute (one declarator)."""

    type: TypeNode | None = None
    readonly: bool = False


@dataclass(eq=False)
class Interface(Decl):
    """``interface``: operations, attributes and nested declarations, in source order."""

    bases: list[NamedType] = field(default_factory=list)
    body: list[Decl] = field(default_factory=list)
    forward: bool = False

    @property
    def operations(self) -> list[Operation]:
        return [d for d in self.body if isinstance(d, Operation)]

    @property
    def attributes(self) -> list[Attribute]:
        return [d for d in self.body if isinstance(d, Attribute)]


@dataclass(frozen=True)
class Include:
    """One ``#include "name"`` line of a file."""

    name: str
    pos: Position
    source_line: str


@dataclass(eq=False)
class IdlFile:
    """One parsed IDL file: its top-level definitions and includes."""

    path: Path
    display_path: str  # the path shown in messages and headers (relative when possible)
    definitions: list[Decl]
    includes: list[Include]
    lines: list[str]
    included_files: list[IdlFile] = field(default_factory=list)  # resolved by the parser
    module_name: str = ""  # dotted Python module this file generates
    doc: str = ""  # the comment block at the top of the file
