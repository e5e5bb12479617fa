"""Python source for one IDL interface: argument / reply models, the ``InterfaceSpec`` constant,
the abstract ``XxxSkeleton`` and the typed ``XxxStub`` (shapes fixed by ``o2ca2/interface.py``)."""

from __future__ import annotations

from dataclasses import dataclass

from o2ca2.compiler import model as m
from o2ca2.compiler.annotations import annotation_value
from o2ca2.compiler.check import interface_items
from o2ca2.compiler.codegen import (
    INDENT,
    LINE_LENGTH,
    call,
    class_line,
    docstring,
    field_line,
    py_name,
    python_literal,
    signature,
    string_lines,
    tuple_text,
)
from o2ca2.compiler.naming import spec_name
from o2ca2.compiler.normalize import full_text, normalized, version_hash
from o2ca2.compiler.pytypes import TypeMapper

__all__ = ["emit_interface", "spec_name"]


@dataclass(frozen=True)
class _Entry:
    """One row of the operations table: an operation or an attribute accessor."""

    wire: str  # operation name on the wire
    method: str  # skeleton / stub method
    kind: str  # "operation", "getter", "setter"
    item: m.Operation | m.Attribute
    parameters: tuple[tuple[str, str, m.TypeNode | None], ...]  # (name, direction, type)
    result: m.TypeNode | None


def _entries(item: m.Operation | m.Attribute) -> list[_Entry]:
    if isinstance(item, m.Operation):
        params = tuple((py_name(p.name), p.direction, p.type) for p in item.parameters)
        return [_Entry(item.name, py_name(item.name), "operation", item, params, item.result)]
    entries = [_Entry(f"_get_{item.name}", py_name(item.name), "getter", item, (), item.type)]
    if not item.readonly:
        value = (("value", "in", item.type),)
        entries.append(_Entry(f"_set_{item.name}", f"set_{item.name}", "setter", item, value, None))
    return entries


