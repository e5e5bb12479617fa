"""#include: relative to the file and to include directories; types are imported."""

from pathlib import Path

from o2ca2.compiler import generate_source

HERE = Path(__file__).parent


def test_imports_included_modules(case):
    compiled = case("includes")
    assert "from local import Broken, Local\n" in compiled.source
    assert "from sub.deep import Deep" in compiled.source
    both = compiled.module.Both()
    assert both.deep.inner.x == 0.0


def test_include_dirs_required(tmp_path):
    source = generate_source(HERE / "includes.idl", [HERE / "include"])
    assert "class Both" in source


def test_interface_inheritance_across_files(case):
    compiled = case("includes")
    module = compiled.module
    assert "from local import PINGER_INTERFACE as local_PINGER_INTERFACE" in compiled.source
    assert issubclass(module.PingerSkeleton, compiled.module.local_PingerSkeleton)
    spec = module.PINGER_INTERFACE
    assert list(spec.operations) == ["ping", "both"] and spec.period_s == 0.5
    assert spec.bases == ("base::Pinger",) and "base::Broken" in spec.exceptions
    assert module.PingerSkeleton.__abstractmethods__ == {"step", "ping", "both"}
