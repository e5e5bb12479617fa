"""Camera pose from dots with known tank positions, in the thesis's two phases (§6.3.3).

Inputs are, per dot ``i``, the ratios ``V_i = (ᶜX_i/ᶜZ_i, ᶜY_i/ᶜZ_i)`` (eq. 6.5; from the pixel by
the camera model eq. 6.1–6.2) and the dot's position ``ᵀP_i`` in the tank frame {T} [m].

Phase 1 (eq. 6.6–6.10): Levenberg–Marquardt on ``(ᵀZ_C, φ, θ)``. For every pair ``(i, j)`` the
squared distance computed in {C} must equal the one in {T} (eq. 6.6); with ``ᶜX = ᶜZ V_x``,
``ᶜY = ᶜZ V_y`` (eq. 6.7) this is eq. 6.8, whose ``ᶜZ_i`` follow from the unknowns by eq. 6.9/6.10.
The residual of a pair is the left side of eq. 6.8 minus ``D_ij`` [m²].

Phase 2 (eq. 6.11–6.16): with ``ᶜZ_i`` known, each dot gives two equations linear in
``(cos ψ, sin ψ, ᵀX_C, ᵀY_C)`` (eq. 6.13–6.16), solved by linear least squares (eq. 6.12); yaw is
``atan2(sin ψ, cos ψ)``.

Angles are the ZYX Euler angles of ``R_TC = Rz(ψ) Ry(θ) Rx(φ)`` (eq. 6.4), in radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simulator.frames import rotation_tank_from_robot

__all__ = [
    "CameraPose",
    "camera_depths",
    "estimate_pose",
    "pair_indices",
    "phase1_depth_roll_pitch",
    "phase2_xy_yaw",
    "reprojection_rms",
]


@dataclass(frozen=True)
class CameraPose:
    """Pose of the camera frame {C} in the tank frame {T}."""

    position_m: NDArray[np.float64]  # (ᵀX_C, ᵀY_C, ᵀZ_C) [m]
    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    iterations: int = 0  # LM iterations of phase 1
    converged: bool = True

    @property
    def rotation(self) -> NDArray[np.float64]:
        """``R_TC`` (3×3), {C} vectors into {T}."""
        return rotation_tank_from_robot(self.roll_rad, self.pitch_rad, self.yaw_rad)

    def as_vector(self) -> NDArray[np.float64]:
        """``(x, y, z, φ, θ, ψ)`` [m, rad]."""
        return np.array([*self.position_m, self.roll_rad, self.pitch_rad, self.yaw_rad])


def pair_indices(n: int, max_pairs: int = 600) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Index pairs ``(i, j)``, ``i < j``, used by phase 1: all of them up to ``max_pairs``.

    With more dots, a deterministic, evenly spread subset is kept (long and short baselines alike).
    """
    ii, jj = np.triu_indices(n, k=1)
    if len(ii) > max_pairs:
        keep = np.linspace(0, len(ii) - 1, max_pairs).round().astype(np.intp)
        ii, jj = ii[keep], jj[keep]
    return ii, jj


def _denominators(v: NDArray, roll: float, pitch: float) -> tuple[NDArray, NDArray, NDArray]:
    """Denominator g of eq. 6.9/6.10 and its derivatives by roll and pitch."""
    sf, cf = np.sin(roll), np.cos(roll)
    st, ct = np.sin(pitch), np.cos(pitch)
    vx, vy = v[:, 0], v[:, 1]
    g = -st * vx + ct * sf * vy + ct * cf
    dg_droll = ct * cf * vy - ct * sf
    dg_dpitch = -ct * vx - st * sf * vy - st * cf
    return g, dg_droll, dg_dpitch


def _initial_depth(v: NDArray, zt: NDArray, ii: NDArray, jj: NDArray, d2: NDArray) -> float:
    """``ᵀZ_C`` of the level camera that best fits eq. 6.8 (closed form), for a starting point."""
    w = np.column_stack([v, np.ones(len(v))])
    dw2 = np.sum((w[ii] - w[jj]) ** 2, axis=1)
    h2 = float(np.sum(d2 * dw2) / max(np.sum(dw2 * dw2), 1e-12))
    return float(np.mean(zt)) - np.sqrt(max(h2, 0.0))


