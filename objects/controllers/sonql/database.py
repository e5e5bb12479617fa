"""The learning-sample database of SONQL (§5.4, Fig. 5.4).

A sample is (s_t, a_t, r_{t+1}, s_{t+1}, terminal), stored normalized. A new sample removes every
stored sample whose (s, a, r) vector is closer than the density parameter t (Euclidean distance,
states and actions in [−1, 1], reward divided by ``reward_scale``); the new sample is always kept.
Stored samples keep their insertion order, the newest last. Each sample may carry a group
(default 0): the replacement rule then acts within a group only (a new sample never removes one
of another group); with one group it is the thesis's rule.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .kernels import db_insert_grouped


@dataclass(frozen=True)
class LearningSample:
    """One learning sample, normalized: states and actions in [−1, 1]."""

    state: NDArray[np.float64]
    action: NDArray[np.float64]
    reward: float
    next_state: NDArray[np.float64]
    terminal: bool


class SampleDatabase:
    """Density-controlled store of learning samples.

    Args:
        n_state: state dimensions.
        n_action: action dimensions.
        density: the density parameter t (≥ 0), a distance in the normalized (s, a, r) space.
        max_samples: optional hard cap; when full, the oldest sample is dropped.
        reward_scale: divisor applied to rewards inside the distance.
        capacity: initial array capacity (grows by doubling).
    """

    def __init__(
        self,
        n_state: int,
        n_action: int,
        density: float,
        max_samples: int | None = None,
        reward_scale: float = 1.0,
        capacity: int = 1024,
    ):
        if density < 0 or not np.isfinite(density):
            raise ValueError(f"density t must be a non-negative number, got {density}")
        if max_samples is not None and max_samples < 1:
            raise ValueError(f"max_samples must be at least 1, got {max_samples}")
        self.density = float(density)
        self.max_samples = max_samples
        self.reward_scale = float(reward_scale)
        self.n = 0
        self.S = np.zeros((capacity, n_state))
        self.A = np.zeros((capacity, n_action))
        self.R = np.zeros(capacity)
        self.S2 = np.zeros((capacity, n_state))
        self.T = np.zeros(capacity, dtype=np.bool_)
        self.G = np.zeros(capacity, dtype=np.int64)

    def __len__(self) -> int:
        return self.n

    def _grow(self) -> None:
        cap = 2 * self.S.shape[0]
        for name in ("S", "A", "R", "S2", "T", "G"):
            old = getattr(self, name)
            new = np.zeros((cap, *old.shape[1:]), dtype=old.dtype)
            new[: self.n] = old[: self.n]
            setattr(self, name, new)

    def add(self, sample: LearningSample, cursor: int = 0, group: int = 0) -> int:
        """Insert ``sample`` by the replacement rule, within ``group``.

        ``cursor`` is the position of the next sample of an unfinished sweep; the returned value
        is that position after the removals (the caller's sweep resumes there).
        """
        if self.n + 1 >= self.S.shape[0]:
            self._grow()
        r = float(sample.reward) / self.reward_scale
        s, a = np.asarray(sample.state, np.float64), np.asarray(sample.action, np.float64)
        s2, terminal = np.asarray(sample.next_state, np.float64), bool(sample.terminal)
        self.n, cursor = db_insert_grouped(
            self.S, self.A, self.R, self.S2, self.T, self.G, self.n,
            s, a, r, s2, terminal, int(group), self.density, cursor,
        )  # fmt: skip
        if self.max_samples is not None and self.n > self.max_samples:
            drop = self.n - self.max_samples
            for name in ("S", "A", "R", "S2", "T", "G"):
                arr = getattr(self, name)
                arr[: self.max_samples] = arr[drop : self.n].copy()
            self.n = self.max_samples
            cursor = max(0, cursor - drop)
        return cursor

    def rewards(self) -> NDArray[np.float64]:
        """Stored rewards in their original units."""
        return self.R[: self.n] * self.reward_scale

    def sample(self, k: int) -> LearningSample:
        """The ``k``-th stored sample (oldest is 0); reward in original units."""
        if not 0 <= k < self.n:
            raise IndexError(f"sample {k} out of range 0..{self.n - 1}")
        return LearningSample(
            self.S[k].copy(), self.A[k].copy(), float(self.R[k] * self.reward_scale),
            self.S2[k].copy(), bool(self.T[k]),
        )  # fmt: skip

    def state_dict(self) -> dict[str, NDArray]:
        """Arrays for saving (trimmed to the stored samples)."""
        n = self.n
        return {
            "db_S": self.S[:n].copy(), "db_A": self.A[:n].copy(), "db_R": self.R[:n].copy(),
            "db_S2": self.S2[:n].copy(), "db_T": self.T[:n].copy(), "db_G": self.G[:n].copy(),
        }  # fmt: skip

    def load_state_dict(self, data: dict[str, NDArray]) -> None:
        """Restore the samples saved by :meth:`state_dict`."""
        n = int(data["db_R"].shape[0])
        while self.S.shape[0] <= n:
            self._grow()
        self.S[:n], self.A[:n], self.R[:n] = data["db_S"], data["db_A"], data["db_R"]
        self.S2[:n], self.T[:n] = data["db_S2"], data["db_T"]
        self.G[:n] = data.get("db_G", 0)  # files saved before groups: one group
        self.n = n
