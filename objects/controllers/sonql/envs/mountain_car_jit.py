"""Compiled learning loops and greedy evaluations on mountain car (benchmark side of §7.2).

These run whole stretches of learning iterations inside numba, reusing the library's kernels
(`db_insert`, `nql_update_fused`, `q_update`), so a benchmark trial has no per-step Python overhead.
Normalization is fixed to the task: p ↦ (p + 0.35)/0.85, v ↦ v/0.07, a ∈ {−1, 0, 1} as is.
RNG: numba's own generator, seeded with :func:`seed`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..kernels import best_action, db_insert, forward, nql_update_fused
from ..simd import forward_packed, pack, packed_layout, unpack, update_packed
from ..tabular import grid_index, q_update
from .mountain_car import MAX_STEPS, P_MAX, P_MIN, V_MAX, V_MIN, step

P_MID = 0.5 * (P_MIN + P_MAX)
P_HALF = 0.5 * (P_MAX - P_MIN)
ACTS = np.array([-1.0, 0.0, 1.0])

ORDER_INSERTION = 0
ORDER_NEWEST_FIRST = 1
ORDER_SHUFFLED = 2


@njit(cache=True)
def seed(value):
    """Seed numba's random generator (the one the loops below use)."""
    np.random.seed(value)


@njit(cache=True)
def _norm(p, v, out):
    out[0] = (p - P_MID) / P_HALF
    out[1] = v / V_MAX


@njit(cache=True)
def _random_start():
    return np.random.uniform(P_MIN, P_MAX), np.random.uniform(V_MIN, V_MAX)


@njit(cache=True)
def _sweep_order(order, n, order_mode):
    """Phase 3's sample order in ``order[:n]``: insertion, newest first or shuffled."""
    if order_mode == ORDER_SHUFFLED:
        order[:n] = np.random.permutation(n)
    elif order_mode == ORDER_NEWEST_FIRST:
        for k in range(n):
            order[k] = n - 1 - k
    else:
        for k in range(n):
            order[k] = k


@njit(cache=True)
def sonql_run_fused(
    params, sizes, woff, aoff, S, A, R, S2, T, n, env, n_iter,
    alpha, gamma, epsilon, density, max_samples, order_mode,
):  # fmt: skip
    """:func:`sonql_run` with the earlier fused kernel (``nql_update_fused``, libm φ).

    Kept to retrace the runs made before the SIMD kernel (same results bit for bit).

    ``env`` = [p, v, steps in episode, pending action index] (−1: none yet), updated in place.
    Returns ``(n samples, network updates done)``. Arrays need capacity > n + 1.
    """
    acts = np.empty((3, 1))
    for k in range(3):
        acts[k, 0] = ACTS[k]
    s = np.empty(2)
    s2 = np.empty(2)
    a = np.empty(1)
    x = np.empty(sizes[0])
    y = np.empty(aoff[-1])
    Y = np.zeros((aoff[-1], 4))
    delta = np.empty(aoff[-1])
    order = np.arange(S.shape[0])
    updates = 0
    for _ in range(n_iter):
        p, v, t = env[0], env[1], env[2]
        _norm(p, v, s)
        # phase 4 of the previous iteration (or the episode's first action)
        if np.random.random() < epsilon:
            ai = np.random.randint(3)
        else:
            ai, _q = best_action(params, sizes, woff, aoff, s, acts, x, y)
        p2, v2, goal = step(p, v, ACTS[ai])
        _norm(p2, v2, s2)
        r = 1.0 if goal else -1.0
        a[0] = ACTS[ai]
        # phase 1-2
        n, _c = db_insert(S, A, R, S2, T, n, s, a, r, s2, goal, density, 0)
        if max_samples > 0 and n > max_samples:
            drop = n - max_samples
            for k in range(max_samples):
                S[k] = S[k + drop]
                A[k] = A[k + drop]
                R[k] = R[k + drop]
                S2[k] = S2[k + drop]
                T[k] = T[k + drop]
            n = max_samples
        # phase 3
        _sweep_order(order, n, order_mode)
        for k in range(n):
            idx = order[k]
            nql_update_fused(params, sizes, woff, aoff, S[idx], A[idx], R[idx], S2[idx], T[idx],
                             acts, alpha, gamma, Y, delta)  # fmt: skip
        updates += n
        t += 1
        if goal or t >= MAX_STEPS:
            p2, v2 = _random_start()
            t = 0
        env[0], env[1], env[2] = p2, v2, t
    return n, updates


@njit(cache=True)
def _drop_oldest(S, A, R, S2, T, n, max_samples):
    drop = n - max_samples
    for k in range(max_samples):
        S[k] = S[k + drop]
        A[k] = A[k + drop]
        R[k] = R[k + drop]
        S2[k] = S2[k + drop]
        T[k] = T[k + drop]


