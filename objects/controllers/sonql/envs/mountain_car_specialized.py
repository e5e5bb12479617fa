"""The mountain-car learning loop of :mod:`.mountain_car_jit` on the specialized kernels.

:func:`sonql_run_specialized` returns a compiled loop with the signature and the semantics of
:func:`.mountain_car_jit.sonql_run` (same random-number calls in the same order), whose network
update and greedy choice are those of :mod:`..simd_specialized`. With ``"specialized"`` (float64)
it retraces ``sonql_run`` bit for bit (test); with ``"specialized_f32"`` the network lives in
float32 during each call and ``params`` receives the float32 weights at the end.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from numba import njit

from ..kernels import db_insert
from ..simd_specialized import (
    DTYPES,
    PackedShape,
    greedy_action,
    nql_update,
    pack,
    shape_of,
    unpack,
)
from .mountain_car import MAX_STEPS, step
from .mountain_car_jit import ACTS, _drop_oldest, _norm, _random_start, _sweep_order

SIZES = np.array([3, 15, 15, 1])  # the thesis network, 2 state inputs + 1 action


def sonql_run_specialized(kernel: str, sizes: np.ndarray = SIZES) -> Any:
    """The compiled ``sonql_run`` of ``kernel`` ("specialized" or "specialized_f32")."""
    return _loop(shape_of(np.asarray(sizes), 2, 3, kernel))


@functools.cache
def _loop(shape: PackedShape) -> Any:
    C, dt, n_net, n_work = shape.constants, DTYPES[shape.dtype], shape.n_net, shape.n_work

    @njit(cache=True)
    def sonql_run(
        params, sizes, woff, aoff, S, A, R, S2, T, n, env, n_iter,
        alpha, gamma, epsilon, density, max_samples, order_mode,
    ):  # fmt: skip
        """:func:`.mountain_car_jit.sonql_run` on the specialized kernel (``sizes``, ``aoff``
        unused: the shape is compiled in)."""
        acts = np.empty((3, 1))
        for k in range(3):
            acts[k, 0] = ACTS[k]
        s = np.empty((1, 2))
        s2 = np.empty(2)
        a = np.empty(1)
        net = np.empty(n_net, dtype=dt)
        work = np.zeros(n_work, dtype=dt)
        pack(params, woff, net, C)
        order = np.arange(S.shape[0])
        updates = 0
        for _ in range(n_iter):
            p, v, t = env[0], env[1], env[2]
            _norm(p, v, s[0])
            # phase 4 of the previous iteration (or the episode's first action)
            if np.random.random() < epsilon:
                ai = np.random.randint(3)
            else:
                ai = greedy_action(net, work, s, acts, C, dt)
            p2, v2, goal = step(p, v, ACTS[ai])
            _norm(p2, v2, s2)
            r = 1.0 if goal else -1.0
            a[0] = ACTS[ai]
            # phase 1-2
            n, _c = db_insert(S, A, R, S2, T, n, s[0], a, r, s2, goal, density, 0)
            if max_samples > 0 and n > max_samples:
                _drop_oldest(S, A, R, S2, T, n, max_samples)
                n = max_samples
            # phase 3
            _sweep_order(order, n, order_mode)
            for k in range(n):
                nql_update(net, work, S, A, R, S2, T, order[k], acts, alpha, gamma, C, dt)
            updates += n
            t += 1
            if goal or t >= MAX_STEPS:
                p2, v2 = _random_start()
                t = 0
            env[0], env[1], env[2] = p2, v2, t
        unpack(net, woff, params, C)
        return n, updates

    return sonql_run


def sonql_greedy_steps_specialized(sizes: np.ndarray = SIZES) -> Any:
    """The compiled ``f(params, woff, starts)`` → steps to goal of the greedy policy from each
    start (capped at 200): :func:`.mountain_car_jit.sonql_greedy_steps_packed` on the float64
    specialized forward pass (the same Q values to the bit, so the same steps; faster)."""
    return _greedy_steps(shape_of(np.asarray(sizes), 2, 3, "specialized"))


@functools.cache
def _greedy_steps(shape: PackedShape) -> Any:
    C, dt, n_net, n_work = shape.constants, DTYPES[shape.dtype], shape.n_net, shape.n_work

    @njit(cache=True)
    def greedy_steps(params, woff, starts):
        acts = np.empty((3, 1))
        for k in range(3):
            acts[k, 0] = ACTS[k]
        net = np.empty(n_net, dtype=dt)
        work = np.zeros(n_work, dtype=dt)
        pack(params, woff, net, C)
        s = np.empty((1, 2))
        out = np.empty(starts.shape[0])
        for e in range(starts.shape[0]):
            p, v = starts[e, 0], starts[e, 1]
            t = 0
            while t < MAX_STEPS:
                _norm(p, v, s[0])
                ai = greedy_action(net, work, s, acts, C, dt)
                p, v, goal = step(p, v, ACTS[ai])
                t += 1
                if goal:
                    break
            out[e] = t
        return out

    return greedy_steps
