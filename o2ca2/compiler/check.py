"""Semantic checks on an analyzed model (each raises a located :class:`~o2ca2.errors.IdlError`).

Checked here: duplicate members / branches / parameters, duplicate operations and attributes
(inherited ones included), ``oneway`` rules, enumerator value clashes, union label clashes and
repeated ``default``, recursive structs by value, annotation values (``@range``, ``@period``,
``@priority``, ``@timeout``), and names the Python mapping cannot use.
"""

from __future__ import annotations

import keyword
from collections.abc import Iterable

from o2ca2.compiler import model as m
from o2ca2.compiler.annotations import annotation_value
from o2ca2.compiler.constants import describe_value, underlying
from o2ca2.compiler.diagnostics import Diagnostics
from o2ca2.compiler.naming import RUNTIME_TYPES

__all__ = ["check_file", "interface_items"]

# Names a generated member, parameter or method cannot take.
_RESERVED_PARAMETERS = {"self", "timeout"}
_RESERVED_METHODS = {"step", "interface", "object_name"}
# Member names that would shadow, inside the model class, a name its annotations use.
_SHADOWING = {
    "bool",
    "int",
    "float",
    "str",
    "bytes",
    "list",
    "tuple",
    "dict",
    "object",
    "enum",
    "Annotated",
    "ClassVar",
    "Field",
    *RUNTIME_TYPES,
}


def check_file(idl: m.IdlFile, diagnostics: Diagnostics) -> None:
    """Run every check on the declarations of ``idl`` (not of its includes)."""
    _Checker(diagnostics).declarations(idl.definitions)


def interface_items(interface: m.Interface) -> list[m.Operation | m.Attribute]:
    """Operations and attributes of ``interface`` and its bases (bases first, each once)."""
    items: list[m.Operation | m.Attribute] = []
    seen: set[int] = set()

    def visit(current: m.Interface) -> None:
        if id(current) in seen:
            return
        seen.add(id(current))
        for base in current.bases:
            if isinstance(base.target, m.Interface):
                visit(base.target)
        items.extend(d for d in current.body if isinstance(d, (m.Operation, m.Attribute)))

    visit(interface)
    return items


