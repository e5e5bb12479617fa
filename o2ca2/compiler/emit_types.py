"""Python source for IDL data declarations: structs, unions, enums, typedefs, constants and
exceptions (one function per kind, each returning a block of source text)."""

from __future__ import annotations

from o2ca2.compiler import model as m
from o2ca2.compiler.codegen import (
    INDENT,
    LINE_LENGTH,
    class_line,
    docstring,
    field_line,
    py_name,
    split_subscript,
)
from o2ca2.compiler.constants import underlying
from o2ca2.compiler.pytypes import TypeMapper

__all__ = ["emit_const", "emit_enum", "emit_exception", "emit_struct", "emit_typedef", "emit_union"]


def _doc(decl: m.Decl, fallback: str) -> str:
    doc = decl.doc or fallback
    unit = decl.annotation("unit")
    if unit is not None and unit.values.get("value"):
        doc = f"{doc} [{unit.values['value']}]"
    return doc


def _fields(members: list[m.Member], types: TypeMapper) -> list[str]:
    lines: list[str] = []
    for member in members:
        annotation = types.member(member, member.type, member.dims)
        default = types.default(member, member.type, member.dims)
        name = py_name(member.name)
        lines.append(field_line(name, annotation, default, _alias(member.name)))
        doc = _doc(member, "")
        if doc:
            lines.append(docstring(doc, 1))
    return lines


def _alias(name: str) -> str | None:
    """The IDL name as the field's alias when the Python name differs from it."""
    if py_name(name) != name:
        return name
    return None


def emit_struct(struct: m.Struct, types: TypeMapper) -> str:
    """A pydantic model (a subclass of its base struct's model for IDL 4 inheritance)."""
    name = types.names.home_name(struct)
    base = types.expr(struct.base) if struct.base is not None else types.names.rt("IdlStruct")
    lines = [
        class_line(name, [base]),
        docstring(_doc(struct, f"IDL struct ``{struct.scoped_name}``."), 1),
    ]
    fields = _fields(struct.members, types)
    if fields:
        lines += ["", *fields]
    return "\n".join(lines)


def emit_exception(exc: m.ExceptionDef, types: TypeMapper) -> str:
    """The members model ``XFields`` and the ``IdlException`` subclass ``X``."""
    name = types.names.home_name(exc)
    model = f"{name}Fields"
    lines = [
        class_line(model, [types.names.rt("IdlStruct")]),
        docstring(f"Members of the IDL exception ``{exc.scoped_name}``.", 1),
    ]
    fields = _fields(exc.members, types)
    if fields:
        lines += ["", *fields]
    lines += [
        "",
        "",
        class_line(name, ["IdlException"]),
        docstring(_doc(exc, f"IDL exception ``{exc.scoped_name}``."), 1),
        "",
        f'{INDENT}idl_name = "{exc.scoped_name}"',
        f"{INDENT}fields_model = {model}",
    ]
    for member in exc.members:
        annotation = types.member(member, member.type, member.dims)
        lines.append(f"{INDENT}{py_name(member.name)}: {annotation}")
    return "\n".join(lines)


def emit_enum(enum: m.Enum, types: TypeMapper) -> str:
    """An ``enum.IntEnum`` whose values are the IDL ordinals (or ``@value``)."""
    name = types.names.home_name(enum)
    lines = [
        class_line(name, ["enum.IntEnum"]),
        docstring(_doc(enum, f"IDL enum ``{enum.scoped_name}``."), 1),
        "",
    ]
    for enumerator in enum.enumerators:
        lines.append(f"{INDENT}{py_name(enumerator.name)} = {enumerator.value}")
        if enumerator.doc:
            lines.append(docstring(enumerator.doc, 1))
    return "\n".join(lines)


