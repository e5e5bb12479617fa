"""The ``o2ca2`` command: one sub-command group per package, each registered by its module."""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
from collections.abc import Sequence

# Each module exposes ``register(subparsers)``, adding its sub-commands; each sub-command sets
# ``func(args) -> int`` as its handler. Keep this list the single place that wires commands.
COMMAND_MODULES: tuple[str, ...] = (
    "o2ca2.main_job",
    "o2ca2.compiler.commands",
    "o2ca2.deploy.commands",
    "o2ca2.client.commands",
    "o2ca2.console.commands",
)


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, with every registered sub-command."""
    parser = argparse.ArgumentParser(prog="o2ca2", description="O²CA² distributed-object framework")
    parser.add_argument("--log-level", default="WARNING", help="logging level (default WARNING)")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module_name in COMMAND_MODULES:
        importlib.import_module(module_name).register(subparsers)
    return parser


def import_from_working_directory() -> None:
    """Put the current directory first on ``sys.path``, as ``python -m`` does.

    Object classes are named ``module:Class`` (deployment files, host configs). The processes the
    launcher starts run ``python -m`` in this directory and import them from it; the console
    script's own path starts at its ``bin`` folder, so without this the launcher's parameter check
    could not import a class that its processes can."""
    cwd = os.getcwd()
    if cwd not in sys.path and "" not in sys.path:
        sys.path.insert(0, cwd)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the process exit status."""
    import_from_working_directory()
    args = build_parser().parse_args(argv)
    logging.basicConfig(
        level=args.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s: %(message)s"
    )
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
