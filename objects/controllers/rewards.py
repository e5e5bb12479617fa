"""Reinforcement functions of the target-following behaviour (thesis §7.1.1, Fig. 7.3).

Only three reward values are used: -1, 0 and 1. The reward depends on the target position alone:
f_x for the X DOF (r_x), f_y for the yaw DOF (r_y). r = 1 in a band around the goal (f_x = -0.25,
a certain distance in front of the robot; f_y = 0, target straight ahead), r = 0 in a wider band
around it, and r = -1 farther away or when the target is not detected.

The thesis found its thresholds experimentally and does not print them; so were these:

* X DOF (goal f_x = -0.25): r = 1 for |f_x + 0.25| <= 0.20, r = 0 for 0.20 < |f_x + 0.25| <= 0.50,
  r = -1 otherwise or when the target is lost;
* yaw DOF (goal f_y = 0): r = 1 for |f_y| <= 0.20, r = 0 for 0.20 < |f_y| <= 0.50, r = -1 otherwise
  or when the target is lost.

With the target tracking's size map (f_x = -1 at 0.5 m, +1 at 3 m for the 0.2 m sphere) the r = 1
band of X is 0.65-0.83 m from the target; in yaw 0.20 is about ±5.7° of the 57° field of view.
Narrower bands (±0.10) were tried on the simulator: with ε = 0.3, one random action in 0.3 s moves
the target out of them (yaw 0.3 rad/s · 0.3 s ≈ 5°), so the mean reward could not approach 1 even
with a good greedy policy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["X_REWARD", "YAW_REWARD", "RewardBands"]


@dataclass(frozen=True)
class RewardBands:
    """A three-valued reward around ``goal``: 1 within ``inner``, 0 within ``outer``, else -1."""

    goal: float
    inner: float
    outer: float

    def __post_init__(self) -> None:
        if not (0.0 < self.inner < self.outer):
            raise ValueError(f"RewardBands: need 0 < inner < outer, got {self.inner}, {self.outer}")

    def __call__(self, value: float | None, detected: bool = True) -> float:
        """The reward for the target variable ``value``; -1 when not detected or not a number."""
        if not detected or value is None or not math.isfinite(value):
            return -1.0
        distance = abs(value - self.goal)
        if distance <= self.inner:
            return 1.0
        if distance <= self.outer:
            return 0.0
        return -1.0


X_REWARD = RewardBands(goal=-0.25, inner=0.20, outer=0.50)
YAW_REWARD = RewardBands(goal=0.0, inner=0.20, outer=0.50)
