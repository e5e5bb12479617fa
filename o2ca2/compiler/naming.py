"""Python names of IDL declarations, and the imports one generated module needs.

Rule (documented in ``docs/idl.md``): one IDL file becomes one Python module, so a declaration's
Python name is its IDL identifier. When two declarations of one file share an identifier (in
different IDL modules or interfaces), each of them is named by its scoped name joined with ``_``
(``sensors::Reading`` → ``sensors_Reading``); so is a declaration named like something the
generated code imports (``Tick``, ``Field``, ``Int32``, ...; see :data:`RESERVED`), with a
trailing ``_`` when it has no scope. A declaration of an included file is imported from
that file's module under its own Python name, or as ``<module>_<Name>`` when that name is already
taken in the importing module.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterator

from o2ca2.compiler import model as m
from o2ca2.compiler.codegen import py_name

__all__ = ["RESERVED", "RUNTIME_TYPES", "NameTable", "exported_decls", "python_names", "spec_name"]

# Declarations that become a Python name of their module.
_NAMED = (m.Struct, m.Union_, m.Enum, m.Typedef, m.Const, m.ExceptionDef, m.Interface)


def exported_decls(definitions: list[m.Decl]) -> Iterator[m.Decl]:
    """The named declarations of a file in source order (modules and interfaces entered)."""
    for decl in definitions:
        if isinstance(decl, m.Module):
            yield from exported_decls(decl.definitions)
        elif isinstance(decl, _NAMED) and not getattr(decl, "forward", False):
            if isinstance(decl, m.Interface):
                yield from exported_decls([d for d in decl.body if isinstance(d, _NAMED)])
            yield decl


# The named types generated modules import from ``o2ca2.generated_runtime``.
RUNTIME_TYPES = (
    "Len",
    "MaxLen",
    "Char",
    "WChar",
    "Octet",
    "Int8",
    "Int16",
    "Int32",
    "Int64",
    "UInt8",
    "UInt16",
    "UInt32",
    "UInt64",
)

# Names the generated code imports or defines itself; a declaration called so is scoped.
RESERVED = frozenset(
    {
        "Annotated",
        "ClassVar",
        "Field",
        "IdlException",
        "IdlStruct",
        "IdlUnion",
        "InterfaceSpec",
        "OperationSpec",
        "ParameterSpec",
        "Skeleton",
        "Stub",
        "Tick",
        *RUNTIME_TYPES,
        "enum",
        "abstractmethod",
        "annotations",
    }
)


def _home_names(definitions: list[m.Decl]) -> dict[int, str]:
    decls = list(exported_decls(definitions))
    counts = Counter(d.name for d in decls)
    names = {}
    for d in decls:
        name = py_name(d.name)
        if counts[d.name] > 1 or name in RESERVED:
            name = "_".join((*d.scope, d.name))
        names[id(d)] = name if name not in RESERVED else f"{name}_"
    return names


def spec_name(home_name: str) -> str:
    """``LowLevelController`` → ``LOW_LEVEL_CONTROLLER_INTERFACE`` (the InterfaceSpec constant)."""
    snake = re.sub(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])", "_", home_name)
    return snake.upper() + "_INTERFACE"


def python_names(decl: m.Decl, home: str) -> list[str]:
    """Every public Python name a declaration generates, ``home`` first."""
    if isinstance(decl, m.Interface):
        return [home, spec_name(home), f"{home}Skeleton", f"{home}Stub"]
    if isinstance(decl, m.ExceptionDef):
        return [home, f"{home}Fields"]
    return [home]


class NameTable:
    """Python names used by one generated module, with the imports they require."""

    def __init__(self, idl: m.IdlFile) -> None:
        self.idl = idl
        self._local = _home_names(idl.definitions)
        self._home_cache: dict[str, dict[int, str]] = {}
        self._files: dict[object, m.IdlFile] = {}
        self._collect_files(idl)
        self.taken: set[str] = set(RESERVED)
        for decl in exported_decls(idl.definitions):
            self.taken.update(python_names(decl, self._local[id(decl)]))
        self.imports: dict[tuple[str, str], str] = {}  # (module, name) -> local alias
        self.runtime: set[str] = set()  # names from o2ca2.generated_runtime
        self.typing: set[str] = set()  # typing / pydantic names (Annotated, ClassVar, Field)
        self.used: set[str] = set()  # o2ca2.interface names the module uses

    def _collect_files(self, idl: m.IdlFile) -> None:
        for included in idl.included_files:
            if included.path not in self._files:
                self._files[included.path] = included
                self._collect_files(included)

    def is_local(self, decl: m.Decl) -> bool:
        return id(decl) in self._local

    def home_name(self, decl: m.Decl) -> str:
        """The name of ``decl`` in the module of the file that declares it."""
        if id(decl) in self._local:
            return self._local[id(decl)]
        source = self._files[decl.source]
        names = self._home_cache.setdefault(source.module_name, _home_names(source.definitions))
        return names[id(decl)]

    def module_of(self, decl: m.Decl) -> str:
        """The dotted Python module that defines ``decl``."""
        if self.is_local(decl):
            return self.idl.module_name
        return self._files[decl.source].module_name

    def ref(self, decl: m.Decl, suffix: str = "") -> str:
        """The name to use for ``decl`` (plus ``suffix``, e.g. ``Skeleton``) in this module."""
        return self.derived(decl, self.home_name(decl) + suffix)

    def derived(self, decl: m.Decl, name: str) -> str:
        """The local name of ``name``, defined beside ``decl`` (imported when ``decl`` is)."""
        if self.is_local(decl):
            return name
        module = self.module_of(decl)
        key = (module, name)
        if key not in self.imports:
            alias = name
            if alias in self.taken:
                alias = module.replace(".", "_") + "_" + name
            self.imports[key] = alias
            self.taken.add(alias)
        return self.imports[key]

    def rt(self, name: str) -> str:
        """A name from :mod:`o2ca2.generated_runtime`, recorded for the imports."""
        self.runtime.add(name)
        return name
