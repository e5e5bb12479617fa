"""The optimal-policy floor of mountain car: minimum-time value iteration on a fine grid.

T(s) = number of steps to reach the goal under the best action sequence. On an N × N grid over
[−1.2, 0.5] × [−0.07, 0.07], T(s) = min_a [1 + T̃(f(s, a))], with T̃ = 0 at the goal and bilinear
interpolation between grid nodes otherwise (Gauss–Seidel sweeps until no node changes by more
than ``tol``). The greedy policy of T̃ is then simulated on the exact continuous dynamics.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .mountain_car import MAX_STEPS, P_MAX, P_MIN, V_MAX, V_MIN, step

ACTS = np.array([-1.0, 0.0, 1.0])


@njit(cache=True)
def interp(Tgrid, p, v):
    """Bilinear interpolation of the grid function at (p, v)."""
    n_p, n_v = Tgrid.shape
    fp = (p - P_MIN) / (P_MAX - P_MIN) * (n_p - 1)
    fv = (v - V_MIN) / (V_MAX - V_MIN) * (n_v - 1)
    i = min(max(int(fp), 0), n_p - 2)
    j = min(max(int(fv), 0), n_v - 2)
    dp = fp - i
    dv = fv - j
    return (
        (1 - dp) * (1 - dv) * Tgrid[i, j]
        + dp * (1 - dv) * Tgrid[i + 1, j]
        + (1 - dp) * dv * Tgrid[i, j + 1]
        + dp * dv * Tgrid[i + 1, j + 1]
    )


@njit(cache=True)
def value_iteration(n, tol, max_sweeps):
    """Minimum-time values on an ``n`` × ``n`` grid; returns ``(T grid, sweeps used)``."""
    Tg = np.full((n, n), 0.0)
    ps = np.linspace(P_MIN, P_MAX, n)
    vs = np.linspace(V_MIN, V_MAX, n)
    sweeps = 0
    for _ in range(max_sweeps):
        sweeps += 1
        change = 0.0
        for i in range(n):
            for j in range(n):
                best = np.inf
                for k in range(3):
                    p2, v2, goal = step(ps[i], vs[j], ACTS[k])
                    c = 1.0 if goal else 1.0 + interp(Tg, p2, v2)
                    best = min(best, c)
                change = max(change, abs(best - Tg[i, j]))
                Tg[i, j] = best
        if change < tol:
            break
    return Tg, sweeps


@njit(cache=True)
def greedy_steps(Tg, starts):
    """Steps to goal (capped at 200) of the greedy policy of ``Tg`` from each start."""
    out = np.empty(starts.shape[0])
    for e in range(starts.shape[0]):
        p, v = starts[e, 0], starts[e, 1]
        t = 0
        while t < MAX_STEPS:
            best = np.inf
            bp, bv, bgoal = p, v, False
            for k in range(3):
                p2, v2, goal = step(p, v, ACTS[k])
                c = 1.0 if goal else 1.0 + interp(Tg, p2, v2)
                if c < best:
                    best, bp, bv, bgoal = c, p2, v2, goal
            p, v = bp, bv
            t += 1
            if bgoal:
                break
        out[e] = t
    return out


@njit(cache=True)
def greedy_actions(Tg, ps, vs):
    """Greedy action index (0: −1, 1: 0, 2: +1) on a grid of states, for policy maps."""
    out = np.empty((ps.shape[0], vs.shape[0]), dtype=np.int64)
    for i in range(ps.shape[0]):
        for j in range(vs.shape[0]):
            best = np.inf
            for k in range(3):
                p2, v2, goal = step(ps[i], vs[j], ACTS[k])
                c = 1.0 if goal else 1.0 + interp(Tg, p2, v2)
                if c < best:
                    best = c
                    out[i, j] = k
    return out