@njit(cache=True)
def _greedy_packed(WT, sizes, P, wt_off, yoff, out_off, Y, q, s):
    """Index of the first action with the largest Q(s, a) on the packed network (3 actions)."""
    for k in range(3):
        Y[k * 3] = s[0]
        Y[k * 3 + 1] = s[1]
        Y[k * 3 + 2] = ACTS[k]
    forward_packed(WT, sizes, P, wt_off, yoff, out_off, Y, 3, q)
    best = 0
    for k in range(1, 3):
        if q[k] > q[best]:
            best = k
    return best


@njit(cache=True)
def sonql_run(
    params, sizes, woff, aoff, S, A, R, S2, T, n, env, n_iter,
    alpha, gamma, epsilon, density, max_samples, order_mode,
):  # fmt: skip
    """Run ``n_iter`` SONQL iterations: step, database update, full sweep, ε-greedy action.

    ``env`` = [p, v, steps in episode, pending action index] (−1: none yet), updated in place.
    Returns ``(n samples, network updates done)``. Arrays need capacity > n + 1. The network
    is packed once per call (:mod:`..simd`) and unpacked into ``params`` at the end.
    """
    acts = np.empty((3, 1))
    for k in range(3):
        acts[k, 0] = ACTS[k]
    s = np.empty(2)
    s2 = np.empty(2)
    a = np.empty(1)
    P, wt_off, w_off, yoff, out_off, n_wt, n_w, n_y = packed_layout(sizes, 4)
    WT = np.empty(n_wt)
    W = np.empty(n_w)
    pack(params, sizes, woff, P, wt_off, w_off, out_off, WT, W)
    Y = np.zeros(n_y)
    delta = np.zeros(n_y)
    g = np.zeros(n_y)
    q = np.zeros(4)
    order = np.arange(S.shape[0])
    updates = 0
    for _ in range(n_iter):
        p, v, t = env[0], env[1], env[2]
        _norm(p, v, s)
        # phase 4 of the previous iteration (or the episode's first action)
        if np.random.random() < epsilon:
            ai = np.random.randint(3)
        else:
            ai = _greedy_packed(WT, sizes, P, wt_off, yoff, out_off, Y, q, s)
        p2, v2, goal = step(p, v, ACTS[ai])
        _norm(p2, v2, s2)
        r = 1.0 if goal else -1.0
        a[0] = ACTS[ai]
        # phase 1-2
        n, _c = db_insert(S, A, R, S2, T, n, s, a, r, s2, goal, density, 0)
        if max_samples > 0 and n > max_samples:
            _drop_oldest(S, A, R, S2, T, n, max_samples)
            n = max_samples
        # phase 3
        _sweep_order(order, n, order_mode)
        for k in range(n):
            idx = order[k]
            update_packed(WT, W, sizes, P, wt_off, w_off, yoff, out_off, Y, S[idx], A[idx],
                          R[idx], S2[idx], T[idx], acts, alpha, gamma, delta, g, q)  # fmt: skip
        updates += n
        t += 1
        if goal or t >= MAX_STEPS:
            p2, v2 = _random_start()
            t = 0
        env[0], env[1], env[2] = p2, v2, t
    unpack(WT, sizes, woff, P, wt_off, out_off, params)
    return n, updates


@njit(cache=True)
def sonql_greedy_steps_packed(params, sizes, woff, starts):
    """:func:`sonql_greedy_steps` on the packed network (φ of :mod:`..simd`; a few ulp from
    ``tanh``, so a greedy choice can differ only where two Q values tie to ~10⁻¹⁵)."""
    P, wt_off, w_off, yoff, out_off, n_wt, n_w, n_y = packed_layout(sizes, 4)
    WT = np.empty(n_wt)
    W = np.empty(n_w)
    pack(params, sizes, woff, P, wt_off, w_off, out_off, WT, W)
    Y = np.zeros(n_y)
    q = np.zeros(4)
    s = np.empty(2)
    out = np.empty(starts.shape[0])
    for e in range(starts.shape[0]):
        p, v = starts[e, 0], starts[e, 1]
        t = 0
        while t < MAX_STEPS:
            _norm(p, v, s)
            ai = _greedy_packed(WT, sizes, P, wt_off, yoff, out_off, Y, q, s)
            p, v, goal = step(p, v, ACTS[ai])
            t += 1
            if goal:
                break
        out[e] = t
    return out


