"""Smoke test of the periodic-thread benchmark (benchmarks/periodic.py) in quick mode."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def load_benchmark():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("periodic_bench", ROOT / "benchmarks/periodic.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["periodic_bench"] = mod
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.timeout(60)
def test_one_case_prints_its_row_with_the_stolen_time(capsys: pytest.CaptureFixture[str]) -> None:
    bench = load_benchmark()
    assert bench.main(["--quick", "--rates", "100", "--loads", "idle"]) == 0
    out = capsys.readouterr().out
    assert "steal ms" in out
    rows = [line.split() for line in out.splitlines() if line.strip().startswith("100Hz")]
    assert len(rows) == 1 and rows[0][1] == "idle"
    assert int(rows[0][2]) > 250  # 3 s at 100 Hz


def test_a_rate_that_is_not_positive_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    bench = load_benchmark()
    with pytest.raises(SystemExit):
        bench.main(["--rates", "0"])
    assert "--rates: every rate must be > 0 Hz" in capsys.readouterr().err
