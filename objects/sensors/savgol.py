"""Causal first-order Savitzky–Golay filters (thesis §6.2.3, §6.3.3).

A first-order Savitzky–Golay filter fits a straight line to the last ``window`` samples (oldest
first) and evaluates it, or its slope, at the newest sample. The coefficients come from
``scipy.signal.savgol_coeffs(N, 1, deriv=d, delta=dt, pos=N-1, use='dot')``: ``pos=N-1`` makes the
filter causal and ``use='dot'`` keeps the oldest-first order.

The derivative is in effect the slope at the window centre: it lags the true derivative by
``(N-1)·dt/2`` (0.16 s for N = 5 at 12.5 Hz).
"""

from __future__ import annotations

from collections import deque

import numpy as np
from numpy.typing import NDArray
from scipy.signal import savgol_coeffs

__all__ = ["CausalSavitzkyGolay", "causal_coefficients"]


def causal_coefficients(
    window: int, period_s: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Smoothing and derivative coefficients of a causal first-order SG filter.

    Returns ``(smooth, deriv)``; dot them with the last ``window`` samples, oldest first. ``deriv``
    is in units of 1/s (``period_s`` is the sample period [s]).
    """
    if window < 2:
        raise ValueError(f"window must be >= 2, got {window}")
    smooth = savgol_coeffs(window, 1, deriv=0, pos=window - 1, use="dot")
    deriv = savgol_coeffs(window, 1, deriv=1, delta=period_s, pos=window - 1, use="dot")
    return np.asarray(smooth, dtype=np.float64), np.asarray(deriv, dtype=np.float64)


class CausalSavitzkyGolay:
    """Online causal first-order SG filter of a vector signal with uniform sampling.

    Feed one sample per period with :meth:`update`. A gap longer than ``max_gap`` periods, or an
    explicit :meth:`reset`, empties the history. Until the window is full the filter uses the
    coefficients of the shorter window it has (at least two samples for a derivative).
    """

    def __init__(self, dim: int, window: int = 5, period_s: float = 0.08, max_gap: float = 1.5):
        self.dim = dim
        self.window = window
        self.period_s = period_s
        self.max_gap = max_gap
        self._coeffs = {n: causal_coefficients(n, period_s) for n in range(2, window + 1)}
        self._samples: deque[NDArray[np.float64]] = deque(maxlen=window)
        self._last_t: float | None = None

    def reset(self) -> None:
        """Forget the history."""
        self._samples.clear()
        self._last_t = None

    def __len__(self) -> int:
        return len(self._samples)

    def update(
        self, t_s: float, value: NDArray[np.float64]
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Add the sample taken at ``t_s`` [s]; return ``(smoothed, derivative [1/s])``.

        With a single sample in the history the smoothed value is the sample and the derivative
        is zero.
        """
        x = np.asarray(value, dtype=np.float64).reshape(self.dim)
        if self._last_t is not None and t_s - self._last_t > self.max_gap * self.period_s:
            self.reset()
        self._last_t = t_s
        self._samples.append(x.copy())
        n = len(self._samples)
        if n < 2:
            return x.copy(), np.zeros(self.dim)
        smooth_c, deriv_c = self._coeffs[n]
        stack = np.stack(self._samples)  # (n, dim), oldest first
        return smooth_c @ stack, deriv_c @ stack
