"""URIS rigid-body dynamics in Fossen's form, integrated with fixed-step RK4.

    M ν̇ + C(ν_r) ν_r + D(ν_r) ν_r + g(η) = τ,      η̇ = J(η) ν

* ``η = (x, y, z, φ, θ, ψ)`` pose in {T}, ``ν = (u, v, w, p, q, r)`` velocity in {R}
  (:mod:`simulator.frames`); ``ν_r = ν − ν_c`` is the velocity relative to the water current.
* ``M = M_RB + M_A``: rigid body about the centre of buoyancy (the hull's centre, origin of
  {R}) with the centre of gravity ``BG`` below it, plus diagonal added mass.
* ``C(ν)`` from ``M`` by the standard skew-symmetric construction (Fossen 2011, Thm 3.2), so
  it holds both rigid-body and added-mass Coriolis terms and keeps energy.
* ``D(ν) = diag(D_l) + diag(D_q)·|ν|``: linear plus quadratic damping.
* ``g(η)``: weight and buoyancy; BG > 0 makes roll and pitch passively stable.

All six DOF are simulated; only surge, heave, pitch and yaw are actuated (thrusters).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from simulator._dynamics_kernel import rk4_step
from simulator.params import HullParams, WaterParams

__all__ = ["HullDynamics", "skew"]


def skew(a: NDArray) -> NDArray:
    """The cross-product matrix ``S(a)`` with ``S(a) b = a × b``."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


class HullDynamics:
    """The 6-DOF model: state derivative and one RK4 step.

    The state is the 12-vector ``x = (η, ν)``. ``tau`` is the 6-vector of generalized forces
    in {R} (``X, Y, Z`` [N], ``K, M, N`` [N·m]), held constant over a step.
    """

    def __init__(self, hull: HullParams, water: WaterParams) -> None:
        self.hull, self.water = hull, water
        m = hull.mass_kg
        r_g = np.array([0.0, 0.0, hull.cg_below_cb_m])
        m_rb = np.zeros((6, 6))
        m_rb[:3, :3] = m * np.eye(3)
        m_rb[:3, 3:] = -m * skew(r_g)
        m_rb[3:, :3] = m * skew(r_g)
        # inertia about the CG given, moved to the origin (parallel axis theorem)
        m_rb[3:, 3:] = np.diag(hull.inertia_kg_m2) - m * skew(r_g) @ skew(r_g)
        m_a = np.diag([*hull.added_mass_kg, *hull.added_inertia_kg_m2])
        self.mass_matrix = m_rb + m_a
        self._m_inv = np.linalg.inv(self.mass_matrix)
        self._d_lin = np.array(hull.linear_damping, dtype=np.float64)
        self._d_quad = np.array(hull.quadratic_damping, dtype=np.float64)
        self.weight_n = m * water.gravity_m_s2
        self.buoyancy_n = self.weight_n + hull.buoyancy_excess_n
        self._zg = hull.cg_below_cb_m
        self._current_t = np.array(water.current_m_s, dtype=float)

    def coriolis(self, nu: NDArray) -> NDArray:
        """``C(ν)`` (6×6) from the full mass matrix."""
        m = self.mass_matrix
        a = m[:3, :3] @ nu[:3] + m[:3, 3:] @ nu[3:]
        b = m[3:, :3] @ nu[:3] + m[3:, 3:] @ nu[3:]
        c = np.zeros((6, 6))
        c[:3, 3:] = -skew(a)
        c[3:, :3] = -skew(a)
        c[3:, 3:] = -skew(b)
        return c

    def restoring(self, eta: NDArray) -> NDArray:
        """``g(η)``: weight at the CG (BG below the origin) and buoyancy at the origin."""
        phi, theta = eta[3], eta[4]
        cf, sf, ct, st = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
        w, b, zgw = self.weight_n, self.buoyancy_n, self._zg * self.weight_n
        return np.array(
            [(w - b) * st, -(w - b) * ct * sf, -(w - b) * ct * cf, zgw * ct * sf, zgw * st, 0.0]
        )

    def derivative(self, x: NDArray, tau: NDArray) -> NDArray:
        """``ẋ = (η̇, ν̇)`` for state ``x`` (12,) and forces ``tau`` (6,)."""
        eta, nu = x[:6], x[6:]
        phi, theta, psi = eta[3], eta[4], eta[5]
        cf, sf = math.cos(phi), math.sin(phi)
        ct, st = math.cos(theta), math.sin(theta)
        cp, sp = math.cos(psi), math.sin(psi)
        r_tr = np.array(
            [
                [cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * st * cf],
                [sp * ct, cp * cf + sp * st * sf, -cp * sf + sp * st * cf],
                [-st, ct * sf, ct * cf],
            ]
        )
        ct_safe = ct if abs(ct) > 1e-6 else math.copysign(1e-6, ct)
        tt = st / ct_safe
        t_ang = np.array(
            [[1.0, sf * tt, cf * tt], [0.0, cf, -sf], [0.0, sf / ct_safe, cf / ct_safe]]
        )
        nu_r = nu.copy()
        if self._current_t.any():
            nu_r[:3] -= r_tr.T @ self._current_t
        damping = (self._d_lin + self._d_quad * np.abs(nu_r)) * nu_r
        rhs = tau - self.coriolis(nu_r) @ nu_r - damping - self.restoring(eta)
        out = np.empty(12)
        out[:3] = r_tr @ nu[:3]
        out[3:6] = t_ang @ nu[3:]
        out[6:] = self._m_inv @ rhs
        return out

    def step(self, x: NDArray, tau: NDArray, dt_s: float) -> NDArray:
        """One classical RK4 step of ``dt_s`` [s], ``tau`` held constant; returns the new state.

        Runs the compiled kernel (:mod:`simulator._dynamics_kernel`); :meth:`step_reference`
        is the same step on :meth:`derivative` (numpy).
        """
        return rk4_step(
            np.ascontiguousarray(x, dtype=np.float64),
            np.ascontiguousarray(tau, dtype=np.float64),
            dt_s,
            self.mass_matrix,
            self._m_inv,
            self._d_lin,
            self._d_quad,
            self.weight_n,
            self.buoyancy_n,
            self._zg * self.weight_n,
            self._current_t,
        )

    def step_reference(self, x: NDArray, tau: NDArray, dt_s: float) -> NDArray:
        """:meth:`step` in plain numpy (the reference the kernel is tested against)."""
        k1 = self.derivative(x, tau)
        k2 = self.derivative(x + 0.5 * dt_s * k1, tau)
        k3 = self.derivative(x + 0.5 * dt_s * k2, tau)
        k4 = self.derivative(x + dt_s * k3, tau)
        new = x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        new[5] = (new[5] + math.pi) % (2.0 * math.pi) - math.pi
        return new
