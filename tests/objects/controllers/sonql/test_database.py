"""The density replacement rule of the learning-sample database (§5.4)."""

from __future__ import annotations

import numpy as np
import pytest

from objects.controllers.sonql.database import LearningSample, SampleDatabase


def ls(s: float, a: float, r: float) -> LearningSample:
    return LearningSample(np.array([s]), np.array([a]), r, np.array([s + 0.01]), False)


def test_near_duplicate_replaced_and_new_kept() -> None:
    db = SampleDatabase(1, 1, density=0.1)
    db.add(ls(0.0, 0.0, -1.0))
    db.add(ls(0.5, 0.0, -1.0))
    db.add(ls(0.05, 0.0, -1.0))  # within 0.1 of the first: replaces it
    assert len(db) == 2
    assert db.sample(0).state[0] == 0.5
    assert db.sample(1).state[0] == 0.05  # the newest is last


def test_different_reward_or_action_kept() -> None:
    db = SampleDatabase(1, 1, density=0.1)
    db.add(ls(0.0, 0.0, -1.0))
    db.add(ls(0.0, 0.0, 1.0))  # same (s, a), different reward
    db.add(ls(0.0, 1.0, -1.0))  # same s, other action
    assert len(db) == 3


def test_distance_uses_state_action_and_reward() -> None:
    db = SampleDatabase(1, 1, density=0.1)
    db.add(ls(0.0, 0.0, -1.0))
    db.add(ls(0.06, 0.06, -1.0))  # distance 0.0849 < 0.1: replaced
    assert len(db) == 1
    db.add(ls(0.14, 0.14, -1.0))  # distance 0.113 from (0.06, 0.06): kept
    assert len(db) == 2


def test_zero_density_keeps_all_distinct_and_cap_drops_oldest() -> None:
    db = SampleDatabase(1, 1, density=0.0, max_samples=3)
    for k in range(5):
        db.add(ls(0.1 * k, 0.0, -1.0))
    assert len(db) == 3
    assert db.sample(0).state[0] == pytest.approx(0.2)


def test_cursor_moves_back_with_removed_samples() -> None:
    db = SampleDatabase(1, 1, density=0.1)
    for s in (0.0, 0.3, 0.6, 0.9):
        db.add(ls(s, 0.0, -1.0))
    cursor = db.add(ls(0.01, 0.0, -1.0), cursor=2)  # removes sample 0, before the cursor
    assert cursor == 1
    assert db.sample(cursor).state[0] == 0.6


def test_grows_beyond_initial_capacity() -> None:
    db = SampleDatabase(1, 1, density=0.0, capacity=4)
    for k in range(50):
        db.add(ls(0.01 * k, 0.0, -1.0))
    assert len(db) == 50


def test_negative_density_rejected() -> None:
    with pytest.raises(ValueError, match="density"):
        SampleDatabase(1, 1, density=-0.1)


def test_a_sample_replaces_only_samples_of_its_group() -> None:
    db = SampleDatabase(1, 1, density=0.1)
    db.add(ls(0.0, 0.0, -1.0), group=1)
    db.add(ls(0.02, 0.0, -1.0))  # within 0.1, but group 0: the group-1 sample stays
    assert len(db) == 2
    db.add(ls(0.03, 0.0, -1.0), group=1)  # replaces the group-1 sample only
    assert len(db) == 2
    assert [db.sample(k).state[0] for k in range(2)] == [0.02, 0.03]
    assert list(db.G[:2]) == [0, 1]


def test_groups_are_saved_and_old_files_load_as_one_group() -> None:
    db = SampleDatabase(1, 1, density=0.1)
    db.add(ls(0.0, 0.0, -1.0), group=1)
    db.add(ls(0.5, 0.0, -1.0))
    data = db.state_dict()
    copy = SampleDatabase(1, 1, density=0.1)
    copy.load_state_dict(data)
    assert list(copy.G[:2]) == [1, 0]
    old = SampleDatabase(1, 1, density=0.1)
    old.load_state_dict({k: v for k, v in data.items() if k != "db_G"})
    assert len(old) == 2 and not old.G[:2].any()
