"""The task functions of the fast mode run wall avoidance with the task's band (thesis_setup)."""

from __future__ import annotations

from pathlib import Path

import pytest

from objects.controllers.sonql_behaviour import SonqlBehaviour
from objects.supervision.experiments import DofRun, follow_circle, loaded_run, push_to_wall
from objects.supervision.thesis_setup import TASK_WALL_BAND_M


def _learnt(tmp_path: Path, dof: str) -> DofRun:
    learner = SonqlBehaviour(dof, seed=1)
    learner.new_sample(0.1, 0.0, True, 0.0)
    learner.save(str(tmp_path / f"learnt_{dof}.npz"))
    return loaded_run(dof, tmp_path / f"learnt_{dof}.npz", seed=1)


@pytest.mark.timeout(60)
def test_the_circle_and_the_push_use_the_task_band_unless_told_otherwise(tmp_path: Path) -> None:
    x, yaw = _learnt(tmp_path, "x"), _learnt(tmp_path, "yaw")
    short = {"duration_s": 0.3, "radius_m": 0.95, "present_s": 0.3}
    wall = follow_circle(x, yaw, 0, **short).layer.wall
    assert (wall.t_min_m, wall.t_max_m) == TASK_WALL_BAND_M
    wall = push_to_wall(x, yaw, 0, duration_s=0.3).layer.wall
    assert (wall.t_min_m, wall.t_max_m) == TASK_WALL_BAND_M
    layer = {"wall_t_min_m": 0.4, "wall_t_max_m": 0.9}
    wall = follow_circle(x, yaw, 0, **short, layer=layer, wall_band_m=None).layer.wall
    assert (wall.t_min_m, wall.t_max_m) == (0.4, 0.9)
    wall = push_to_wall(x, yaw, 0, duration_s=0.3, layer=layer, wall_band_m=(0.2, 0.7)).layer.wall
    assert (wall.t_min_m, wall.t_max_m) == (0.2, 0.7)
