"""The deployed benchmark's measures: overruns from the launch log, state quality of a run."""

from __future__ import annotations

import math

import pytest

from objects.supervision.deployed import STEP_S, count_overruns, state_quality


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
