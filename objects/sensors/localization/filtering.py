"""Savitzky–Golay filtering of the pose and the six velocities in {R} (thesis §6.3.3).

A causal first-order SG filter smooths the position and orientation (tank frame {T}); the same
filter with the first derivative gives their rates, which are then expressed in the robot frame
{R}: ``(u, v, w) = R_TRᵀ · d(x, y, z)/dt`` and the body rates ``(p, q, r)`` from the Euler-angle
rates. Yaw is unwrapped before filtering so that ±π is not a jump.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from objects.sensors.savgol import CausalSavitzkyGolay
from simulator.frames import rotation_tank_from_robot, wrap_angle

__all__ = ["PoseFilter", "body_rates", "velocity_in_robot_frame"]


def body_rates(euler: NDArray[np.float64], euler_rates: NDArray[np.float64]) -> NDArray:
    """Body angular rates ``(p, q, r)`` [rad/s] from ZYX Euler angles and their rates."""
    roll, pitch, _ = euler
    d_roll, d_pitch, d_yaw = euler_rates
    sf, cf = math.sin(roll), math.cos(roll)
    st, ct = math.sin(pitch), math.cos(pitch)
    return np.array(
        [d_roll - st * d_yaw, cf * d_pitch + sf * ct * d_yaw, -sf * d_pitch + cf * ct * d_yaw]
    )


def velocity_in_robot_frame(pose: NDArray[np.float64], rates: NDArray[np.float64]) -> NDArray:
    """ν = (u, v, w, p, q, r) in {R} from η = (x, y, z, φ, θ, ψ) in {T} and dη/dt."""
    r_tr = rotation_tank_from_robot(*pose[3:6])
    return np.concatenate([r_tr.T @ rates[:3], body_rates(pose[3:6], rates[3:6])])


class PoseFilter:
    """Online SG filter of robot poses: filtered η in {T} and ν in {R}."""

    def __init__(self, window: int = 5, period_s: float = 0.08, max_gap: float = 2.5) -> None:
        self._sg = CausalSavitzkyGolay(6, window=window, period_s=period_s, max_gap=max_gap)
        self._last_yaw: float | None = None

    def reset(self) -> None:
        """Forget the history."""
        self._sg.reset()
        self._last_yaw = None

    def update(self, t_s: float, pose: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
        """Add a raw pose η at ``t_s`` [s]; return ``(filtered η, ν in {R})``."""
        eta = np.asarray(pose, dtype=np.float64).copy()
        if len(self._sg) == 0:
            self._last_yaw = None
        if self._last_yaw is not None:
            eta[5] = self._last_yaw + wrap_angle(eta[5] - self._last_yaw)
        self._last_yaw = float(eta[5])
        smooth, rates = self._sg.update(t_s, eta)
        smooth[5] = wrap_angle(smooth[5])
        return smooth, velocity_in_robot_frame(smooth, rates)