@njit(cache=True)
def sonql_greedy_steps(params, sizes, woff, aoff, starts):
    """Steps to goal (capped at 200) of the network's greedy policy from each start state."""
    acts = np.empty((3, 1))
    for k in range(3):
        acts[k, 0] = ACTS[k]
    s = np.empty(2)
    x = np.empty(sizes[0])
    y = np.empty(aoff[-1])
    out = np.empty(starts.shape[0])
    for e in range(starts.shape[0]):
        p, v = starts[e, 0], starts[e, 1]
        t = 0
        while t < MAX_STEPS:
            _norm(p, v, s)
            ai, _q = best_action(params, sizes, woff, aoff, s, acts, x, y)
            p, v, goal = step(p, v, ACTS[ai])
            t += 1
            if goal:
                break
        out[e] = t
    return out


@njit(cache=True)
def tabular_run(Q, low, high, bins, env, n_iter, alpha, gamma, epsilon):
    """Run ``n_iter`` tabular Q-learning iterations; ``env`` = [p, v, steps] in place."""
    s = np.empty(2)
    for _ in range(n_iter):
        p, v, t = env[0], env[1], env[2]
        s[0], s[1] = p, v
        c = grid_index(s, low, high, bins)
        ai = np.random.randint(3) if np.random.random() < epsilon else np.argmax(Q[c])
        p2, v2, goal = step(p, v, ACTS[ai])
        s[0], s[1] = p2, v2
        c2 = grid_index(s, low, high, bins)
        q_update(Q, c, ai, 1.0 if goal else -1.0, c2, goal, alpha, gamma)
        t += 1
        if goal or t >= MAX_STEPS:
            p2, v2 = _random_start()
            t = 0
        env[0], env[1], env[2] = p2, v2, t


@njit(cache=True)
def tabular_greedy_steps(Q, low, high, bins, starts):
    """Steps to goal (capped at 200) of the table's greedy policy from each start state."""
    s = np.empty(2)
    out = np.empty(starts.shape[0])
    for e in range(starts.shape[0]):
        p, v = starts[e, 0], starts[e, 1]
        t = 0
        while t < MAX_STEPS:
            s[0], s[1] = p, v
            ai = np.argmax(Q[grid_index(s, low, high, bins)])
            p, v, goal = step(p, v, ACTS[ai])
            t += 1
            if goal:
                break
        out[e] = t
    return out


@njit(cache=True)
def fixed_policy_steps(kind, starts):
    """Steps to goal of a fixed policy: 0 always forward, 1 a = sign(v), 2 uniform random."""
    out = np.empty(starts.shape[0])
    for e in range(starts.shape[0]):
        p, v = starts[e, 0], starts[e, 1]
        t = 0
        while t < MAX_STEPS:
            if kind == 0:
                a = 1.0
            elif kind == 1:
                a = 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)
            else:
                a = ACTS[np.random.randint(3)]
            p, v, goal = step(p, v, a)
            t += 1
            if goal:
                break
        out[e] = t
    return out


@njit(cache=True)
def sonql_maps(params, sizes, woff, aoff, ps, vs):
    """Greedy action index and V(s) = max_a Q(s, a) of the network on a (p, v) grid."""
    acts = np.empty((3, 1))
    for k in range(3):
        acts[k, 0] = ACTS[k]
    s = np.empty(2)
    x = np.empty(sizes[0])
    y = np.empty(aoff[-1])
    act = np.empty((ps.shape[0], vs.shape[0]), dtype=np.int64)
    val = np.empty((ps.shape[0], vs.shape[0]))
    for i in range(ps.shape[0]):
        for j in range(vs.shape[0]):
            _norm(ps[i], vs[j], s)
            k, q = best_action(params, sizes, woff, aoff, s, acts, x, y)
            act[i, j] = k
            val[i, j] = q
    return act, val


@njit(cache=True)
def ensemble_greedy_steps(stack, sizes, woff, aoff, starts):
    """Steps to goal of the greedy policy of the mean Q over the networks in ``stack`` (K, P)."""
    s = np.empty(2)
    x = np.empty(sizes[0])
    y = np.empty(aoff[-1])
    out = np.empty(starts.shape[0])
    for e in range(starts.shape[0]):
        p, v = starts[e, 0], starts[e, 1]
        t = 0
        while t < MAX_STEPS:
            _norm(p, v, s)
            x[0], x[1] = s[0], s[1]
            best, best_q = 0, -np.inf
            for k in range(3):
                x[2] = ACTS[k]
                q = 0.0
                for m in range(stack.shape[0]):
                    q += forward(stack[m], sizes, woff, aoff, x, y)
                if q > best_q:
                    best, best_q = k, q
            p, v, goal = step(p, v, ACTS[best])
            t += 1
            if goal:
                break
        out[e] = t
    return out
