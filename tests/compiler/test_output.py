"""Generated modules are deterministic, formatted, lint-clean and importable."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from o2ca2.compiler import Compiler, compile_file, compile_tree, generate_source, load
from o2ca2.compiler.normalize import version_hash

CASES = Path(__file__).parent / "cases"
ROOT = Path(__file__).resolve().parents[2]
SAMPLES = [
    CASES / n / f"{n}.idl" for n in ("interfaces", "unions", "arrays", "annotations", "forward")
]
SAMPLES += sorted((Path(__file__).parent / "format").glob("*.idl"))


def test_byte_identical_on_every_run() -> None:
    for path in SAMPLES:
        assert generate_source(path) == generate_source(path)


def test_header_and_all() -> None:
    source = generate_source(CASES / "structs" / "structs.idl")
    assert source.startswith("# Generated from structs.idl by o2ca2 0.1 — do not edit.\n")
    assert "\n__all__ = [\n" in source


RUFF = shutil.which("ruff") or str(Path(sys.executable).parent / "ruff")


@pytest.mark.skipif(not Path(RUFF).exists(), reason="ruff not installed")
def test_formatted_and_lint_clean(tmp_path: Path) -> None:
    project = sorted((ROOT / "idl").rglob("*.idl"))
    for path in [*SAMPLES, *project]:
        source = Compiler([ROOT / "idl"]).source(path)
        (tmp_path / f"{path.parent.name}_{path.stem}.py").write_text(source)
    config = str(ROOT / "pyproject.toml")
    formatted = subprocess.run(
        [RUFF, "format", "--check", "--diff", "--config", config, str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert formatted.returncode == 0, formatted.stdout + formatted.stderr
    lint = subprocess.run(
        [
            RUFF,
            "check",
            "--config",
            config,
            "--select",
            "E,F,W,I,UP,B",
            "--ignore",
            "E501,F401",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
    )
    assert lint.returncode == 0, lint.stdout + lint.stderr


def test_compile_file_and_tree(tmp_path: Path) -> None:
    tree = tmp_path / "pkg"
    (tree / "common").mkdir(parents=True)
    (tree / "__init__.py").write_text("")
    (tree / "common" / "base.idl").write_text("module b { struct Base { long x; }; };\n")
    (tree / "user").mkdir()
    (tree / "user" / "user.idl").write_text(
        '#include "common/base.idl"\nmodule u { struct User { b::Base base; }; };\n'
    )
    written = compile_tree(tree)
    assert written == [tree / "common" / "base.py", tree / "user" / "user.py"]
    assert (tree / "user" / "__init__.py").is_file()
    assert "from pkg.common.base import Base" in written[1].read_text()
    # no include directory needed: the package root (pkg/) is searched
    out = compile_file(tree / "user" / "user.idl", (), tmp_path / "out")
    assert out == tmp_path / "out" / "user.py" and out.read_text() == written[1].read_text()


def _hash(tmp_path: Path, text: str) -> str:
    path = tmp_path / "h.idl"
    path.write_text(text)
    return load(path).I_INTERFACE.version_hash


BASE = """
module m {
  struct P { double x; long n; };
  interface I { P get(in long k); };
};
"""


def test_version_hash_ignores_layout_and_comments(tmp_path: Path) -> None:
    reference = _hash(tmp_path, BASE)
    respaced = (
        "// a comment\nmodule m{struct P{double x;/* c */long n;};\n"
        " interface I {P get(in long k);};};"
    )
    assert _hash(tmp_path, respaced) == reference
    assert _hash(tmp_path, BASE.replace("long n", "int32 n")) == reference
    assert len(reference) == 16 and reference == version_hash(
        load(tmp_path / "h.idl").I_INTERFACE.idl_text
    )


@pytest.mark.parametrize(
    "change",
    [
        ("double x", "float x"),  # a member type of a used struct
        ("long n;", "long n; long extra;"),  # a new member
        ("in long k", "in short k"),  # a parameter type
        ("P get", "oneway void get"),  # the signature
        ("in long k", "in long key"),  # a parameter name
    ],
)
def test_version_hash_changes_with_types(tmp_path: Path, change: tuple[str, str]) -> None:
    reference = _hash(tmp_path, BASE)
    assert _hash(tmp_path, BASE.replace(*change)) != reference


def test_comments_with_quotes_at_either_end_become_valid_docstrings() -> None:
    module = load(Path(__file__).parent / "format" / "quoted_comments.idl")
    assert module.Choice.__doc__.strip() == '"a" or "b"'
    assert module.EchoSkeleton.echo.__doc__.strip() == '"loud" echo'
