"""The SIMD kernel's parts: exp and φ without libm, weight packing, agent option, mountain-car loop.

Its sweep against the plain kernel and torch autograd: test_network.py (parametrized by kernel).
"""

from __future__ import annotations

import numpy as np
import pytest

from objects.controllers.sonql import SONQLConfig
from objects.controllers.sonql.envs import mountain_car_jit as J
from objects.controllers.sonql.envs.mountain_car import random_starts
from objects.controllers.sonql.kernels import PHI_A, PHI_B
from objects.controllers.sonql.network import Layout, init_params
from objects.controllers.sonql.simd import (
    exp_nonpos,
    pack,
    packed_layout,
    phi_simd,
    unpack,
)


def test_exp_within_two_ulp_of_libm() -> None:
    near = -np.random.default_rng(0).uniform(0, 60, 20_000)
    wide = -np.random.default_rng(1).uniform(0, 700, 5_000)
    x = np.concatenate([near, wide, [0.0, -1e-300]])
    got = np.array([exp_nonpos(v) for v in x])
    ref = np.exp(x)
    assert np.all(np.abs(got - ref) <= 2 * np.spacing(ref))
    assert exp_nonpos(0.0) == 1.0


def test_phi_matches_tanh_to_rounding() -> None:
    v = np.random.default_rng(2).uniform(-40, 40, 20_000)
    got = np.array([phi_simd(x) for x in v])
    np.testing.assert_allclose(got, PHI_A * np.tanh(PHI_B * v), rtol=0, atol=5e-16)
    assert phi_simd(0.0) == 0.0
    assert phi_simd(1e3) == PHI_A and phi_simd(-1e3) == -PHI_A


@pytest.mark.parametrize("hidden", [(15, 15), (7, 5, 6), (4,), (1, 8)])
def test_pack_unpack_round_trip(hidden: tuple[int, ...]) -> None:
    lay = Layout(3, hidden)
    params = init_params(lay, "lecun", np.random.default_rng(4))
    P, wt_off, w_off, _yoff, out_off, n_wt, n_w, _n_y = packed_layout(lay.sizes, 4)
    WT, W = np.full(n_wt, np.nan), np.full(n_w, np.nan)
    pack(params, lay.sizes, lay.woff, P, wt_off, w_off, out_off, WT, W)
    back = np.zeros_like(params)
    unpack(WT, lay.sizes, lay.woff, P, wt_off, out_off, back)
    np.testing.assert_array_equal(back, params)
    assert np.all(P[1:-1] % 4 == 0) and np.all(P[1:-1] >= lay.sizes[1:-1])


def test_agent_simd_kernel_option(kernel_pair) -> None:  # type: ignore[no-untyped-def]
    """``kernel="simd"`` learns like the default kernel; a bad kernel name is rejected."""
    a, b = kernel_pair(None, "simd")
    assert a.updates == b.updates > 0
    np.testing.assert_allclose(a.params, b.params, rtol=0, atol=1e-12)
    base = dict(state_low=(-1.2, -0.07), state_high=(0.5, 0.07), actions=(-1.0, 0.0, 1.0), seed=1)
    with pytest.raises(ValueError, match="kernel"):
        SONQLConfig(**base, kernel="cuda")  # type: ignore[arg-type]


def test_mountain_car_loop_simd_equals_fused_kernel() -> None:
    """The benchmark's compiled loop on the packed network retraces the fused one."""
    lay = Layout(3, (15, 15))
    out = []
    for run, greedy in ((J.sonql_run_fused, None), (J.sonql_run, J.sonql_greedy_steps_packed)):
        params = init_params(lay, "lecun", np.random.default_rng(5))
        cap = 4096
        S, A, R = np.zeros((cap, 2)), np.zeros((cap, 1)), np.zeros(cap)
        S2, T = np.zeros((cap, 2)), np.zeros(cap, dtype=np.bool_)
        J.seed(5)
        env = np.array([-0.5, 0.0, 0.0])
        n, upd = run(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, 0, env, 300,
                     1e-2, 0.95, 0.3, 0.075, 0, J.ORDER_INSERTION)  # fmt: skip
        starts = random_starts(30, np.random.default_rng(1))
        if greedy is None:
            steps = J.sonql_greedy_steps(params, lay.sizes, lay.woff, lay.aoff, starts)
        else:
            steps = greedy(params, lay.sizes, lay.woff, starts)
        out.append((n, upd, params, steps))
    (n0, u0, p0, st0), (n1, u1, p1, st1) = out
    assert (n0, u0) == (n1, u1) and u0 > 1000
    np.testing.assert_allclose(p1, p0, rtol=0, atol=1e-10)
    np.testing.assert_array_equal(st1, st0)
