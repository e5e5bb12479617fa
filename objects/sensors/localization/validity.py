"""Validity of an estimate: the plausibility gate against jumps, with self-recovery (§6.3.4).

An estimate that moved farther from the last valid one than the vehicle can move in the elapsed
time (the shadow mode, a wrong mark or tracking slip) is marked invalid. The gate re-opens by itself
when ``recovery_frames`` consecutive candidate estimates agree with one another, or when the last
valid estimate is older than ``max_age_s`` (there is nothing to compare with).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simulator.frames import wrap_angle

__all__ = ["JumpGate", "ValidityConfig"]


@dataclass(frozen=True)
class ValidityConfig:
    """Limits of the plausibility checks."""

    min_dots: int = 6  # dots needed in the image (thesis: the main lines need 6)
    min_pose_dots: int = 4  # whole (not cut) dots needed for the pose (thesis: at least 3)
    max_reprojection_px: float = 2.0  # RMS reprojection error of a valid pose [px]
    min_dot_coverage: float = 0.6  # dots used / dots expected in view at that altitude
    max_speed_m_s: float = 1.0  # faster apparent motion is a jump [m/s]
    max_rate_rad_s: float = 2.0  # faster apparent rotation is a jump [rad/s]
    position_tolerance_m: float = 0.03  # allowance on top of the speed limit [m]
    angle_tolerance_rad: float = 0.06  # allowance on top of the rate limit [rad]
    recovery_frames: int = 3  # consecutive consistent candidates that re-open the gate
    max_age_s: float = 1.0  # older valid estimates are not compared with [s]


def _plausible(a: NDArray, b: NDArray, dt: float, cfg: ValidityConfig) -> bool:
    dp = float(np.linalg.norm(a[:3] - b[:3]))
    da = max(abs(wrap_angle(float(x))) for x in a[3:6] - b[3:6])
    return (
        dp <= cfg.max_speed_m_s * dt + cfg.position_tolerance_m
        and da <= cfg.max_rate_rad_s * dt + cfg.angle_tolerance_rad
    )


class JumpGate:
    """Accepts or rejects raw robot poses η (x, y, z, φ, θ, ψ) in time order."""

    def __init__(self, config: ValidityConfig) -> None:
        self.config = config
        self._last: tuple[float, NDArray] | None = None
        self._chain: list[tuple[float, NDArray]] = []

    def reset(self) -> None:
        """Forget the last valid estimate."""
        self._last = None
        self._chain.clear()

    def check(self, t_s: float, eta: NDArray[np.float64]) -> bool:
        """Whether ``eta`` at ``t_s`` [s] is plausible; updates the gate's state."""
        cfg = self.config
        if self._last is None or t_s - self._last[0] > cfg.max_age_s:
            self._accept(t_s, eta)
            return True
        if _plausible(eta, self._last[1], t_s - self._last[0], cfg):
            self._accept(t_s, eta)
            return True
        if self._chain and not _plausible(eta, self._chain[-1][1], t_s - self._chain[-1][0], cfg):
            self._chain.clear()
        self._chain.append((t_s, eta.copy()))
        if len(self._chain) >= cfg.recovery_frames:
            self._accept(t_s, eta)
            return True
        return False

    @property
    def recovered(self) -> bool:
        """Whether the last accepted estimate re-opened the gate after a jump."""
        return self._recovered

    _recovered = False

    def _accept(self, t_s: float, eta: NDArray) -> None:
        self._recovered = len(self._chain) >= self.config.recovery_frames
        self._last = (t_s, eta.copy())
        self._chain.clear()
