"""The o2ca2 IDL compiler: IDL files → readable, typed Python modules (``docs/idl.md``).

Pipeline: ``grammar.lark`` → ``parser`` (preprocessing, includes, syntax errors) → ``build``
(tree → ``model``) → ``analyze`` (names, constants) → ``check`` (semantic checks) →
``emit_python`` (source text). Every error is an :class:`~o2ca2.errors.IdlError` with
``path:line:col``, the line and a caret.
"""

from __future__ import annotations

import importlib
import importlib.util
import linecache
import sys
import types
from collections.abc import Iterable, Sequence
from pathlib import Path

from o2ca2.compiler.analyze import Analyzer, closure
from o2ca2.compiler.check import check_file
from o2ca2.compiler.diagnostics import Diagnostics
from o2ca2.compiler.emit_python import GENERATOR_VERSION, emit_module
from o2ca2.compiler.model import IdlFile, Position
from o2ca2.compiler.parser import Loader
from o2ca2.errors import IdlError

__all__ = [
    "GENERATOR_VERSION",
    "Compiler",
    "compile_file",
    "compile_tree",
    "ensure_package",
    "generate_source",
    "load",
    "output_path",
    "parse_file",
]


class Compiler:
    """One compilation session: files are read, analyzed and checked once each."""

    def __init__(self, include_dirs: Sequence[Path | str] = ()) -> None:
        self.diagnostics = Diagnostics()
        self.loader = Loader([Path(d) for d in include_dirs], self.diagnostics)
        self.analyzer = Analyzer(self.diagnostics)
        self._checked: set[int] = set()

    def parse(self, path: Path | str) -> IdlFile:
        """The analyzed and checked model of ``path`` (and of its includes)."""
        idl = self.loader.load(Path(path))
        self.analyzer.analyze(idl)
        for each in closure(idl):
            if id(each) not in self._checked:
                check_file(each, self.diagnostics)
                self._checked.add(id(each))
        return idl

    def source(self, path: Path | str) -> str:
        """The generated Python source for ``path``."""
        idl = self.parse(path)
        try:
            return emit_module(idl)
        except IdlError as exc:  # raised without the source line: add it
            if exc.source_line:
                raise
            position = Position(exc.path, exc.line, exc.column)
            raise self.diagnostics.error(position, exc.message) from None


def parse_file(path: Path | str, include_dirs: Sequence[Path | str] = ()) -> IdlFile:
    """Parse, analyze and check one IDL file; raises :class:`~o2ca2.errors.IdlError`."""
    return Compiler(include_dirs).parse(path)


def generate_source(path: Path | str, include_dirs: Sequence[Path | str] = ()) -> str:
    """The Python module generated from ``path``, as text (nothing is written)."""
    return Compiler(include_dirs).source(path)


def output_path(path: Path | str, out_dir: Path | str | None = None) -> Path:
    """Where the module of ``path`` goes: beside it, or in ``out_dir``."""
    path = Path(path)
    folder = Path(out_dir) if out_dir is not None else path.parent
    return folder / (path.stem + ".py")


def ensure_package(folder: Path) -> Path | None:
    """Create ``folder/__init__.py`` when ``folder`` sits in a package but is not one itself.

    Generated modules import each other by package path (``idl.common.types``), so every IDL
    subfolder of a package must be a package too. Returns the created file, if any.
    """
    init = folder / "__init__.py"
    if init.exists() or not (folder.parent / "__init__.py").is_file():
        return None
    init.write_text('"""IDL interfaces and the modules generated from them."""\n', encoding="utf-8")
    return init


def compile_file(
    path: Path | str, include_dirs: Sequence[Path | str] = (), out_dir: Path | str | None = None
) -> Path:
    """Generate the module of ``path``; write it only when its text changed; return its path."""
    ensure_package(Path(path).resolve().parent)
    return _write(output_path(path, out_dir), generate_source(path, include_dirs))


def _write(target: Path, text: str) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    if not target.is_file() or target.read_text(encoding="utf-8") != text:
        target.write_text(text, encoding="utf-8")
    return target


def idl_files(root: Path | str) -> list[Path]:
    """Every ``*.idl`` below ``root``, sorted."""
    return sorted(Path(root).rglob("*.idl"))


def compile_tree(root: Path | str, include_dirs: Iterable[Path | str] = ()) -> list[Path]:
    """Compile every ``**/*.idl`` under ``root`` beside itself (``root`` is an include dir).

    Subfolders of a package that hold IDL files get an ``__init__.py`` when they lack one
    (:func:`ensure_package`). Returns the paths of the modules (written or already current).
    """
    root = Path(root)
    files = idl_files(root)
    for folder in sorted({f.parent.resolve() for f in files}, key=lambda f: len(f.parts)):
        ensure_package(folder)
    compiler = Compiler([root, *include_dirs])
    return [_write(output_path(f), compiler.source(f)) for f in files]


def load(path: Path | str, include_dirs: Sequence[Path | str] = ()) -> types.ModuleType:
    """Compile ``path`` in memory and import the result, without writing anything.

    The module of every included file is imported normally when it is importable (e.g. the
    committed ``idl.common.types``), otherwise executed from its generated source and registered
    in ``sys.modules`` under its dotted name. The module of ``path`` itself is always fresh.
    """
    compiler = Compiler(include_dirs)
    idl = compiler.parse(path)
    for each in closure(idl)[:-1]:
        _import_or_install(each.module_name, compiler.source(each.path))
    return _install(idl.module_name, compiler.source(idl.path))


def _import_or_install(name: str, source: str) -> types.ModuleType:
    if name in sys.modules:
        return sys.modules[name]
    try:
        if importlib.util.find_spec(name) is not None:
            return importlib.import_module(name)
    except ImportError:
        pass
    return _install(name, source)


def _install(name: str, source: str) -> types.ModuleType:
    """Execute generated ``source`` as module ``name`` (never replacing a real module)."""
    existing = sys.modules.get(name)
    if existing is not None and not getattr(existing, "__o2ca2_generated__", False):
        name = f"_o2ca2_generated.{name}"
    parts = name.split(".")
    for i in range(1, len(parts)):
        package = ".".join(parts[:i])
        if package not in sys.modules:
            stub = types.ModuleType(package)
            stub.__path__ = []  # type: ignore[attr-defined]
            sys.modules[package] = stub
    module = types.ModuleType(name)
    module.__file__ = f"<generated {name}>"
    # Registered so that inspect (and pydantic's attribute docstrings) can read the source.
    linecache.cache[module.__file__] = (len(source), None, source.splitlines(True), module.__file__)
    module.__o2ca2_generated__ = True  # type: ignore[attr-defined]
    sys.modules[name] = module
    exec(compile(source, module.__file__, "exec"), module.__dict__)
    if len(parts) > 1:
        setattr(sys.modules[".".join(parts[:-1])], parts[-1], module)
    return module
