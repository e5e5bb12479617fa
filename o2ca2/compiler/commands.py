"""``o2ca2 idl ...``: compile IDL files, check generated modules are current, print JSON Schema."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from o2ca2.errors import IdlError

__all__ = ["register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``idl`` command group to the ``o2ca2`` command."""
    idl = subparsers.add_parser("idl", help="the IDL compiler")
    commands = idl.add_subparsers(dest="idl_command", metavar="COMMAND", required=True)

    compile_ = commands.add_parser("compile", help="generate the Python module of each IDL file")
    compile_.add_argument(
        "paths", nargs="+", type=Path, metavar="PATH", help=".idl files or folders"
    )
    compile_.add_argument(
        "-I",
        dest="include_dirs",
        action="append",
        type=Path,
        default=[],
        metavar="DIR",
        help="include directory (repeatable)",
    )
    compile_.add_argument(
        "-o",
        dest="out_dir",
        type=Path,
        default=None,
        metavar="OUTDIR",
        help="write modules here instead of beside each .idl",
    )
    compile_.add_argument(
        "--check",
        action="store_true",
        help="write nothing; fail, naming the files, when a module is stale",
    )
    compile_.add_argument(
        "--emit-tests",
        dest="emit_tests",
        type=Path,
        default=None,
        metavar="DIR",
        help="also write, per interface, a pytest module driving its generated stub",
    )
    compile_.set_defaults(func=run_compile)

    schema = commands.add_parser(
        "schema", help="print the JSON Schema of every type of an IDL file"
    )
    schema.add_argument("path", type=Path, metavar="PATH")
    schema.add_argument(
        "-I",
        dest="include_dirs",
        action="append",
        type=Path,
        default=[],
        metavar="DIR",
        help="include directory (repeatable)",
    )
    schema.set_defaults(func=run_schema)


def _expand(paths: list[Path]) -> list[Path]:
    files: list[Path] = []
    for path in paths:
        files += sorted(path.rglob("*.idl")) if path.is_dir() else [path]
    return files


def run_compile(args: argparse.Namespace) -> int:
    """Handler of ``o2ca2 idl compile``."""
    from o2ca2.compiler import Compiler, ensure_package, output_path

    include_dirs = list(args.include_dirs)
    include_dirs += [p for p in args.paths if p.is_dir() and p not in include_dirs]
    files = _expand(args.paths)
    if not args.check:
        for folder in sorted({f.resolve().parent for f in files}, key=lambda f: len(f.parts)):
            created = ensure_package(folder)
            if created is not None:
                print(f"created {created}")
    compiler = Compiler(include_dirs)
    stale: list[Path] = []
    try:
        for path in files:
            target = output_path(path, args.out_dir)
            text = compiler.source(path)
            current = target.read_text(encoding="utf-8") if target.is_file() else None
            if args.check:
                if current != text:
                    stale.append(target)
            elif current != text:
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_text(text, encoding="utf-8")
                print(f"generated {target}")
    except IdlError as exc:
        print(exc, file=sys.stderr)
        return 1
    if stale:
        for target in stale:
            print(f"stale: {target} (run o2ca2 idl compile)", file=sys.stderr)
        return 1
    if args.emit_tests is not None and not args.check:
        return emit_stub_tests([output_path(f, args.out_dir) for f in files], args.emit_tests)
    return 0


def _module_name(path: Path) -> str:
    """The dotted name of a generated module: its folders up to the last ``__init__.py``."""
    parts = [path.stem]
    folder = path.resolve().parent
    while (folder / "__init__.py").is_file():
        parts.insert(0, folder.name)
        folder = folder.parent
    if str(folder) not in sys.path:
        sys.path.insert(0, str(folder))
    return ".".join(parts)


def emit_stub_tests(modules: list[Path], out_dir: Path) -> int:
    """Write the generated stub tests of every module that has an interface (``--emit-tests``)."""
    from o2ca2.errors import ConfigError
    from o2ca2.testing.stubtests import write_stub_tests

    for module in modules:
        try:
            written = write_stub_tests([_module_name(module)], out_dir)
        except ConfigError:  # a file of types only: no stub to test
            continue
        for path, fixtures in written:
            print(f"generated {path} (needs fixtures: {', '.join(fixtures)})")
    return 0


def run_schema(args: argparse.Namespace) -> int:
    """Handler of ``o2ca2 idl schema``."""
    from o2ca2.compiler.schema import file_schema

    try:
        document = file_schema(args.path, args.include_dirs)
    except IdlError as exc:
        print(exc, file=sys.stderr)
        return 1
    print(json.dumps(document, indent=2, sort_keys=True))
    return 0
