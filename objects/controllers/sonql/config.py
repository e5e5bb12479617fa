"""Parameters of one SONQL learner (one degree of freedom), validated on construction."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

InitMode = Literal["bounded", "lecun"]
SweepOrder = Literal["insertion", "newest_first", "shuffled"]
Kernel = Literal["fused", "simd", "specialized", "specialized_f32"]
KERNELS = ("fused", "simd", "specialized", "specialized_f32")


@dataclass(frozen=True)
class SONQLConfig:
    """Configuration of a SONQL learner.

    Attributes:
        state_low, state_high: bounds of each state variable (its own units); used to normalize
            the network inputs to [−1, 1].
        actions: the discretized action set, one row per action (its own units); a flat list is a
            one-dimensional action. The greedy search and the ε-random choice use these rows.
        action_low, action_high: bounds used to normalize actions; default: min/max of ``actions``.
        hidden: neurons of each hidden layer (thesis mountain car: (15, 15)).
        alpha: back-propagation learning rate α (thesis: 0.0001).
        gamma: discount factor γ in [0, 1] (thesis: 0.95).
        epsilon: probability of a uniformly random action in ε-greedy selection, in [0, 1].
        density: database density parameter t ≥ 0, a Euclidean distance in the normalized
            (s, a, r) space; 0 keeps every sample that differs at all.
        max_samples: optional hard cap on the database size (oldest samples dropped first);
            ``1`` gives the thesis's "no database" ablation (learn only the current sample).
        reward_scale: rewards are divided by this before they enter the (s, a, r) distance.
        use_previous_action: learn the transition s_t → s_{t+1} with a_{t−1} (§7.1.4).
        init: ``"bounded"``: uniform weights whose bound keeps every hidden local field in
            [−1, 1] for any input in range (§5.3.3); ``"lecun"``: uniform with variance 1/fan-in.
        sweep_order: order of the samples in each database sweep.
        seed: seed of the weight initialization and of the ε-greedy choices.
        kernel: compiled sweep of phase 3: ``"fused"`` (:func:`.kernels.sweep`, libm φ) or
            ``"simd"`` (:func:`.simd.sweep_simd`, the same rule on a packed network, φ without
            libm; equal to float rounding and faster) or ``"specialized"``
            (:mod:`.simd_specialized`: the SIMD kernel compiled for one network shape, bitwise
            equal to ``"simd"`` and faster; two hidden layers only) or ``"specialized_f32"``
            (the same in float32 with 8-wide vectors: float32 rounding, fastest).
    """

    state_low: Sequence[float]
    state_high: Sequence[float]
    actions: Sequence[float] | Sequence[Sequence[float]]
    action_low: Sequence[float] | None = None
    action_high: Sequence[float] | None = None
    hidden: tuple[int, ...] = (15, 15)
    alpha: float = 1e-4
    gamma: float = 0.95
    epsilon: float = 0.3
    density: float = 0.09
    max_samples: int | None = None
    reward_scale: float = 1.0
    use_previous_action: bool = False
    init: InitMode = "lecun"
    sweep_order: SweepOrder = "insertion"
    seed: int | None = None
    kernel: Kernel = "fused"

    def __post_init__(self) -> None:
        def tup(x: object) -> object:
            return tuple(tup(e) for e in x) if isinstance(x, list | tuple) else float(x)  # type: ignore[arg-type]

        for name in ("state_low", "state_high", "actions", "action_low", "action_high"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, tup(list(np.asarray(value, float).tolist())))
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))
        acts = self.action_matrix()
        if acts.shape[0] == 0:
            raise ValueError("the action set is empty: give at least one action")
        if not np.all(np.isfinite(acts)):
            raise ValueError("actions must be finite numbers")
        if len(self.state_low) != len(self.state_high) or len(self.state_low) == 0:
            raise ValueError("state_low and state_high must be non-empty and of equal length")
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValueError(f"epsilon must be in [0, 1], got {self.epsilon}")
        if not 0.0 <= self.gamma <= 1.0:
            raise ValueError(f"gamma must be in [0, 1], got {self.gamma}")
        if not (self.alpha > 0.0 and np.isfinite(self.alpha)):
            raise ValueError(f"alpha must be a positive number, got {self.alpha}")
        if not (self.density >= 0.0 and np.isfinite(self.density)):
            raise ValueError(f"density t must be a non-negative number, got {self.density}")
        if self.max_samples is not None and self.max_samples < 1:
            raise ValueError(f"max_samples must be at least 1, got {self.max_samples}")
        if not self.hidden or any(int(h) < 1 for h in self.hidden):
            raise ValueError(f"hidden must list at least one layer of ≥ 1 neuron: {self.hidden}")
        if not self.reward_scale > 0.0:
            raise ValueError(f"reward_scale must be positive, got {self.reward_scale}")
        if self.init not in ("bounded", "lecun"):
            raise ValueError(f"unknown init mode {self.init!r}")
        if self.sweep_order not in ("insertion", "newest_first", "shuffled"):
            raise ValueError(f"unknown sweep order {self.sweep_order!r}")
        if self.kernel not in KERNELS:
            raise ValueError(f"unknown kernel {self.kernel!r}: use one of {', '.join(KERNELS)}")
        if self.kernel.startswith("specialized") and len(self.hidden) != 2:
            raise ValueError(
                f"kernel {self.kernel!r} needs two hidden layers, got hidden={self.hidden}"
            )

    def action_matrix(self) -> np.ndarray:
        """The action set as a float64 matrix of shape (k actions, m dimensions)."""
        acts = np.asarray(self.actions, dtype=np.float64)
        if acts.ndim == 1:
            acts = acts[:, None]
        if acts.ndim != 2:
            raise ValueError("actions must be a list of numbers or of equal-length vectors")
        return acts

    def action_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(low, high) used to normalize actions; widened if all actions share a value."""
        acts = self.action_matrix()
        lo = acts.min(axis=0) if self.action_low is None else np.asarray(self.action_low, float)
        hi = acts.max(axis=0) if self.action_high is None else np.asarray(self.action_high, float)
        hi = np.where(hi > lo, hi, lo + 2.0)
        return np.atleast_1d(lo), np.atleast_1d(hi)
