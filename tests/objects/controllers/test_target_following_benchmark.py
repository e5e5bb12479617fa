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
    assert bench.main(["--quick", "--task-every-seed", "--out", str(tmp_path)]) == 0
    res = json.loads((tmp_path / "target-following_fast_quick.json").read_text())
    assert len(res["runs"]) == 1
    assert res["wall_contacts"] == 0
    assert 0.0 <= res["circle"]["detected"] <= 1.0
    # one seed: its task row is the task seed's circle and push, after the start's approach
    (row,) = res["tasks"]
    assert (row["seed"], row["circle"], row["push"]) == (0, res["circle"], res["push"])
    assert row["start"]["final_distance_m"] > 0.0
    for name in ("policy", "circle", "push", "convergence-yaw", "convergence-x"):
        assert (tmp_path / f"target-following-{name}.png").stat().st_size > 10_000


def test_task_counts_and_table_per_seed() -> None:
    bench = load_benchmark()

    def task(seed: int, detected: float, distance_m: float, touches: int) -> dict[str, object]:
        circle = {
            "detected": detected,
            "mean_reward_x": 0.5,
            "mean_reward_yaw": -0.25,
            "distance_mean_m": distance_m,
            "distance_std_m": 0.05,
            "target_contacts": 0,
        }
        push = {
            "max_wall_activation": 0.4,
            "max_robot_radius_m": 1.5,
            "final_robot_target_m": 0.45,
            "target_contacts": touches,
        }
        start = {"final_distance_m": distance_m, "mean_reward_x_last_10s": 0.75}
        return {"seed": seed, "start": start, "circle": circle, "push": push}  # fmt: skip

    tasks = [task(1, 1.0, 0.95, 0), task(2, 0.94, 1.0, 2), task(3, 0.99, 2.3, 0)]
    assert bench._task_counts(tasks) == {
        "task_start_approached": "2/3",
        "task_circle_detected_0.95": "2/3",
        "task_circle_at_learnt_distance": "2/3",
        "task_push_without_target_contact": "2/3",
    }
    lines = bench._task_table(tasks).splitlines()
    assert len(lines) == 4
    assert lines[3] == (
        "3 | 2.30 | +0.75 | 0.99 | +0.50 | -0.25 | 2.30 ± 0.05 | 0 | 0.40 | 1.50 | 0.45 | 0"
    )
