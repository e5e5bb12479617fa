"""``python -m o2ca2.compiler ARGS`` is ``o2ca2 idl ARGS`` (e.g. ``compile --check idl``)."""

from __future__ import annotations

import sys

from o2ca2.cli import main

if __name__ == "__main__":
    sys.exit(main(["idl", *sys.argv[1:]]))
