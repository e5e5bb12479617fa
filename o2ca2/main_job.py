"""``o2ca2 main``: the README's main job (for now: compile every IDL file of the project)."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("main", help="run the project's main job")
    parser.add_argument("--root", type=Path, default=Path.cwd(), help="project root")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from o2ca2.compiler import compile_tree

    written = compile_tree(args.root / "idl")
    for path in written:
        print(f"generated {path}")
    print(f"{len(written)} module(s) generated from {args.root / 'idl'}")
    return 0
