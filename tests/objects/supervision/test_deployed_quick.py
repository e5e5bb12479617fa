"""The learning experiments as deployed, end to end and short: every object of uris.yaml on three
simulated hosts (one launch on loopback), the ``dof_tests`` plan with quick phases."""

from __future__ import annotations

import socket
from pathlib import Path

import pytest

from objects.supervision.deployed import DOF_TESTS, run_deployed
from objects.supervision.scenario import PLANS

ROOT = Path(__file__).resolve().parents[3]


def _free_base_port() -> int:
    """A port whose next two are free too (the three local routers)."""
    for _ in range(50):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            base = s.getsockname()[1]
        if base + 2 < 65536 and all(_free(base + i) for i in range(3)):
            return base
    raise RuntimeError("no three consecutive free ports on 127.0.0.1")


def _free(port: int) -> bool:
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


@pytest.mark.slow
@pytest.mark.zenoh
@pytest.mark.timeout(420)
def test_quick_learning_tests_run_as_deployed_and_report_both_dofs(tmp_path: Path) -> None:
    result = run_deployed(
        ROOT / "deployments/uris.yaml",
        1.0,
        tmp_path,
        quick=True,
        seed=2,
        scenario=DOF_TESTS,
        base_port=_free_base_port(),
    )
    log = Path(result["log"]).read_text()
    assert result["exit_status"] == 0, log[-3000:]
    summary = result["scenario"]
    assert list(summary["phases"]) == list(PLANS["dof_tests"][:-1]), log[-3000:]
    assert summary["wall_contacts"] == 0
    for dof in ("x", "yaw"):
        tests = summary["dof_tests"][dof]
        assert tests["learning_iterations"] == len(tests["learning_rewards"]) > 30
        assert set(tests["learning_rewards"]) <= {-1.0, 0.0, 1.0}
        assert -1.0 <= tests["greedy_mean"] <= 1.0
    assert (tmp_path / "target-following-deployed-x1-dof_tests-seed2-quick-summary.md").exists()
    assert "report written to" in log
