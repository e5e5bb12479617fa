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
