"""Normalized IDL text of declarations, and the interface version hash computed from it.

The normalized text is rebuilt from the model, so whitespace, comments, include layout, type
spellings (``long`` / ``int32``) and constant expressions (``2*N`` / ``6``) do not change it; any
change to a type, a member, a bound, an annotation that changes a type, or a signature does.
The version hash of an interface is the first 16 hex digits of the SHA-256 of its text followed
by the texts of every declaration it uses, transitively, sorted by scoped name.
"""

from __future__ import annotations

import hashlib

from o2ca2.compiler import model as m
from o2ca2.compiler.check import interface_items
from o2ca2.compiler.constants import describe_value

__all__ = ["dependencies", "interface_text", "normalized", "version_hash"]

_IGNORED = {"verbatim"}  # annotations that never change meaning


def type_text(type_: m.TypeNode | None) -> str:
    """A type in normalized form (scoped names are fully qualified)."""
    if type_ is None:
        return "void"
    if isinstance(type_, m.BasicType):
        return type_.kind
    if isinstance(type_, m.StringType):
        name = "wstring" if type_.wide else "string"
        return f"{name}<{type_.bound}>" if type_.bound is not None else name
    if isinstance(type_, m.SequenceType):
        bound = f", {type_.bound}" if type_.bound is not None else ""
        return f"sequence<{type_text(type_.element)}{bound}>"
    assert type_.target is not None
    return type_.target.scoped_name


def _annotations(decl: m.Decl) -> str:
    parts = []
    for annotation in sorted(decl.annotations, key=lambda a: a.name):
        if annotation.name in _IGNORED:
            continue
        values = ", ".join(
            f"{key}={describe_value(annotation.values.get(key))}"
            for key in sorted(annotation.params)
        )
        parts.append(f"@{annotation.name}({values}) " if values else f"@{annotation.name} ")
    return "".join(parts)


def _member(member: m.Member) -> str:
    dims = "".join(f"[{d}]" for d in member.dims)
    return f"  {_annotations(member)}{type_text(member.type)} {member.name}{dims};"


def normalized(decl: m.Decl) -> str:
    """The normalized IDL text of one declaration."""
    head = _annotations(decl)
    name = decl.scoped_name
    if isinstance(decl, m.Struct):
        base = f" : {type_text(decl.base)}" if decl.base is not None else ""
        body = "\n".join(_member(x) for x in decl.members)
        return f"{head}struct {name}{base} {{\n{body}\n}};"
    if isinstance(decl, m.ExceptionDef):
        body = "\n".join(_member(x) for x in decl.members)
        return f"{head}exception {name} {{\n{body}\n}};"
    if isinstance(decl, m.Union_):
        cases = []
        for case in decl.cases:
            labels = [f"case {describe_value(v)}:" for v in case.labels]
            labels += ["default:"] if case.is_default else []
            cases.append(f"  {' '.join(labels)}\n  {_member(case.member)}")
        return (
            f"{head}union {name} switch ({type_text(decl.switch)}) {{\n" + "\n".join(cases) + "\n};"
        )
    if isinstance(decl, m.Enum):
        items = ", ".join(f"{e.name}={e.value}" for e in decl.enumerators)
        return f"{head}enum {name} {{ {items} }};"
    if isinstance(decl, m.Typedef):
        dims = "".join(f"[{d}]" for d in decl.dims)
        return f"{head}typedef {type_text(decl.type)} {name}{dims};"
    if isinstance(decl, m.Const):
        return f"{head}const {type_text(decl.type)} {name} = {describe_value(decl.value)};"
    if isinstance(decl, m.Interface):
        return interface_text(decl)
    raise TypeError(f"no normalized form for {type(decl).__name__}")  # pragma: no cover


def _operation(op: m.Operation | m.Attribute) -> str:
    if isinstance(op, m.Attribute):
        readonly = "readonly " if op.readonly else ""
        return f"  {_annotations(op)}{readonly}attribute {type_text(op.type)} {op.name};"
    params = ", ".join(
        f"{_annotations(p)}{p.direction} {type_text(p.type)} {p.name}" for p in op.parameters
    )
    raises = f" raises ({', '.join(type_text(r) for r in op.raises)})" if op.raises else ""
    oneway = "oneway " if op.oneway else ""
    return f"  {_annotations(op)}{oneway}{type_text(op.result)} {op.name}({params}){raises};"


def interface_text(interface: m.Interface) -> str:
    """Normalized text of an interface with its inherited operations flattened in."""
    bases = [b.target.scoped_name for b in interface.bases if b.target is not None]
    inherit = f" : {', '.join(bases)}" if bases else ""
    body = "\n".join(_operation(item) for item in interface_items(interface))
    return f"{_annotations(interface)}interface {interface.scoped_name}{inherit} {{\n{body}\n}};"


def dependencies(decl: m.Decl) -> list[m.Decl]:
    """Every declaration ``decl`` uses, transitively (without ``decl``), sorted by scoped name."""
    found: dict[str, m.Decl] = {}

    def visit_type(type_: m.TypeNode | None) -> None:
        if isinstance(type_, m.SequenceType):
            visit_type(type_.element)
        elif isinstance(type_, m.NamedType) and type_.target is not None:
            visit(type_.target)

    def visit(current: m.Decl) -> None:
        key = current.scoped_name
        if key in found or current is decl:
            return
        found[key] = current
        uses(current)

    def uses(current: m.Decl) -> None:
        if isinstance(current, (m.Struct, m.ExceptionDef)):
            if isinstance(current, m.Struct) and current.base is not None:
                visit_type(current.base)
            for member in current.members:
                visit_type(member.type)
        elif isinstance(current, m.Union_):
            visit_type(current.switch)
            for case in current.cases:
                visit_type(case.member.type)
        elif isinstance(current, m.Typedef):
            visit_type(current.type)
        elif isinstance(current, m.Interface):
            for base in current.bases:
                visit_type(base)
            for item in interface_items(current):
                if isinstance(item, m.Attribute):
                    visit_type(item.type)
                    continue
                visit_type(item.result)
                for parameter in item.parameters:
                    visit_type(parameter.type)
                for raised in item.raises:
                    visit_type(raised)

    uses(decl)
    found.pop(decl.scoped_name, None)
    return [found[key] for key in sorted(found)]


def full_text(decl: m.Decl) -> str:
    """Normalized text of ``decl`` followed by that of everything it uses."""
    return "\n".join([normalized(decl), *(normalized(d) for d in dependencies(decl))]) + "\n"


def version_hash(text: str) -> str:
    """First 16 hex digits of the SHA-256 of a normalized text."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
