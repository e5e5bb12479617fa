"""Velocity of the normalized target position (thesis §6.2.3).

A causal first-order Savitzky–Golay filter with the first derivative gives df/dt [1/s] from the
sequence of f = (f_x, f_y, f_z). The history is emptied when the target is lost, so a derivative
never spans a gap.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from objects.sensors.savgol import CausalSavitzkyGolay

__all__ = ["VelocityFilter"]


class VelocityFilter:
    """df/dt of the normalized position by a causal first-order SG derivative."""

    def __init__(self, window: int = 5, period_s: float = 0.08) -> None:
        self._sg = CausalSavitzkyGolay(3, window=window, period_s=period_s)

    def update(self, t_s: float, f: NDArray[np.float64]) -> NDArray[np.float64]:
        """Add the position measured at ``t_s`` [s]; return df/dt [1/s] (zeros on the first one)."""
        _, deriv = self._sg.update(t_s, f)
        return deriv

    def reset(self) -> None:
        """Forget the history (target lost)."""
        self._sg.reset()
