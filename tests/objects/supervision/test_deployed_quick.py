"""The learning experiments as deployed, end to end and short: every object of uris.yaml on three
simulated hosts (one launch on loopback), the ``dof_tests`` plan with quick phases."""

from __future__ import annotations

from pathlib import Path

import pytest

from o2ca2.testing import free_ports
from objects.supervision.deployed import DOF_TESTS, run_deployed
from objects.supervision.scenario import PLANS

ROOT = Path(__file__).resolve().parents[3]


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
        base_port=free_ports(3),
        work_dir=tmp_path / "launch",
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
    assert -0.5 <= result["x_released_far_end_surge"] <= 0.5  # read from released_x.npz
    assert result["x_near_end_surge"] is None  # the dof_tests plan saves no learnt_x.npz
    assert (tmp_path / "target-following-deployed-x1-dof_tests-seed2-quick-summary.md").exists()
    assert "report written to" in log
