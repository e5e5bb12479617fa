"""Smoke test of the periodic-thread benchmark (benchmarks/periodic.py) in quick mode."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "periodic.py"


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=50
    )


@pytest.mark.timeout(60)
def test_one_case_prints_its_row_with_the_stolen_time() -> None:
    done = run("--quick", "--rates", "100", "--loads", "idle")
    assert done.returncode == 0, done.stderr
    assert "steal ms" in done.stdout
    rows = [line.split() for line in done.stdout.splitlines() if line.strip().startswith("100Hz")]
    assert len(rows) == 1 and rows[0][1] == "idle"
    assert int(rows[0][2]) > 250  # 3 s at 100 Hz
    assert float(rows[0][-1]) >= 0.0  # the hypervisor's steal [ms]


@pytest.mark.timeout(60)
def test_a_rate_that_is_not_positive_is_refused() -> None:
    done = run("--rates", "0")
    assert done.returncode == 2
    assert "--rates: every rate must be > 0 Hz" in done.stderr
