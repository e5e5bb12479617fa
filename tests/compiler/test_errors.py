"""One bad input per compiler error: each file's first line says where and what is expected.

``// expect: LINE:COL: message`` — the error must be ``<path>:LINE:COL: message...``, followed by
the offending line and a caret under the column.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from o2ca2.compiler import generate_source, parse_file
from o2ca2.errors import IdlError

ERRORS = Path(__file__).parent / "errors"
FILES = sorted(ERRORS.glob("*.idl"))
EXPECT = re.compile(r"^// expect: (\d+):(\d+): (.*)$")


def expectation(path: Path) -> tuple[int, int, str]:
    match = EXPECT.match(path.read_text().splitlines()[0])
    assert match, f"{path.name}: first line must be '// expect: LINE:COL: message'"
    return int(match.group(1)), int(match.group(2)), match.group(3)


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_error(path: Path) -> None:
    line, column, message = expectation(path)
    with pytest.raises(IdlError) as caught:
        generate_source(path)
    error = caught.value
    assert (error.line, error.column) == (line, column), str(error)
    assert error.message.startswith(message), str(error)
    first = str(error).splitlines()[0]
    assert first.endswith(f"{path.name}:{line}:{column}: {error.message}") or (
        f"{line}:{column}: {error.message}" in first
    )
    source_line = path.read_text().splitlines()[line - 1]
    assert error.source_line == source_line
    text_lines = str(error).splitlines()
    assert text_lines[1] == f"    {source_line}"
    assert text_lines[2] == "    " + " " * (column - 1) + "^"


def test_every_error_has_its_own_file() -> None:
    messages = [expectation(p)[2].split("'")[0] for p in FILES]
    assert len(FILES) >= 30 and len(set(messages)) >= 25


def test_include_cycle_between_two_files(tmp_path: Path) -> None:
    (tmp_path / "a.idl").write_text('#include "b.idl"\nstruct A { long x; };\n')
    (tmp_path / "b.idl").write_text('\n#include "a.idl"\nstruct B { long y; };\n')
    with pytest.raises(IdlError, match=r"b.idl:2:1: include cycle: .*a.idl -> .*b.idl -> .*a.idl"):
        parse_file(tmp_path / "a.idl")


def test_type_of_a_file_that_is_not_included(tmp_path: Path) -> None:
    from o2ca2.compiler import Compiler

    (tmp_path / "hidden.idl").write_text("struct Hidden { long x; };\n")
    (tmp_path / "user.idl").write_text("struct User { Hidden h; };\n")
    compiler = Compiler([tmp_path])
    compiler.parse(tmp_path / "hidden.idl")
    with pytest.raises(IdlError, match=r"user.idl:1:15: unknown type 'Hidden' .*not included"):
        compiler.parse(tmp_path / "user.idl")


def test_misplaced_annotation_warns(tmp_path: Path) -> None:
    from o2ca2.compiler import Compiler

    (tmp_path / "w.idl").write_text("@period(0.1) struct S { long x; };\n")
    compiler = Compiler()
    compiler.parse(tmp_path / "w.idl")
    assert [w.message for w in compiler.diagnostics.warnings] == [
        "annotation '@period' has no effect on a struct"
    ]
