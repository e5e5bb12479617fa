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
    assert -0.5 <= res["runs"][0]["x_near_end_surge"] <= 0.5  # a learnt action, in ±action_limit
    assert res["x_backs_off_at_near_end"] in ("0/1", "1/1")
    assert -0.5 <= res["runs"][0]["x_released_far_end_surge"] <= 0.5
    returns = {res["x_back_when_released_forward"], res["x_back_when_released_not_forward"]}
    assert returns in ({"0/0", "0/1"}, {"0/0", "1/1"})  # the one seed on one side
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


def _save_untrained_learners(folder: Path) -> None:
    from objects.controllers.sonql_behaviour import SonqlBehaviour

    folder.mkdir()
    for dof in ("x", "yaw"):
        SonqlBehaviour(dof, seed=1).save(str(folder / f"learnt_{dof}.npz"))


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_learnt_mode_runs_the_task_with_the_saved_learners(tmp_path: Path) -> None:
    bench = load_benchmark()
    folder = tmp_path / "report"
    _save_untrained_learners(folder)
    out = tmp_path / "out"
    assert bench.main(["--quick", "--learnt", str(folder), "--out", str(out)]) == 0
    res = json.loads((out / "target-following_fast_learnt_quick.json").read_text())
    (row,) = res["tasks"]
    assert (row["learnt"], row["seed"]) == (str(folder), 100)
    assert 0.0 <= row["circle"]["detected"] <= 1.0
    assert row["circle"]["robot_from_axis_max_m"] >= 0.0
    assert row["circle"]["reached_radius_m"] <= row["circle"]["robot_from_axis_max_m"]
    assert res["circle_followed"] in ("0/1", "1/1")
    assert res["wall_contacts"] == row["wall_contacts"]


def test_learnt_folder_without_the_learners_is_refused_by_name(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bench = load_benchmark()
    with pytest.raises(SystemExit):
        bench.main(["--learnt", str(tmp_path)])
    assert f"--learnt {tmp_path}: no learnt_x.npz or learnt_yaw.npz" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        bench.main(["--mode", "deployed", "--learnt", str(tmp_path / "none")])


def test_learnt_row_names_the_folder_and_the_circle_seed() -> None:
    bench = load_benchmark()
    circle = {
        "detected": 0.97,
        "mean_reward_x": 0.62,
        "mean_reward_yaw": 0.4,
        "distance_mean_m": 0.96,
        "distance_std_m": 0.04,
        "robot_from_axis_max_m": 1.61,
        "outward_slip_deg": 23.4,
        "settled_radius_m": 1.46,
        "reached_radius_m": 1.52,
    }
    push = {"max_wall_activation": 0.45, "max_robot_radius_m": 1.58, "target_contacts": 2}
    row = {"learnt": "run/report", "seed": 101, "circle": circle, "push": push}
    assert bench._learnt_row({**row, "wall_contacts": 0}) == (
        "run/report | 101 | 0.97 | +0.62 | +0.40 | 0.96 ± 0.04 | 1.61 | 23.40 | 1.46 / 1.52"
        " | 0.45 | 1.58 | 2 | 0"
    )
    assert len(bench.LEARNT_HEAD.split(" | ")) == len(
        bench._learnt_row({**row, "wall_contacts": 0}).split(" | ")
    )