class _Checker:
    def __init__(self, diagnostics: Diagnostics) -> None:
        self.diag = diagnostics

    def declarations(self, decls: Iterable[m.Decl]) -> None:
        for decl in decls:
            self._python_name(decl)
            if isinstance(decl, m.Module):
                self.declarations(decl.definitions)
            elif isinstance(decl, m.Struct) and not decl.forward:
                self._members(decl, _all_members(decl))
                self._recursion(decl)
            elif isinstance(decl, m.ExceptionDef):
                self._members(decl, decl.members)
            elif isinstance(decl, m.Union_) and not decl.forward:
                self._members(decl, [case.member for case in decl.cases])
                self._labels(decl)
                self._recursion(decl)
            elif isinstance(decl, m.Enum):
                self._enum(decl)
            elif isinstance(decl, m.Typedef):
                self._range(decl)
            elif isinstance(decl, m.Interface) and not decl.forward:
                self._interface(decl)
                self.declarations(
                    d for d in decl.body if not isinstance(d, m.Operation | m.Attribute)
                )

    def _python_name(self, decl: m.Decl) -> None:
        """Python keywords are mapped to ``name_``; a declared ``name_`` would then clash."""
        if keyword.iskeyword(decl.name.removesuffix("_")) and decl.name.endswith("_"):
            raise self.diag.error(
                decl.pos,
                f"'{decl.name}' is reserved: the Python mapping names '{decl.name[:-1]}' so",
            )

    def _members(self, owner: m.Decl, members: list[m.Member]) -> None:
        seen: dict[str, m.Member] = {}
        kind = "branch" if isinstance(owner, m.Union_) else "member"
        for member in members:
            self._python_name(member)
            if member.name in seen:
                raise self.diag.error(
                    member.pos,
                    f"duplicate {kind} '{member.name}' in '{owner.name}'"
                    f" (first at {seen[member.name].pos})",
                )
            if (
                member.name.startswith("model_")
                or member.name in _SHADOWING
                or (isinstance(owner, m.Union_) and member.name == "discriminator")
            ):
                raise self.diag.error(
                    member.pos, f"member name '{member.name}' is reserved by the Python mapping"
                )
            seen[member.name] = member
            self._range(member)
            named = member.type
            if (
                isinstance(named, m.NamedType)
                and named.before_definition
                and isinstance(named.target, m.Struct | m.Union_)
                and member.annotation("optional") is None
            ):
                raise self.diag.error(
                    named.pos,
                    f"'{named.text}' is used by value before its definition"
                    " (only a sequence or an @optional member may refer to it)",
                )

    def _range(self, decl: m.Decl) -> None:
        low = annotation_value(decl, "range", "min", annotation_value(decl, "min"))
        high = annotation_value(decl, "range", "max", annotation_value(decl, "max"))
        for value in (low, high):
            if value is not None and (
                isinstance(value, bool) or not isinstance(value, int | float)
            ):
                raise self.diag.error(decl.pos, f"@range of '{decl.name}' needs numbers")
        where = decl.annotation("range") or decl.annotation("min") or decl.annotation("max")
        if where is None:
            return
        if low is not None and high is not None and low > high:
            raise self.diag.error(where.pos, f"@range of '{decl.name}': min {low} > max {high}")
        type_ = underlying(getattr(decl, "type", None))
        numeric = isinstance(type_, m.BasicType) and (
            type_.kind in m.INTEGER_RANGES or type_.kind in m.FLOAT_KINDS
        )
        if not numeric or getattr(decl, "dims", None):
            raise self.diag.error(where.pos, f"@range of '{decl.name}' applies to numbers only")

    def _labels(self, union: m.Union_) -> None:
        seen: dict[object, m.Case] = {}
        default: m.Case | None = None
        for case in union.cases:
            if case.is_default:
                if default is not None:
                    raise self.diag.error(
                        case.member.pos, f"union '{union.name}' has more than one default case"
                    )
                default = case
            for label in case.labels:
                key = (label.enumerator.name,) if isinstance(label, m.EnumValue) else label
                if key in seen:
                    raise self.diag.error(
                        case.member.pos,
                        f"case label {describe_value(label)} of union '{union.name}' is used twice"
                        f" (branches '{seen[key].member.name}' and '{case.member.name}')",
                    )
                seen[key] = case

    def _enum(self, enum: m.Enum) -> None:
        seen: dict[int, m.Enumerator] = {}
        for enumerator in enum.enumerators:
            self._python_name(enumerator)
            if enumerator.value in seen:
                raise self.diag.error(
                    enumerator.pos,
                    f"enumerator '{enumerator.name}' value {enumerator.value} clashes with"
                    f" '{seen[enumerator.value].name}' in enum '{enum.name}'",
                )
            seen[enumerator.value] = enumerator

    def _recursion(self, decl: m.Struct | m.Union_) -> None:
        def visit(current: m.Decl, path: list[str]) -> None:
            members: list[m.Member] = (
                _all_members(current)
                if isinstance(current, m.Struct)
                else [c.member for c in current.cases]
                if isinstance(current, m.Union_)
                else []
            )
            for member in members:
                if member.annotation("optional") is not None:
                    continue
                target = _by_value(member.type)
                if target is decl:
                    chain = ".".join([*path, member.name])
                    raise self.diag.error(
                        decl.pos, f"'{decl.name}' contains itself by value ({chain})"
                    )
                if target is not None and len(path) < 50:
                    visit(target, [*path, member.name])

        visit(decl, [decl.name])

    def _interface(self, interface: m.Interface) -> None:
        self._positive(interface, "period")
        self._positive(interface, "timeout")
        priority = annotation_value(interface, "priority")
        if interface.annotation("priority") is not None and (
            isinstance(priority, bool) or not isinstance(priority, int)
        ):
            raise self.diag.error(interface.pos, "@priority needs an integer level")
        methods: dict[str, m.Decl] = {}
        for item in interface_items(interface):
            self._python_name(item)
            names = [item.name]
            if isinstance(item, m.Attribute) and not item.readonly:
                names.append(f"set_{item.name}")
            for name in names:
                if name in methods:
                    what = "attribute" if isinstance(item, m.Attribute) else "operation"
                    raise self.diag.error(
                        item.pos,
                        f"duplicate {what} '{name}' in interface '{interface.name}'"
                        f" (first at {methods[name].pos})",
                    )
                if name in _RESERVED_METHODS or name.startswith("_"):
                    raise self.diag.error(item.pos, f"'{name}' is reserved by the Python mapping")
                methods[name] = item
            if isinstance(item, m.Operation) and item in interface.body:
                self._operation(item)
            elif item in interface.body:
                self._positive(item, "timeout")

    def _operation(self, op: m.Operation) -> None:
        self._positive(op, "timeout")
        if op.oneway:
            if op.result is not None:
                raise self.diag.error(op.pos, f"oneway operation '{op.name}' must return void")
            if op.raises:
                raise self.diag.error(
                    op.raises[0].pos, f"oneway operation '{op.name}' cannot raise exceptions"
                )
            for parameter in op.parameters:
                if parameter.direction != "in":
                    raise self.diag.error(
                        parameter.pos,
                        f"oneway operation '{op.name}' can only have 'in' parameters"
                        f" ('{parameter.name}' is {parameter.direction})",
                    )
        seen: set[str] = set()
        for parameter in op.parameters:
            self._python_name(parameter)
            if parameter.name in seen:
                raise self.diag.error(
                    parameter.pos, f"duplicate parameter '{parameter.name}' in '{op.name}'"
                )
            if parameter.name in _RESERVED_PARAMETERS or parameter.name == "result":
                raise self.diag.error(
                    parameter.pos,
                    f"parameter name '{parameter.name}' is reserved by the Python mapping",
                )
            seen.add(parameter.name)

    def _positive(self, decl: m.Decl, name: str) -> None:
        if decl.annotation(name) is None:
            return
        value = annotation_value(decl, name)
        if isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
            raise self.diag.error(
                decl.annotation(name).pos,  # type: ignore[union-attr]
                f"@{name} needs a positive number of seconds, got {describe_value(value)}",
            )


def _all_members(struct: m.Struct) -> list[m.Member]:
    """Members of ``struct``, inherited ones first."""
    base = underlying(struct.base) if struct.base is not None else None
    inherited = _all_members(base) if isinstance(base, m.Struct) and base is not struct else []
    return [*inherited, *struct.members]


def _by_value(type_: m.TypeNode | None) -> m.Decl | None:
    """The struct or union a member holds by value (through typedefs and arrays), if any."""
    target = underlying(type_)
    while isinstance(target, m.Typedef):
        target = underlying(target.type)
    if isinstance(target, m.Struct):
        return getattr(target, "definition", None) or target
    if isinstance(target, m.Union_):
        return getattr(target, "definition", None) or target
    return None
