"""Reward functions of Fig. 7.3: three values, bands around f_x = -0.25 and f_y = 0."""

from __future__ import annotations

import math

import pytest

from objects.controllers.rewards import X_REWARD, YAW_REWARD, RewardBands


@pytest.mark.parametrize(
    ("f_x", "reward"),
    [(-0.25, 1.0), (-0.06, 1.0), (-0.44, 1.0), (-0.7, 0.0), (0.2, 0.0), (0.5, -1.0), (-1.0, -1.0)],
)
def test_x_reward(f_x: float, reward: float) -> None:
    assert X_REWARD(f_x) == reward


@pytest.mark.parametrize(
    ("f_y", "reward"),
    [(0.0, 1.0), (0.19, 1.0), (-0.3, 0.0), (0.45, 0.0), (0.6, -1.0), (-1.0, -1.0)],
)
def test_yaw_reward(f_y: float, reward: float) -> None:
    assert YAW_REWARD(f_y) == reward


def test_lost_target_is_punished() -> None:
    assert X_REWARD(-0.25, detected=False) == -1.0
    assert YAW_REWARD(None) == -1.0
    assert YAW_REWARD(math.nan) == -1.0


def test_only_three_values() -> None:
    values = {X_REWARD(i / 50 - 1) for i in range(101)} | {
        YAW_REWARD(i / 50 - 1) for i in range(101)
    }
    assert values == {-1.0, 0.0, 1.0}


def test_bands_validation() -> None:
    with pytest.raises(ValueError, match="inner"):
        RewardBands(goal=0.0, inner=0.5, outer=0.2)
