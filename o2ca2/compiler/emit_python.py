"""Model → one Python module: header, imports, ``__all__`` and the declarations in IDL order.

The output is deterministic (no timestamps, no absolute paths, sorted imports) and already
formatted, so regenerating an unchanged IDL file gives byte-identical text.
"""

from __future__ import annotations

import re

from o2ca2.compiler import model as m
from o2ca2.compiler.codegen import docstring
from o2ca2.compiler.diagnostics import error_at
from o2ca2.compiler.emit_interfaces import emit_interface
from o2ca2.compiler.emit_types import (
    emit_const,
    emit_enum,
    emit_exception,
    emit_struct,
    emit_typedef,
    emit_union,
)
from o2ca2.compiler.naming import NameTable, exported_decls, python_names, spec_name
from o2ca2.compiler.pytypes import TypeMapper

__all__ = ["GENERATOR_VERSION", "emit_module", "source_label"]

GENERATOR_VERSION = "0.1"  # bump when the shape of generated code changes

_INTERFACE_NAMES = ("InterfaceSpec", "OperationSpec", "ParameterSpec", "Skeleton", "Stub", "Tick")

_EMITTERS = {
    m.Struct: emit_struct,
    m.Union_: emit_union,
    m.Enum: emit_enum,
    m.Typedef: emit_typedef,
    m.Const: emit_const,
    m.ExceptionDef: emit_exception,
}


def _claim(owners: dict[str, m.Decl], decl: m.Decl, names: list[str]) -> None:
    """Record the Python names ``decl`` generates; two declarations may not share one."""
    for name in names:
        other = owners.setdefault(name, decl)
        if other is not decl:
            raise error_at(
                decl.pos,
                f"'{decl.name}' generates the Python name '{name}', already used by"
                f" '{other.scoped_name}' ({other.pos})",
            )


def source_label(idl: m.IdlFile) -> str:
    """The IDL path shown in the header: from the package root (``idl/common/types.idl``)."""
    return idl.module_name.replace(".", "/") + ".idl"


def emit_module(idl: m.IdlFile) -> str:
    """The complete source of the module generated from the analyzed file ``idl``."""
    names = NameTable(idl)
    types = TypeMapper(names)
    blocks: list[str] = []
    exported: list[str] = []
    uses = {"interface": False, "exception": False, "enum": False, "abstract": False}
    owners: dict[str, m.Decl] = {}
    for decl in exported_decls(idl.definitions):
        home = names.home_name(decl)
        _claim(owners, decl, python_names(decl, home))
        if isinstance(decl, m.Interface):
            blocks += emit_interface(decl, types)
            exported += [spec_name(home), f"{home}Skeleton", f"{home}Stub"]
            uses["interface"] = True
            continue
        blocks.append(_EMITTERS[type(decl)](decl, types))  # type: ignore[operator]
        exported.append(home)
        if isinstance(decl, m.ExceptionDef):
            exported.append(f"{home}Fields")
            uses["exception"] = True
        uses["enum"] |= isinstance(decl, m.Enum)
    body = "\n\n\n".join(blocks)
    names.used = {word for word in _INTERFACE_NAMES if re.search(rf"\b{word}\b", body)}
    doc = idl.doc or f"Types and interfaces of ``{source_label(idl)}``."
    header = [
        f"# Generated from {source_label(idl)} by o2ca2 {GENERATOR_VERSION} — do not edit.",
        docstring(doc, 0),
        "",
        _imports(names, uses),
        "",
        _all(exported),
    ]
    return "\n".join(header) + "\n\n\n" + body + "\n"


def _name_key(name: str) -> tuple[int, str]:
    """isort's order-by-type: CONSTANTS, then Classes, then functions."""
    plain = name.split(" as ")[0]
    if plain.isupper() and len(plain) > 1:
        return (0, plain)
    return (1, plain) if plain[:1].isupper() else (2, plain)


def _from(module: str, imported: set[str]) -> str:
    """The ``from module import ...`` statements, as isort (ruff ``I``) writes them: aliased
    names each in their own statement, statements ordered by their first name."""
    plain = sorted((n for n in imported if " as " not in n), key=_name_key)
    groups = [[n] for n in imported if " as " in n] + ([plain] if plain else [])
    groups.sort(key=lambda group: _name_key(group[0]))
    return "\n".join(_statement(module, group) for group in groups)


def _statement(module: str, names: list[str]) -> str:
    line = f"from {module} import {', '.join(names)}"
    if len(line) <= 100:
        return line
    body = "".join(f"    {name},\n" for name in names)
    return f"from {module} import (\n{body})"


def _imports(names: NameTable, uses: dict[str, bool]) -> str:
    stdlib = ["from __future__ import annotations", ""]
    if uses["enum"]:
        stdlib.append("import enum")
    if uses["interface"]:
        stdlib.append("from abc import abstractmethod")
    typing = {n for n in names.typing if n in ("Annotated", "ClassVar")}
    if typing:
        stdlib.append(_from("typing", typing))
    third = [_from("pydantic", {"Field"})] if "Field" in names.typing else []
    first: dict[str, set[str]] = {}
    for (module, name), alias in names.imports.items():
        first.setdefault(module, set()).add(name if alias == name else f"{name} as {alias}")
    if uses["exception"]:
        first.setdefault("o2ca2.errors", set()).add("IdlException")
    if names.runtime:
        first.setdefault("o2ca2.generated_runtime", set()).update(names.runtime)
    if uses["interface"]:
        first.setdefault("o2ca2.interface", set()).update(names.used)
    sections = ["\n".join(stdlib)]
    if third:
        sections.append("\n".join(third))
    if first:
        sections.append("\n".join(_from(module, first[module]) for module in sorted(first)))
    return "\n\n".join(sections)


def _all(exported: list[str]) -> str:
    if not exported:
        return "__all__: list[str] = []"
    body = "".join(f'    "{name}",\n' for name in sorted(exported, key=_name_key))
    return f"__all__ = [\n{body}]"