def emit_typedef(typedef: m.Typedef, types: TypeMapper) -> str:
    """A module-level type alias (``@range`` on a typedef constrains it)."""
    name = types.names.home_name(typedef)
    alias = types.member(typedef, typedef.type, typedef.dims, evaluated=True).removesuffix(
        " | None"
    )
    lines = [split_subscript(f"{name} = ", alias, "", 0) or f"{name} = {alias}"]
    if len(f"{name} = {alias}") <= LINE_LENGTH:
        lines = [f"{name} = {alias}"]
    doc = _doc(typedef, "")
    if doc:
        lines.append(docstring(doc, 0))
    return "\n".join(lines)


def emit_const(const: m.Const, types: TypeMapper) -> str:
    """A module constant."""
    name = types.names.home_name(const)
    lines = [f"{name} = {types.value(const.value)}"]
    doc = _doc(const, "")
    if doc:
        lines.append(docstring(doc, 0))
    return "\n".join(lines)


def emit_union(union: m.Union_, types: TypeMapper) -> str:
    """A pydantic model with ``discriminator`` and one optional field per branch."""
    name = types.names.home_name(union)
    discriminator_type = types.expr(union.switch)
    labels: list[str] = []
    default_branch: str | None = None
    for case in union.cases:
        for label in case.labels:
            labels.append(f'{types.value(label)}: "{py_name(case.member.name)}"')
        if case.is_default:
            default_branch = py_name(case.member.name)
    first_value, first_branch = _first_selection(union, types)
    lines = [
        class_line(name, [types.names.rt("IdlUnion")]),
        docstring(_doc(union, f"IDL union ``{union.scoped_name}``."), 1),
        "",
        field_line("discriminator", discriminator_type, first_value, None),
    ]
    for case in union.cases:
        member = case.member
        annotation = types.expr(member.type, member.dims)
        default = "None"
        if member.name == first_branch:
            zero = types.default(_plain(member), member.type, member.dims)
            default = zero if zero is not None else "None"
        name = py_name(member.name)
        lines.append(field_line(name, f"{annotation} | None", default, _alias(member.name)))
        if member.doc:
            lines.append(docstring(member.doc, 1))
    types.names.typing.add("ClassVar")
    branch_names = ", ".join(f'"{py_name(c.member.name)}"' for c in union.cases)
    if len(union.cases) == 1:
        branch_names += ","
    head = f"{INDENT}_branches: ClassVar[dict[object, str]] = "
    if labels:
        branches = [head + "{", *(f"{INDENT * 2}{label}," for label in labels), f"{INDENT}}}"]
    else:
        branches = [head + "{}"]
    default_text = f'"{default_branch}"' if default_branch else "None"
    lines += [
        "",
        *branches,
        f"{INDENT}_default_branch: ClassVar[str | None] = {default_text}",
        f"{INDENT}_branch_names: ClassVar[tuple[str, ...]] = ({branch_names})",
    ]
    return "\n".join(lines)


def _plain(member: m.Member) -> m.Member:
    """``member`` without @optional (a union branch default is its zero value)."""
    return m.Member(name=member.name, pos=member.pos, type=member.type, dims=member.dims)


def _first_selection(union: m.Union_, types: TypeMapper) -> tuple[str, str | None]:
    """The default discriminator (source) and the branch it selects."""
    first = union.cases[0]
    if first.labels:
        return types.value(first.labels[0]), first.member.name
    used = {
        v.enumerator.name if isinstance(v, m.EnumValue) else v
        for c in union.cases
        for v in c.labels
    }
    switch = underlying(union.switch)
    if isinstance(switch, m.Enum):
        for enumerator in switch.enumerators:
            if enumerator.name not in used:
                return f"{types.names.ref(switch)}.{py_name(enumerator.name)}", first.member.name
        return f"{types.names.ref(switch)}.{py_name(switch.enumerators[0].name)}", None
    if isinstance(switch, m.BasicType) and switch.kind == "boolean":
        for candidate in (False, True):
            if candidate not in used:
                return repr(candidate), first.member.name
    if isinstance(switch, m.BasicType) and switch.kind in m.CHAR_KINDS:
        for code in range(32, 127):
            if chr(code) not in used:
                return repr(chr(code)).replace("'", '"'), first.member.name
    candidate = 0
    while candidate in used:
        candidate += 1
    return str(candidate), first.member.name
