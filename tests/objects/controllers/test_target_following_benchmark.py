"""Smoke test of ``benchmarks/target_following.py --quick`` (fast mode, one short seed)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def load_benchmark():  # type: ignore[no-untyped-def]
    path = ROOT / "benchmarks/target_following.py"
    spec = importlib.util.spec_from_file_location("tf_bench", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["tf_bench"] = mod
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_quick_benchmark_runs(tmp_path: Path) -> None:
    bench = load_benchmark()
    assert bench.main(["--quick", "--out", str(tmp_path)]) == 0
    res = json.loads((tmp_path / "target-following_fast_quick.json").read_text())
    assert len(res["runs"]) == 1
    assert res["wall_contacts"] == 0
    assert 0.0 <= res["circle"]["detected"] <= 1.0
    for name in ("policy", "circle", "push", "convergence-yaw", "convergence-x"):
        assert (tmp_path / f"target-following-{name}.png").stat().st_size > 10_000
