"""The mountain-car task exactly as thesis §7.2.1, as compiled dynamics and a Gymnasium Env.

State: position p ∈ [−1.2, 0.5] and velocity v ∈ [−0.07, 0.07] (units per step). Actions
{−1, 0, +1}: reverse, none, forward thrust.

    v ← bound(v + 0.001·a − 0.0025·cos(3p)),  p ← bound(p + v)

v is reset to 0 when p hits the left bound; reaching p = 0.5 ends the episode. Reward −1 per step,
+1 on reaching the goal. Episodes start uniformly over the whole state space and are cut after
200 steps.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

P_MIN, P_MAX = -1.2, 0.5
V_MIN, V_MAX = -0.07, 0.07
MAX_STEPS = 200
ACTIONS = (-1.0, 0.0, 1.0)


@njit(cache=True)
def step(p: float, v: float, a: float) -> tuple[float, float, bool]:
    """One transition; returns ``(p', v', reached_goal)``."""
    v2 = v + 0.001 * a - 0.0025 * np.cos(3.0 * p)
    v2 = min(max(v2, V_MIN), V_MAX)
    p2 = p + v2
    if p2 < P_MIN:
        p2 = P_MIN
        v2 = 0.0
    if p2 >= P_MAX:
        return P_MAX, v2, True
    return p2, v2, False


def random_starts(n: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """``n`` start states ``(p, v)`` uniform over [−1.2, 0.5) × [−0.07, 0.07]."""
    p = rng.uniform(P_MIN, P_MAX, n)
    v = rng.uniform(V_MIN, V_MAX, n)
    return np.stack([p, v], axis=1)


try:  # gymnasium is optional
    import gymnasium as gym
    from gymnasium import spaces

    _EnvBase: Any = gym.Env
except ImportError:  # pragma: no cover - exercised only without gymnasium
    gym = None
    _EnvBase = object


class MountainCarEnv(_EnvBase):
    """Thesis mountain car with the Gymnasium ``Env`` API.

    Observation ``[p, v]`` (float64); action ``Discrete(3)`` meaning thrust {−1, 0, +1}.
    ``terminated`` on reaching the goal, ``truncated`` after ``max_steps`` steps.
    ``reset(options={"state": (p, v)})`` starts from a given state.
    """

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012

    def __init__(self, max_steps: int = MAX_STEPS):
        if gym is None:
            raise ImportError("MountainCarEnv needs gymnasium: pip install gymnasium")
        self.max_steps = int(max_steps)
        self.observation_space = spaces.Box(
            np.array([P_MIN, V_MIN]), np.array([P_MAX, V_MAX]), dtype=np.float64
        )
        self.action_space = spaces.Discrete(3)
        self._state = np.zeros(2)
        self._t = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float64], dict[str, Any]]:
        super().reset(seed=seed)
        if options and "state" in options:
            self._state = np.asarray(options["state"], dtype=np.float64).copy()
        else:
            self._state = random_starts(1, self.np_random)[0]
        self._t = 0
        return self._state.copy(), {}

    def step(self, action: int) -> tuple[NDArray[np.float64], float, bool, bool, dict[str, Any]]:
        if not self.action_space.contains(action):
            raise ValueError(f"action must be 0, 1 or 2, got {action!r}")
        p, v, goal = step(float(self._state[0]), float(self._state[1]), ACTIONS[int(action)])
        self._state = np.array([p, v])
        self._t += 1
        reward = 1.0 if goal else -1.0
        return self._state.copy(), reward, goal, (not goal) and self._t >= self.max_steps, {}