def phase1_depth_roll_pitch(
    v: NDArray[np.float64],
    points_t: NDArray[np.float64],
    initial: tuple[float, float, float] | None = None,
    max_iterations: int = 30,
    max_pairs: int = 600,
) -> tuple[float, float, float, int, bool]:
    """Levenberg–Marquardt fit of ``(ᵀZ_C [m], φ [rad], θ [rad])`` to eq. 6.8 over dot pairs.

    Returns ``(z, roll, pitch, iterations, converged)``. ``initial`` defaults to a level camera at
    the closed-form best depth.
    """
    n = len(v)
    if n < 3:
        raise ValueError(f"phase 1 needs at least 3 dots, got {n}")
    ii, jj = pair_indices(n, max_pairs)
    d2 = np.sum((points_t[ii] - points_t[jj]) ** 2, axis=1)  # D_ij, eq. 6.6 right side [m²]
    a = np.sum(v * v, axis=1) + 1.0
    b = np.sum(v[ii] * v[jj], axis=1) + 1.0
    zt = points_t[:, 2]

    def residuals(params: NDArray) -> tuple[NDArray, NDArray]:
        z_c, roll, pitch = params
        g, dg_r, dg_p = _denominators(v, roll, pitch)
        h = zt - z_c
        cz = h / g  # eq. 6.9 / 6.10
        dcz = np.column_stack([-1.0 / g, -cz / g * dg_r, -cz / g * dg_p])  # ∂ᶜZ/∂(z, φ, θ)
        czi, czj = cz[ii], cz[jj]
        res = czi**2 * a[ii] + czj**2 * a[jj] - 2.0 * czi * czj * b - d2  # eq. 6.8
        dri = 2.0 * czi * a[ii] - 2.0 * czj * b
        drj = 2.0 * czj * a[jj] - 2.0 * czi * b
        jac = dri[:, None] * dcz[ii] + drj[:, None] * dcz[jj]
        return res, jac

    params = np.array(initial if initial is not None else (_initial_depth(v, zt, ii, jj, d2), 0, 0))
    res, jac = residuals(params)
    cost = float(res @ res)
    damping = 1e-3
    converged = False
    iteration = 0
    for iteration in range(1, max_iterations + 1):  # noqa: B007
        jtj = jac.T @ jac
        grad = jac.T @ res
        step = np.linalg.solve(jtj + damping * np.diag(np.diag(jtj) + 1e-12), -grad)
        trial = params + step
        new_res, new_jac = residuals(trial)
        new_cost = float(new_res @ new_res)
        if new_cost < cost:
            params, res, jac = trial, new_res, new_jac
            small = cost - new_cost <= 1e-12 * max(cost, 1e-30) or np.max(np.abs(step)) < 1e-10
            cost = new_cost
            damping = max(damping / 10.0, 1e-12)
            if small:
                converged = True
                break
        else:
            damping *= 10.0
            if damping > 1e8:
                converged = True  # no further decrease possible: at the minimum
                break
    return float(params[0]), float(params[1]), float(params[2]), iteration, converged


def camera_depths(
    v: NDArray[np.float64], points_t: NDArray[np.float64], z_c: float, roll: float, pitch: float
) -> NDArray[np.float64]:
    """``ᶜZ_i`` of every dot (eq. 6.9) [m]."""
    g, _, _ = _denominators(v, roll, pitch)
    return (points_t[:, 2] - z_c) / g


def phase2_xy_yaw(
    v: NDArray[np.float64], points_t: NDArray[np.float64], z_c: float, roll: float, pitch: float
) -> tuple[float, float, float]:
    """Linear least squares (eq. 6.12, 6.15–6.16) for ``(ᵀX_C [m], ᵀY_C [m], ψ [rad])``."""
    cz = camera_depths(v, points_t, z_c, roll, pitch)
    cx, cy = cz * v[:, 0], cz * v[:, 1]
    sf, cf = np.sin(roll), np.cos(roll)
    st, ct = np.sin(pitch), np.cos(pitch)
    qx = ct * cx + st * sf * cy + st * cf * cz  # first column of eq. 6.16, odd rows
    qy = cf * cy - sf * cz
    n = len(v)
    h = np.zeros((2 * n, 4))
    h[0::2, 0], h[0::2, 1], h[0::2, 2] = qx, -qy, 1.0
    h[1::2, 0], h[1::2, 1], h[1::2, 3] = qy, qx, 1.0
    y = np.empty(2 * n)
    y[0::2], y[1::2] = points_t[:, 0], points_t[:, 1]
    theta, *_ = np.linalg.lstsq(h, y, rcond=None)  # = (HᵀH)⁻¹Hᵀy, eq. 6.12
    c_yaw, s_yaw, x_c, y_c = theta
    return float(x_c), float(y_c), float(np.arctan2(s_yaw, c_yaw))


def estimate_pose(
    v: NDArray[np.float64],
    points_t: NDArray[np.float64],
    initial: tuple[float, float, float] | None = None,
) -> CameraPose:
    """Both phases: the camera pose in {T} from ratios ``v`` (n, 2) and dot positions (n, 3)."""
    v = np.asarray(v, dtype=np.float64)
    points_t = np.asarray(points_t, dtype=np.float64)
    z_c, roll, pitch, iterations, converged = phase1_depth_roll_pitch(v, points_t, initial)
    x_c, y_c, yaw = phase2_xy_yaw(v, points_t, z_c, roll, pitch)
    return CameraPose(np.array([x_c, y_c, z_c]), roll, pitch, yaw, iterations, converged)


def reprojection_rms(pose: CameraPose, v: NDArray[np.float64], points_t: NDArray) -> float:
    """RMS distance between observed ratios and the dots reprojected by ``pose`` (unitless)."""
    pc = (np.asarray(points_t) - pose.position_m) @ pose.rotation  # = R_TCᵀ (P − t), rows
    proj = pc[:, :2] / pc[:, 2:3]
    return float(np.sqrt(np.mean(np.sum((proj - v) ** 2, axis=1))))