class _InterfaceEmitter:
    def __init__(self, interface: m.Interface, types: TypeMapper) -> None:
        self.interface = interface
        self.types = types
        self.names = types.names
        self.home = self.names.home_name(interface)
        self.own = [
            e
            for item in interface.body
            if isinstance(item, m.Operation | m.Attribute)
            for e in _entries(item)
        ]

    def model_name(self, entry: _Entry, suffix: str) -> str:
        method = entry.wire.lstrip("_")
        return f"_{self.home}_{method}_{suffix}"

    # -- models ------------------------------------------------------------------------------
    def models(self) -> list[str]:
        blocks = []
        base = self.names.rt("IdlStruct")
        for entry in self.own:
            args = [(n, t) for n, d, t in entry.parameters if d != "out"]
            reply = [("result", entry.result)] if entry.result is not None else []
            reply += [(n, t) for n, d, t in entry.parameters if d != "in"]
            for suffix, fields, what in (("Args", args, "Arguments"), ("Reply", reply, "Reply")):
                lines = [
                    class_line(self.model_name(entry, suffix), [base]),
                    docstring(f"{what} of ``{self.interface.scoped_name}::{entry.wire}``.", 1),
                ]
                if fields:
                    lines.append("")
                    for name, type_ in fields:
                        alias = (
                            name[:-1]
                            if name.endswith("_") and name[:-1] != py_name(name[:-1])
                            else None
                        )
                        lines.append(field_line(name, self.types.expr(type_), None, alias))
                blocks.append("\n".join(lines))
        return blocks

    # -- spec ----------------------------------------------------------------------------------
    def _timeout(self, item: m.Operation | m.Attribute) -> float | None:
        own = annotation_value(item, "timeout")
        return own if own is not None else annotation_value(self.interface, "timeout")

    def _parameters(self, entry: _Entry) -> str:
        """The ``parameters=(...)`` argument, indented for its place in the table (3 levels)."""
        pad = INDENT * 3
        rows = [
            [f'"{name}"', f'"{direction}"', self.types.expr(type_, evaluated=True)]
            for name, direction, type_ in entry.parameters
        ]
        one_line = tuple_text([f"ParameterSpec({', '.join(row)})" for row in rows])
        if len(f"{pad}parameters={one_line},") <= LINE_LENGTH:
            return f"{pad}parameters={one_line},"
        body = "\n".join(call("ParameterSpec", row, 4, ",") for row in rows)
        return f"{pad}parameters=(\n{body}\n{pad}),"

    def _operation_spec(self, entry: _Entry) -> str:
        item = entry.item
        args = [
            f'name="{entry.wire}"',
            f'method="{entry.method}"',
            f'kind="{entry.kind}"',
            "PARAMETERS",
            f"args_model={self.model_name(entry, 'Args')}",
            f"reply_model={self.model_name(entry, 'Reply')}",
            f"has_result={entry.result is not None}",
        ]
        if isinstance(item, m.Operation) and item.raises:
            raised = [self.names.ref(r.target) for r in item.raises if r.target is not None]
            args.append(f"raises={tuple_text(raised)}")
        if isinstance(item, m.Operation) and item.oneway:
            args.append("oneway=True")
        timeout = self._timeout(item)
        if timeout is not None:
            args.append(f"timeout_s={python_literal(float(timeout))}")
        if entry.kind == "getter" or item.annotation("allowed_when_disabled") is not None:
            args.append("allowed_when_disabled=True")
        if item.doc:
            args.append(f"doc={python_literal(item.doc)}")
        rows = [
            self._parameters(entry) if arg == "PARAMETERS" else f"{INDENT * 3}{arg},"
            for arg in args
        ]
        return (
            f'{INDENT * 2}"{entry.wire}": OperationSpec(\n' + "\n".join(rows) + f"\n{INDENT * 2}),"
        )

    def _inherited(self, name: str) -> object:
        for current in [self.interface, *_ancestors(self.interface)]:
            value = annotation_value(current, name)
            if value is not None:
                return value
        return None

    def spec(self) -> str:
        interface = self.interface
        text = full_text(interface)
        idl_const = f"_{spec_name(self.home).removesuffix('_INTERFACE')}_IDL"
        lines = [f"{idl_const} = {string_lines(text, 0)}", ""]
        operations = [f"{INDENT * 2}**{self._base_spec(b)}.operations," for b in self._bases()]
        operations += [self._operation_spec(entry) for entry in self.own]
        args = [
            f'name="{interface.scoped_name}"',
            f"idl_text={idl_const}",
            f'version_hash="{version_hash(text)}"',
            "operations={\n" + "\n".join(operations) + f"\n{INDENT}}}"
            if operations
            else "operations={}",
        ]
        period = self._inherited("period")
        if period is not None:
            args.append(f"period_s={python_literal(float(period))}")
        priority = self._inherited("priority")
        if priority is not None:
            args.append(f"priority={priority}")
        published = [
            i.name
            for i in interface_items(interface)
            if isinstance(i, m.Attribute) and i.annotation("published")
        ]
        if published:
            args.append("published=" + tuple_text([f'"{p}"' for p in published]))
        bases = [b.scoped_name for b in self._bases()]
        if bases:
            args.append("bases=" + tuple_text([f'"{b}"' for b in bases]))
        exceptions = self._exceptions()
        if exceptions:
            rows = "".join(f'{INDENT * 2}"{scoped}": {ref},\n' for scoped, ref in exceptions)
            args.append("exceptions={\n" + rows + f"{INDENT}}}")
        if interface.doc:
            args.append(f"doc={python_literal(interface.doc)}")
        body = "".join(f"{INDENT}{arg},\n" for arg in args)
        lines.append(f"{spec_name(self.home)} = InterfaceSpec(\n{body})")
        return "\n".join(lines)

    def _bases(self) -> list[m.Interface]:
        return [b.target for b in self.interface.bases if isinstance(b.target, m.Interface)]

    def _base_spec(self, base: m.Interface) -> str:
        return self.names.derived(base, spec_name(self.names.home_name(base)))

    def _exceptions(self) -> list[tuple[str, str]]:
        found: dict[str, str] = {}
        for item in interface_items(self.interface):
            if isinstance(item, m.Operation):
                for raised in item.raises:
                    if raised.target is not None:
                        found[raised.target.scoped_name] = self.names.ref(raised.target)
        return sorted(found.items())

    # -- skeleton and stub ---------------------------------------------------------------------
    def _returns(self, entry: _Entry) -> str:
        values = [self.types.expr(entry.result)] if entry.result is not None else []
        values += [self.types.expr(t) for _, d, t in entry.parameters if d != "in"]
        if not values:
            return "None"
        return values[0] if len(values) == 1 else f"tuple[{', '.join(values)}]"

    def _doc(self, entry: _Entry) -> str:
        item = entry.item
        text = item.doc or f"IDL ``{normalized_item(item)}``."
        if isinstance(item, m.Operation) and item.raises:
            text += "\n\nRaises: " + ", ".join(r.text for r in item.raises) + "."
        if entry.kind == "setter":
            text = f"Set attribute ``{item.name}``. {text}"
        return text

    def _class(self, suffix: str, base: str, methods: list[str], extra_doc: str = "") -> str:
        bases = [self.names.ref(b, suffix) for b in self._bases()] or [base]
        doc = self.interface.doc or f"IDL interface ``{self.interface.scoped_name}``."
        lines = [
            class_line(f"{self.home}{suffix}", bases),
            docstring(doc + extra_doc, 1),
            "",
            f"{INDENT}interface = {spec_name(self.home)}",
        ]
        for method in methods:
            lines += ["", method]
        return "\n".join(lines)

    def skeleton(self) -> str:
        methods = []
        own_period = self.interface.annotation("period") is not None
        if own_period and not any(
            annotation_value(b, "period") for b in _ancestors(self.interface)
        ):
            methods.append(
                f"{INDENT}@abstractmethod\n"
                + signature("step", ["self", "tick: Tick"], "None", 1)
                + "\n"
                + docstring("One step of the periodic thread, every period (see ``tick``).", 2)
            )
        for entry in self.own:
            params = ["self"] + [
                f"{n}: {self.types.expr(t)}" for n, d, t in entry.parameters if d != "out"
            ]
            methods.append(
                f"{INDENT}@abstractmethod\n"
                + signature(entry.method, params, self._returns(entry), 1)
                + "\n"
                + docstring(self._doc(entry), 2)
            )
        period = self._inherited("period")
        extra = ""
        if period is not None:
            extra = f"\n\nPeriodic thread: default period {period} s"
            priority = self._inherited("priority")
            extra += f", priority {priority}." if priority is not None else "."
        return self._class("Skeleton", "Skeleton", methods, extra)

    def stub(self) -> str:
        methods = []
        for entry in self.own:
            inputs = [(n, t) for n, d, t in entry.parameters if d != "out"]
            params = ["self"] + [f"{n}: {self.types.expr(t)}" for n, t in inputs]
            params += ["*", "timeout: float | None = None"]
            methods.append(
                signature(entry.method, params, self._returns(entry), 1)
                + "\n"
                + docstring(self._doc(entry), 2)
                + "\n"
                + self._stub_body(entry, [n for n, _ in inputs])
            )
        return self._class("Stub", "Stub", methods)

    def _stub_body(self, entry: _Entry, inputs: list[str]) -> str:
        """``self._call["<op>"](arguments, timeout)`` and the reply unpacked (module doc of
        ``o2ca2/interface.py``): nothing, ``.result``, the single out, or a tuple."""
        pad = INDENT * 2
        lines = []
        arguments = "{" + ", ".join(f'"{n}": {n}' for n in inputs) + "}"
        longest = f'{pad}return self._call["{entry.wire}"]({arguments}, timeout).result'
        if len(longest) > LINE_LENGTH:  # the arguments go first, in a variable
            one_line = f"{pad}arguments = {arguments}"
            if len(one_line) > LINE_LENGTH:
                items = "".join(f'{pad}{INDENT}"{n}": {n},\n' for n in inputs)
                one_line = f"{pad}arguments = {{\n{items}{pad}}}"
            lines.append(one_line)
            arguments = "arguments"
        head = f'self._call["{entry.wire}"]'
        item = entry.item
        values = ["result"] if entry.result is not None else []
        values += [n for n, d, _ in entry.parameters if d != "in"]
        if (isinstance(item, m.Operation) and item.oneway) or not values:
            lines.append(call(head, [arguments, "timeout"], 2))
        elif len(values) == 1:
            lines.append(call(f"return {head}", [arguments, "timeout"], 2, f".{values[0]}"))
        else:
            lines.append(call(f"reply = {head}", [arguments, "timeout"], 2))
            lines.append(f"{pad}return " + ", ".join(f"reply.{v}" for v in values))
        return "\n".join(lines)


def _ancestors(interface: m.Interface) -> list[m.Interface]:
    found: list[m.Interface] = []
    for base in interface.bases:
        if isinstance(base.target, m.Interface) and base.target not in found:
            found.append(base.target)
            found += [a for a in _ancestors(base.target) if a not in found]
    return found


def normalized_item(item: m.Operation | m.Attribute) -> str:
    """An operation or attribute as one normalized IDL line."""
    fake = m.Interface(name="_", pos=item.pos, body=[item])
    return normalized(fake).splitlines()[1].strip()


def emit_interface(interface: m.Interface, types: TypeMapper) -> list[str]:
    """Blocks of source for ``interface``: models, spec, skeleton, stub."""
    emitter = _InterfaceEmitter(interface, types)
    return [*emitter.models(), emitter.spec(), emitter.skeleton(), emitter.stub()]
