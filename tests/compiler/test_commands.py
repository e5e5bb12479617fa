"""``o2ca2 idl compile`` / ``--check`` / ``schema`` and ``o2ca2 main``, run in-process."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from o2ca2.cli import main

THING = """// Things.
module t {
  enum Colour { RED, GREEN };
  struct Thing { @range(min=0, max=9) long n; string<4> name; Colour colour; };
  typedef sequence<Thing, 2> Pair;
  interface Holder { Thing get(); };
};
"""


@pytest.fixture
def idl(tmp_path: Path) -> Path:
    path = tmp_path / "thing.idl"
    path.write_text(THING)
    return path


def test_compile_then_check(idl: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["idl", "compile", str(idl)]) == 0
    assert (idl.parent / "thing.py").is_file()
    assert "generated" in capsys.readouterr().out
    assert main(["idl", "compile", "--check", str(idl)]) == 0
    idl.write_text(THING.replace("long n", "short n"))
    capsys.readouterr()
    assert main(["idl", "compile", "--check", str(idl)]) == 1
    assert f"stale: {idl.parent / 'thing.py'}" in capsys.readouterr().err


def test_check_names_missing_module(idl: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["idl", "compile", "--check", str(idl)]) == 1
    assert f"stale: {idl.parent / 'thing.py'}" in capsys.readouterr().err
    assert not (idl.parent / "thing.py").exists()


def test_compile_to_out_dir(idl: Path, tmp_path: Path) -> None:
    assert main(["idl", "compile", str(idl), "-o", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "thing.py").is_file()


def test_error_exit_status(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.idl"
    bad.write_text("struct S { Nope x; };\n")
    assert main(["idl", "compile", str(bad)]) == 1
    err = capsys.readouterr().err
    assert "bad.idl:1:12: unknown type 'Nope'" in err and "^" in err


def test_include_dir_option(tmp_path: Path) -> None:
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "base.idl").write_text("struct Base { long x; };\n")
    user = tmp_path / "user.idl"
    user.write_text('#include "base.idl"\nstruct User { Base b; };\n')
    assert main(["idl", "compile", str(user)]) == 1
    assert main(["idl", "compile", str(user), "-I", str(tmp_path / "lib")]) == 0


def test_schema(idl: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["idl", "schema", str(idl)]) == 0
    document = json.loads(capsys.readouterr().out)
    assert document["title"] == "thing.idl"
    definitions = document["$defs"]
    assert {"Thing", "Colour", "Pair"} <= set(definitions)
    n = definitions["Thing"]["properties"]["n"]
    assert (n["minimum"], n["maximum"]) == (0, 9)
    assert definitions["Thing"]["properties"]["name"]["maxLength"] == 4
    assert definitions["Pair"]["maxItems"] == 2
    assert definitions["Colour"]["enum"] == [0, 1]
    get = document["operations"]["t::Holder"]["get"]
    assert get["request"]["properties"] == {} and "result" in get["reply"]["properties"]


def test_main_job_compiles_the_tree(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "idl" / "things").mkdir(parents=True)
    (tmp_path / "idl" / "__init__.py").write_text("")
    (tmp_path / "idl" / "things" / "thing.idl").write_text(THING)
    assert main(["main", "--root", str(tmp_path)]) == 0
    assert (tmp_path / "idl" / "things" / "thing.py").is_file()
    assert (tmp_path / "idl" / "things" / "__init__.py").is_file()
    assert "1 module(s) generated" in capsys.readouterr().out


def test_compile_emit_tests_writes_a_stub_test_per_interface(tmp_path: Path) -> None:
    root = Path(__file__).resolve().parents[2] / "idl"
    files = [root / "actuators" / "thruster.idl", root / "common" / "types.idl"]
    out = tmp_path / "stub_tests"
    assert main(["idl", "compile", *map(str, files), "--emit-tests", str(out)]) == 0
    written = sorted(p.name for p in out.iterdir())
    assert written == ["test_thruster_stubs.py"]  # types.idl has no interface
    assert "thruster_impl" in (out / "test_thruster_stubs.py").read_text()
