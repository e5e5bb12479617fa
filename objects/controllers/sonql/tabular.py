"""Tabular Q-learning (thesis Algorithm 2), the baseline of §7.2.2, on a uniform state grid."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray


@njit(cache=True)
def grid_index(state, low, high, bins):
    """Flat cell index of ``state`` on a uniform grid (values outside are clamped)."""
    idx = 0
    for i in range(state.shape[0]):
        k = int((state[i] - low[i]) / (high[i] - low[i]) * bins[i])
        k = min(max(k, 0), bins[i] - 1)
        idx = idx * bins[i] + k
    return idx


@njit(cache=True)
def q_update(Q, s, a, r, s2, terminal, alpha, gamma):
    """Q(s,a) ← Q(s,a) + α·(r + γ·max_a' Q(s',a') − Q(s,a)); no bootstrap if terminal.

    ``s`` and ``s2`` are cell indices, ``a`` an action index. Returns the TD error.
    """
    target = r
    if not terminal:
        target += gamma * np.max(Q[s2])
    err = target - Q[s, a]
    Q[s, a] += alpha * err
    return err


class TabularQ:
    """Q-learning on a grid of ``bins`` cells per state variable with discrete actions.

    Args:
        low, high: state bounds (own units).
        bins: cells per state variable (thesis: 180 × 150).
        n_actions: number of discrete actions.
        alpha, gamma, epsilon: learning rate, discount, exploration probability.
        seed: seed of the random initial table (uniform [0, 1)) and of the ε choices.
    """

    def __init__(
        self,
        low: Sequence[float],
        high: Sequence[float],
        bins: Sequence[int],
        n_actions: int,
        alpha: float = 0.5,
        gamma: float = 0.95,
        epsilon: float = 0.3,
        seed: int | None = None,
    ):
        if n_actions < 1:
            raise ValueError("the action set is empty: n_actions must be at least 1")
        if not 0.0 <= epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {epsilon}")
        if not 0.0 < alpha <= 1.0:
            raise ValueError(f"alpha must be in (0, 1], got {alpha}")
        if not 0.0 <= gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1], got {gamma}")
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        self.bins = np.asarray(bins, dtype=np.int64)
        self.alpha, self.gamma, self.epsilon = float(alpha), float(gamma), float(epsilon)
        self.rng = np.random.default_rng(seed)
        self.Q = self.rng.random((int(np.prod(self.bins)), int(n_actions)))

    def cell(self, state: ArrayLike) -> int:
        """Grid cell of a state."""
        return int(grid_index(np.asarray(state, np.float64), self.low, self.high, self.bins))

    def update(self, s: ArrayLike, a: int, r: float, s2: ArrayLike, terminal: bool) -> float:
        """One Q-learning update for the transition (s, a, r, s'); returns the TD error."""
        return float(
            q_update(self.Q, self.cell(s), int(a), float(r), self.cell(s2), bool(terminal),
                     self.alpha, self.gamma)
        )  # fmt: skip

    def greedy(self, s: ArrayLike) -> int:
        """Index of the greedy action in state ``s``."""
        return int(np.argmax(self.Q[self.cell(s)]))

    def select(self, s: ArrayLike) -> int:
        """ε-greedy action index."""
        if self.rng.random() < self.epsilon:
            return int(self.rng.integers(self.Q.shape[1]))
        return self.greedy(s)

    def values(self) -> NDArray[np.float64]:
        """V = max_a Q on the grid, shape ``bins``."""
        return self.Q.max(axis=1).reshape(tuple(self.bins))
