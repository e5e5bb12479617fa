"""Every committed module generated from ``idl/**/*.idl`` is current (no drift)."""

from __future__ import annotations

from pathlib import Path

import pytest

from o2ca2.compiler import Compiler, output_path

ROOT = Path(__file__).resolve().parents[2]
IDL = ROOT / "idl"
FILES = sorted(IDL.rglob("*.idl"))


@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(IDL)) for p in FILES])
def test_no_drift(path: Path, tmp_path: Path) -> None:
    generated = Compiler([IDL]).source(path)
    fresh = tmp_path / output_path(path).name
    fresh.write_text(generated, encoding="utf-8")
    committed = output_path(path)
    assert committed.is_file(), f"{committed} is missing: run o2ca2 idl compile idl"
    assert committed.read_text(encoding="utf-8") == fresh.read_text(encoding="utf-8"), (
        f"{committed} is stale: run o2ca2 idl compile idl"
    )


def test_every_idl_folder_is_a_package() -> None:
    for folder in sorted({p.parent for p in FILES}):
        assert (folder / "__init__.py").is_file(), f"{folder} needs an __init__.py"
