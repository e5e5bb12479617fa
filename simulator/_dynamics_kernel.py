"""Numba version of :meth:`simulator.dynamics.HullDynamics.derivative` and its RK4 step.

Same equations as the numpy reference in :mod:`simulator.dynamics` (a test checks they agree);
about 30× faster, which makes headless runs (learning experiments) hundreds of times faster
than real time.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["rk4_step"]


@numba.njit(cache=True)
def _derivative(
    x: np.ndarray,
    tau: np.ndarray,
    m: np.ndarray,  # (6, 6) mass matrix
    m_inv: np.ndarray,
    d_lin: np.ndarray,
    d_quad: np.ndarray,
    weight: float,
    buoyancy: float,
    zg_weight: float,
    current_t: np.ndarray,  # (3,)
    out: np.ndarray,
) -> None:
    phi, theta, psi = x[3], x[4], x[5]
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    r = np.empty((3, 3))
    r[0, 0], r[0, 1], r[0, 2] = cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * st * cf
    r[1, 0], r[1, 1], r[1, 2] = sp * ct, cp * cf + sp * st * sf, -cp * sf + sp * st * cf
    r[2, 0], r[2, 1], r[2, 2] = -st, ct * sf, ct * cf
    ct_safe = ct if abs(ct) > 1e-6 else math.copysign(1e-6, ct)
    tt = st / ct_safe
    nu = x[6:]
    nu_r = nu.copy()
    for i in range(3):
        nu_r[i] -= r[0, i] * current_t[0] + r[1, i] * current_t[1] + r[2, i] * current_t[2]
    # a = M11 ν1 + M12 ν2, b = M21 ν1 + M22 ν2 (of the relative velocity)
    mv = m @ nu_r
    a0, a1, a2, b0, b1, b2 = mv[0], mv[1], mv[2], mv[3], mv[4], mv[5]
    v0, v1, v2, w0, w1, w2 = nu_r[0], nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5]
    # C(ν)ν = [ -S(a) ω ; -S(a) v - S(b) ω ] = [ a × ... ] written out: -S(a)ω = ω × a
    c0 = w1 * a2 - w2 * a1
    c1 = w2 * a0 - w0 * a2
    c2 = w0 * a1 - w1 * a0
    c3 = (v1 * a2 - v2 * a1) + (w1 * b2 - w2 * b1)
    c4 = (v2 * a0 - v0 * a2) + (w2 * b0 - w0 * b2)
    c5 = (v0 * a1 - v1 * a0) + (w0 * b1 - w1 * b0)
    cor = (c0, c1, c2, c3, c4, c5)
    wb = weight - buoyancy
    g = (wb * st, -wb * ct * sf, -wb * ct * cf, zg_weight * ct * sf, zg_weight * st, 0.0)
    rhs = np.empty(6)
    for i in range(6):
        damp = (d_lin[i] + d_quad[i] * abs(nu_r[i])) * nu_r[i]
        rhs[i] = tau[i] - cor[i] - damp - g[i]
    out[0] = r[0, 0] * nu[0] + r[0, 1] * nu[1] + r[0, 2] * nu[2]
    out[1] = r[1, 0] * nu[0] + r[1, 1] * nu[1] + r[1, 2] * nu[2]
    out[2] = r[2, 0] * nu[0] + r[2, 1] * nu[1] + r[2, 2] * nu[2]
    out[3] = nu[3] + sf * tt * nu[4] + cf * tt * nu[5]
    out[4] = cf * nu[4] - sf * nu[5]
    out[5] = sf / ct_safe * nu[4] + cf / ct_safe * nu[5]
    acc = m_inv @ rhs
    for i in range(6):
        out[6 + i] = acc[i]


@numba.njit(cache=True)
def rk4_step(
    x: np.ndarray,
    tau: np.ndarray,
    dt: float,
    m: np.ndarray,
    m_inv: np.ndarray,
    d_lin: np.ndarray,
    d_quad: np.ndarray,
    weight: float,
    buoyancy: float,
    zg_weight: float,
    current_t: np.ndarray,
) -> np.ndarray:
    """One RK4 step of ``dt`` [s] with ``tau`` held; returns the new state (yaw wrapped)."""
    k1, k2, k3, k4 = np.empty(12), np.empty(12), np.empty(12), np.empty(12)
    args = (m, m_inv, d_lin, d_quad, weight, buoyancy, zg_weight, current_t)
    _derivative(x, tau, *args, k1)
    _derivative(x + 0.5 * dt * k1, tau, *args, k2)
    _derivative(x + 0.5 * dt * k2, tau, *args, k3)
    _derivative(x + dt * k3, tau, *args, k4)
    new = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    new[5] = (new[5] + math.pi) % (2.0 * math.pi) - math.pi
    return new
