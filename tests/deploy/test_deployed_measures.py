"""The deployed benchmark's measures: overruns from the launch log, state quality of a run."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

import o2ca2
from objects.controllers.sonql_behaviour import SonqlBehaviour
from objects.supervision import deployed
from objects.supervision.deployed import STEP_S, count_overruns, state_quality
from objects.supervision.thesis_setup import (
    FAR_END_STATE,
    NEAR_END_STATE,
    greedy_surge,
)


def test_overruns_are_counted_per_object_with_grouped_lines() -> None:
    log = "\n".join(
        [
            "onboard/simulator | 2026 WARNING o2ca2.object.simulator: simulator: step 1 ended"
            " 2.33 ms after its deadline",
            "onboard/llc | 2026 WARNING o2ca2.object.low_level_controller: low_level_controller:"
            " step 59 ended 34.98 ms after its deadline (+4 more)",
            "onboard/simulator | 2026 INFO o2ca2.object.simulator: simulator running",
        ]
    )
    assert count_overruns(log) == {"simulator": 1, "low_level_controller": 5}
    assert count_overruns("nothing late here") == {}


def _rows(n: int) -> list[dict[str, float | bool]]:
    """f_x a sine; fv_x its change over the previous step (what a causal filter gives, one
    step late); f_y constant; all detected."""
    f = [0.5 * math.sin(0.2 * k) for k in range(n)]
    return [
        {
            "f_x": f[k],
            "f_y": 0.1,
            "fv_x": (f[k] - f[k - 1]) / STEP_S if k else 0.0,
            "fv_y": 0.0,
            "detected": True,
        }
        for k in range(n)
    ]


def test_state_quality_finds_how_late_fv_is() -> None:
    q = state_quality(_rows(200))
    assert q["steps"] == 200 and q["detected"] == 1.0
    lag, corr = q["fv_x_lag_corr"]
    assert lag == -1 and corr > 0.99
    assert q["sd_fy"] == pytest.approx(0.0)
    assert q["fv_y_lag_corr"] is None  # f_y never changes: no correlation to compute


def test_state_quality_uses_detected_steps_only() -> None:
    rows = _rows(100)
    for r in rows[::2]:
        r.update(detected=False, f_x=0.0, f_y=0.0, fv_x=0.0)
    q = state_quality(rows)
    assert q["detected"] == 0.5
    assert q["sd_fy"] == pytest.approx(0.0)  # the zeros of undetected steps are not counted


def test_latency_breakdown_weights_each_line_by_its_samples() -> None:
    from objects.supervision.deployed import latency_breakdown, latency_table

    log = "\n".join(
        [
            "vision/target_tracking | 10:00 INFO o2ca2.object.target_tracking: target_tracking:"
            " last 375 frames: received mean 90 ms max 99 ms (n 375), result mean 95 ms max 99 ms"
            " (n 375)",  # start-up: left out
            "vision/target_tracking | 10:01 INFO o2ca2.object.target_tracking: target_tracking:"
            " last 375 frames: received mean 10 ms max 20 ms (n 100), result mean 12 ms max 22 ms"
            " (n 100)",
            "vision/target_tracking | 10:02 INFO o2ca2.object.target_tracking: target_tracking:"
            " last 375 frames: received mean 20 ms max 30 ms (n 300), result mean 22 ms max 25 ms"
            " (n 300)",
            "onboard/low_level_controller | 10:02 INFO o2ca2.object.low_level_controller:"
            " low_level_controller: last 100 set-points: thrusters mean 9 ms max 15 ms (n 100),"
            " wait mean 0 ms max 1 ms (n 100)",
            "onboard/low_level_controller | 10:03 INFO o2ca2.object.low_level_controller:"
            " low_level_controller: last 100 set-points: thrusters mean 7 ms max 11 ms (n 100),"
            " wait mean 1 ms max 2 ms (n 100)",
        ]
    )
    b = latency_breakdown(log)
    assert b["target_tracking.received"] == {"mean": 17.5, "max": 30.0, "n": 400}
    assert b["target_tracking.result"]["max"] == 25.0
    assert b["low_level_controller.wait"] == {"mean": 1.0, "max": 2.0, "n": 100}
    table = latency_table(b)
    assert table.index("target tracking, after exposure") < table.index("LLC step")
    assert "camera_forward" not in table  # no line of it in the log


def test_dof_tests_table_has_a_row_per_seed_and_the_counts() -> None:
    def run(seed: int, x_it: int | None, yaw_greedy: float, during: int) -> dict:
        tests = {
            "x": {
                "iterations_to_criterion": x_it,
                "greedy_mean": 0.95,
                "teleop_return_iterations": 12,
                "at_or_below_thesis": x_it is not None,
            },
            "yaw": {
                "iterations_to_criterion": 60,
                "greedy_mean": yaw_greedy,
                "teleop_return_iterations": None,
                "at_or_below_thesis": True,
            },
        }
        return {
            "seed": seed,
            "scenario": {
                "dof_tests": tests,
                "wall_contacts": 0,
                "timing": {"sim": {"overruns": 2 * during}, "hlc": {"overruns": 0}},
            },
            "overruns_total": 2 + during,
            "overruns_during_scenario": {"sim": during},
            "cpu_cores_mean": 0.5,
            "steal_ms": 40 if seed == 1 else None,
            "x_released_far_end_surge": -0.2 if seed == 1 else None,
        }

    table = deployed.dof_tests_table([run(1, 80, 1.0, 0), run(2, None, 0.5, 3)])
    lines = table.splitlines()
    assert lines[2] == "| 1 | 80 | +0.95 | 12 | 60 | +1.00 | — | -0.20 | 0 | 0 / 0 | 0.5 | 40 |"
    assert lines[3] == "| 2 | — | +0.95 | 12 | 60 | +0.50 | — | — | 0 | 6 / 3 | 0.5 | — |"
    counts = lines[-1]
    for part in (
        "x ≤ thesis 1/2",
        "yaw ≤ thesis 2/2",
        "yaw greedy ≥ 0.9 1/2",
        "yaw returns 0/2",
        "no overrun 1/2",
    ):
        assert part in counts


def test_task_table_gives_the_circle_and_the_push_per_seed() -> None:
    following = {"detected": 1.0, "mean_reward_x": 0.26, "mean_reward_yaw": 0.98}
    following["mean_distance_m"] = 1.137
    pushing = {"detected": 0.9, "max_wall_activation": 0.494, "max_radius_m": 1.596}
    run = {
        "seed": 2,
        "scenario": {
            "phases": {"following": following, "pushing": pushing},
            "target_contacts": 3,
            "wall_contacts": 0,
        },
        "x_near_end_surge": 0.5,
        "x_push_near_end_surge": -0.3,
    }
    lines = deployed.task_table([run, {"seed": 4, "scenario": {}}]).splitlines()
    assert lines[2] == (
        "| 2 | 1.00 | +0.26 | +0.98 | 1.14 | 0.90 | 0.49 | 1.60 | 3 | 0 | +0.50 / -0.30 |"
    )
    assert lines[3] == "| 4 | — | — | — | — | — | — | — | — | — | — / — |"  # ended early


def test_the_surge_of_a_saved_learner_is_its_greedy_action_there(tmp_path: Path) -> None:
    learner = SonqlBehaviour(seed=3)
    path = tmp_path / "learnt_x.npz"
    learner.save(str(path))
    for state in (NEAR_END_STATE, FAR_END_STATE):
        f_x, fv_x = state
        actions, _ = learner.policy_map(f_x, f_x, 1, fv_x, fv_x, 1)
        assert deployed.saved_surge(path, state) == greedy_surge(learner, state) == actions[0]
        assert -0.5 <= actions[0] <= 0.5
    with pytest.raises(o2ca2.IdlException, match="load"):
        deployed.saved_surge(tmp_path / "missing.npz", NEAR_END_STATE)


SIGTERM_SCRIPT = """
import os, signal, subprocess, sys, time
from o2ca2.runtime.system import sigterm_raises
child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
try:
    with sigterm_raises():  # as objects.supervision.deployed.run_deployed
        try:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)
        finally:
            child.terminate()  # what run_deployed does with the launcher
            child.wait(10)
except SystemExit as exc:
    print("exit", exc.code, child.returncode, signal.getsignal(signal.SIGTERM) is signal.SIG_DFL)
"""


@pytest.mark.timeout(60)
def test_sigterm_stops_the_launcher_instead_of_orphaning_it() -> None:
    out = subprocess.run(
        [sys.executable, "-c", SIGTERM_SCRIPT], capture_output=True, text=True, timeout=50
    )
    assert out.stdout.split() == ["exit", "143", "-15", "True"], out.stderr
