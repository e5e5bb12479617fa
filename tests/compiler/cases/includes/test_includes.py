"""#include: relative to the file and to include directories; types are imported."""

from pathlib import Path

from o2ca2.compiler import generate_source

HERE = Path(__file__).parent


def test_imports_included_modules(case):
    compiled = case("includes")
    assert "from local import Local" in compiled.source
    assert "from sub.deep import Deep" in compiled.source
    both = compiled.module.Both()
    assert both.deep.inner.x == 0.0


def test_include_dirs_required(tmp_path):
    source = generate_source(HERE / "includes.idl", [HERE / "include"])
    assert "class Both" in source
