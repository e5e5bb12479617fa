"""The SONQL learner for one degree of freedom: the four phases of §5.6 as separate calls.

Phase 1 ``assemble_sample`` and phase 2 ``update_database`` and phase 4 ``select_action`` are cheap
and belong to the control thread; phase 3 ``learn_step`` sweeps the database in resumable chunks
for a low-priority learning thread (§5.7, Fig. 5.6). All public methods take an internal lock, so
the two threads may call them concurrently.
"""

from __future__ import annotations

import threading

import numpy as np
import torch
from numpy.typing import ArrayLike, NDArray

from .config import SONQLConfig
from .database import LearningSample, SampleDatabase
from .kernels import best_action, q_values, sweep
from .network import Layout, QNetwork, init_params
from .normalization import Normalizer
from .simd import sweep_simd
from .simd_specialized import sweep_specialized, sweep_specialized_f32

SWEEPS = {"fused": sweep, "simd": sweep_simd, "specialized": sweep_specialized,
          "specialized_f32": sweep_specialized_f32}  # fmt: skip


class SONQL:
    """Semi-Online Neural-Q-learning (thesis Algorithm 3 + §5.4–§5.6).

    States, actions and rewards are given in their own units; normalization is internal.

    Args:
        config: the learner's parameters.
        params: optional initial flat weights (kernel layout); default: random (§5.3.3).
    """

    def __init__(self, config: SONQLConfig, params: NDArray[np.float64] | None = None):
        self.config = config
        self.state_norm = Normalizer(config.state_low, config.state_high)
        self.action_norm = Normalizer(*config.action_bounds())
        self.actions = config.action_matrix()
        self.actions_norm = np.ascontiguousarray(self.action_norm(self.actions))
        n_s, m = self.state_norm.size, self.actions.shape[1]
        self.layout = Layout(n_s + m, config.hidden)
        self.rng = np.random.default_rng(config.seed)
        self.params = (
            init_params(self.layout, config.init, self.rng)
            if params is None
            else np.array(params, dtype=np.float64)
        )
        if self.params.shape != (self.layout.n_params,):
            raise ValueError(f"expected {self.layout.n_params} weights, got {self.params.shape}")
        self.database = SampleDatabase(
            n_s, m, config.density, config.max_samples, config.reward_scale
        )
        self.lock = threading.RLock()
        self.updates = 0  # NQL iterations (network updates) done so far
        self.sweeps = 0  # completed database sweeps
        self._cursor = 0
        self._order = np.arange(0, dtype=np.int64)
        self._x = np.empty(n_s + m)
        self._y = np.empty(int(self.layout.aoff[-1]))
        self._prev_state: NDArray[np.float64] | None = None  # s_t (normalized)
        self._prev_action: NDArray[np.float64] | None = None  # a_t executed (normalized)
        self._prev_prev_action: NDArray[np.float64] | None = None  # a_{t-1}

    # -- phase 1 ---------------------------------------------------------------------------
    def assemble_sample(
        self, state: ArrayLike, reward: float, terminal: bool = False
    ) -> LearningSample | None:
        """Phase 1: build (s_t, a_t, r_{t+1}, s_{t+1}) from the new observation ``state``.

        Uses the previous state and the action recorded for it (see :meth:`record_action`).
        With ``use_previous_action`` the action is a_{t−1} instead (§7.1.4). Returns ``None`` on
        the first observation of an episode. After a terminal observation the episode is reset.
        """
        with self.lock:
            s2 = self.state_norm(state).astype(np.float64)
            action = (
                self._prev_prev_action if self.config.use_previous_action else self._prev_action
            )
            sample = None
            if self._prev_state is not None and action is not None:
                sample = LearningSample(self._prev_state, action, float(reward), s2, bool(terminal))
            if terminal:
                self.reset_episode()
            else:
                self._prev_state = s2
                self._prev_prev_action = self._prev_action
                self._prev_action = None
            return sample

    def record_action(self, action: ArrayLike) -> None:
        """Record the action really executed from the last observed state (off-policy, §5.6)."""
        with self.lock:
            self._prev_action = self.action_norm(np.atleast_1d(action)).astype(np.float64)

    def reset_episode(self) -> None:
        """Forget the last state and actions (a new episode starts; no sample links across)."""
        with self.lock:
            self._prev_state = self._prev_action = self._prev_prev_action = None

    # -- phase 2 ---------------------------------------------------------------------------
    def update_database(self, sample: LearningSample | None, group: int = 0) -> None:
        """Phase 2: add ``sample`` with the density replacement rule (no-op for ``None``), which
        removes only samples of the same ``group`` (see :class:`.database.SampleDatabase`)."""
        if sample is None:
            return
        with self.lock:
            self._cursor = self.database.add(sample, self._cursor, group)

    # -- phase 3 ---------------------------------------------------------------------------
    def _new_order(self) -> None:
        n = len(self.database)
        if self.config.sweep_order == "shuffled":
            self._order = self.rng.permutation(n).astype(np.int64)
        elif self.config.sweep_order == "newest_first":
            self._order = np.arange(n - 1, -1, -1, dtype=np.int64)
        else:
            self._order = np.arange(n, dtype=np.int64)

    def learn_step(self, max_samples: int | None = None) -> int:
        """Phase 3, resumable: update the network with up to ``max_samples`` database samples.

        Continues the current sweep where the last call stopped; a sweep ends when every
        sample in the database (including ones added meanwhile, in insertion order) has been
        used once. Returns the number of network updates done (0 if the database is empty).
        """
        with self.lock:
            n = len(self.database)
            if n == 0:
                return 0
            if self._cursor == 0 or self._order.size != n:
                self._new_order()
            order = self._order
            stop = n if max_samples is None else min(n, self._cursor + int(max_samples))
            db = self.database
            SWEEPS[self.config.kernel](
                self.params, self.layout.sizes, self.layout.woff, self.layout.aoff,
                db.S, db.A, db.R, db.S2, db.T, order, self._cursor, stop,
                self.actions_norm, self.config.alpha, self.config.gamma,
            )  # fmt: skip
            done = stop - self._cursor
            self.updates += done
            self._cursor = stop
            if stop >= n:
                self._cursor = 0
                self.sweeps += 1
            return done

    def learn_sweep(self) -> int:
        """Phase 3 in one call: finish the current sweep of the database."""
        return self.learn_step(None)

    # -- phase 4 ---------------------------------------------------------------------------
    def q_values(self, state: ArrayLike) -> NDArray[np.float64]:
        """Q(state, a) for every action of the discretized set (in the set's order)."""
        with self.lock:
            out = np.empty(self.actions.shape[0])
            s = self.state_norm(state).astype(np.float64)
            q_values(self.params, self.layout.sizes, self.layout.woff, self.layout.aoff, s,
                     self.actions_norm, out)  # fmt: skip
            return out

    def greedy_action(self, state: ArrayLike) -> NDArray[np.float64]:
        """The action maximizing Q(state, ·) over the discretized set (its own units)."""
        with self.lock:
            s = self.state_norm(state).astype(np.float64)
            lay = self.layout
            k, _ = best_action(
                self.params, lay.sizes, lay.woff, lay.aoff, s, self.actions_norm, self._x, self._y
            )
            return self.actions[k].copy()

    def value(self, state: ArrayLike) -> float:
        """V(state) = max_a Q(state, a)."""
        return float(self.q_values(state).max())

    def select_action(
        self,
        state: ArrayLike,
        epsilon: float | None = None,
        allowed: NDArray[np.bool_] | None = None,
    ) -> NDArray[np.float64]:
        """Phase 4: ε-greedy action for ``state``; it is recorded as the executed action.

        ``allowed``: a mask over the discretized set (:attr:`actions`) restricting this choice
        (random and greedy) to a subset, e.g. smaller actions in some states; learning still
        bootstraps on the maximum over the whole set. Call :meth:`record_action` afterwards if
        another system executes a different action.
        """
        eps = self.config.epsilon if epsilon is None else float(epsilon)
        if not 0.0 <= eps <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {eps}")
        with self.lock:
            if allowed is None:
                if self.rng.random() < eps:
                    a = self.actions[self.rng.integers(self.actions.shape[0])].copy()
                else:
                    a = self.greedy_action(state)
            else:
                subset = np.flatnonzero(allowed)
                if allowed.shape != (self.actions.shape[0],) or subset.size == 0:
                    raise ValueError(
                        f"select_action: allowed must be a non-empty mask of "
                        f"{self.actions.shape[0]} actions, got shape {allowed.shape} "
                        f"with {subset.size} set"
                    )
                if self.rng.random() < eps:
                    k = subset[self.rng.integers(subset.size)]
                else:
                    k = subset[int(np.argmax(self.q_values(state)[subset]))]
                a = self.actions[k].copy()
            self.record_action(a)
            return a

    # -- all phases ------------------------------------------------------------------------
    def step(self, state: ArrayLike, reward: float, terminal: bool = False) -> NDArray[np.float64]:
        """One SONQL iteration in sequence: phases 1–4 with a full database sweep.

        Returns the next action (meaningless after a terminal state; the episode is reset).
        """
        self.update_database(self.assemble_sample(state, reward, terminal))
        self.learn_sweep()
        action = self.select_action(state)
        if terminal:
            self.reset_episode()
        return action

    def network(self, dtype: torch.dtype = torch.float64) -> QNetwork:
        """A torch copy of the current network (normalized inputs; see :attr:`state_norm`)."""
        with self.lock:
            net = QNetwork(self.layout.sizes[0], self.config.hidden, dtype=dtype)
            net.load_flat(self.params)
            return net
