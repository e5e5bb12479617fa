"""Affine normalization of bounded variables to [−1, 1] (§5.3.3)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray


class Normalizer:
    """Maps each component of a vector from ``[low, high]`` to ``[−1, 1]``.

    Args:
        low: lower bound of each component, in the variable's own units.
        high: upper bound of each component; must exceed ``low``.
    """

    def __init__(self, low: Sequence[float] | ArrayLike, high: Sequence[float] | ArrayLike):
        lo = np.atleast_1d(np.asarray(low, dtype=np.float64))
        hi = np.atleast_1d(np.asarray(high, dtype=np.float64))
        if lo.shape != hi.shape or lo.ndim != 1 or lo.size == 0:
            raise ValueError(f"bounds must be two equal-length vectors, got {lo} and {hi}")
        if not np.all(np.isfinite(lo)) or not np.all(np.isfinite(hi)) or np.any(hi <= lo):
            raise ValueError(
                f"each upper bound must be finite and above its lower bound: {lo} {hi}"
            )
        self.low = lo
        self.high = hi
        self._mid = 0.5 * (hi + lo)
        self._half = 0.5 * (hi - lo)

    @property
    def size(self) -> int:
        """Number of components."""
        return int(self.low.size)

    def __call__(self, value: ArrayLike) -> NDArray[np.float64]:
        """Normalize ``value`` (shape ``(..., size)``) to [−1, 1] (not clipped)."""
        return (np.asarray(value, dtype=np.float64) - self._mid) / self._half

    def inverse(self, value: ArrayLike) -> NDArray[np.float64]:
        """Map normalized values back to the variable's units."""
        return np.asarray(value, dtype=np.float64) * self._half + self._mid
