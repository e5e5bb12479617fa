"""``experiments.loaded_run``: a learner loaded from a file for the task functions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from idl.controllers.sonql_behaviour import PersistenceError
from objects.controllers.sonql_behaviour import SonqlBehaviour
from objects.supervision.experiments import loaded_run


def test_loaded_run_holds_the_saved_learner(tmp_path: Path) -> None:
    saved = SonqlBehaviour("x", seed=3)
    for f_x in np.linspace(-0.8, 0.8, 12):  # a database and a trained network
        saved.new_sample(float(f_x), 0.1, True, 0.2)
    for _ in range(20):
        saved.step(None)  # type: ignore[arg-type]
    saved.save(str(tmp_path / "learnt_x.npz"))
    run = loaded_run("x", tmp_path / "learnt_x.npz", seed=7)
    loaded = run.loop.learners["x"]
    assert (run.dof, run.seed, run.rewards, run.iterations) == ("x", 7, [], None)
    assert loaded.statistics().database_size == saved.statistics().database_size > 0
    expected, got = saved.policy_map(-1, 1, 5, -1, 1, 5), loaded.policy_map(-1, 1, 5, -1, 1, 5)
    assert np.allclose(got, expected)


def test_loaded_run_names_a_wrong_dof_and_a_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="loaded_run: dof must be one of"):
        loaded_run("z", tmp_path / "learnt_z.npz", seed=0)
    with pytest.raises(PersistenceError, match=r"learnt_x\.npz"):
        loaded_run("x", tmp_path / "learnt_x.npz", seed=0)
