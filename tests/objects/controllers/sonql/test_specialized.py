"""The specialized kernels (float64 and float32) and their vector type.

float64: bitwise equal to the SIMD kernel (and so to the plain kernel to rounding) on many
updates and shapes; float32: equal to a float32 torch network trained by autograd, to float32
rounding. Also: padding units stay zero, bad kernel names and shapes are rejected, the agent
option and the mountain-car loop.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
from numba import njit

from objects.controllers.sonql import SONQLConfig
from objects.controllers.sonql.envs import mountain_car_jit as J
from objects.controllers.sonql.envs.mountain_car import random_starts
from objects.controllers.sonql.envs.mountain_car_specialized import (
    sonql_greedy_steps_specialized,
    sonql_run_specialized,
)
from objects.controllers.sonql.kernels import PHI_A, PHI_B, sweep_plain
from objects.controllers.sonql.network import Layout, QNetwork, init_params
from objects.controllers.sonql.simd import phi_simd, sweep_simd
from objects.controllers.sonql.simd_specialized import (
    DTYPES,
    _phi,
    nql_update,
    pack,
    shape_of,
    sweep_specialized,
    sweep_specialized_f32,
)
from objects.controllers.sonql.simd_vec import load, pow2_shifted, splat, store, vabs, vcopysign


def samples(rng: np.random.Generator, n: int, n_state: int, m: int) -> tuple:
    """``n`` random samples (S, A, R, S2, T) in the normalized space, 20 % terminal."""
    S = rng.uniform(-1, 1, (n, n_state))
    A = rng.uniform(-1, 1, (n, m))
    R = rng.choice([-1.0, 1.0], n)
    S2 = rng.uniform(-1, 1, (n, n_state))
    T = rng.random(n) < 0.2
    return S, A, R, S2, T


@pytest.mark.parametrize(
    ("n_state", "m", "hidden", "n_actions"),
    [(2, 1, (15, 15), 3), (2, 1, (15, 15), 5), (2, 1, (7, 5), 2), (3, 2, (16, 9), 4),
     (1, 1, (1, 17), 8)],
)  # fmt: skip
def test_specialized_is_bitwise_the_simd_kernel(n_state, m, hidden, n_actions) -> None:
    """Same operations in the same order: the same weights to the bit over 3 sweeps of 120
    samples, which also equal the straightforward kernel to rounding."""
    rng = np.random.default_rng(11)
    lay = Layout(n_state + m, hidden)
    start = init_params(lay, "lecun", rng)
    spec, simd, plain = start.copy(), start.copy(), start.copy()
    n = 120
    S, A, R, S2, T = samples(rng, n, n_state, m)
    acts = rng.uniform(-1, 1, (n_actions, m))
    for _ in range(3):
        order = rng.permutation(n)
        args = (lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, order, 0, n, acts, 0.05, 0.95)
        sse = sweep_specialized(spec, *args)
        assert sse == sweep_simd(simd, *args)
        sweep_plain(plain, *args)
    assert np.abs(spec - start).max() > 1e-3  # the network did learn...
    np.testing.assert_array_equal(spec, simd)  # ...exactly like the SIMD kernel
    np.testing.assert_allclose(spec, plain, rtol=0, atol=1e-12)


def torch_sgd(net: QNetwork, S, A, R, S2, T, acts, alpha: float, gamma: float) -> None:
    """The thesis's rule through autograd, one SGD step on ½e² per sample, in the net's dtype."""
    dt = net.linears()[0].weight.dtype
    opt = torch.optim.SGD(net.parameters(), lr=alpha)
    ta = torch.tensor(acts, dtype=dt)
    for k in range(S.shape[0]):
        with torch.no_grad():
            if T[k]:
                d = torch.tensor(R[k], dtype=dt)
            else:
                xs = torch.cat([torch.tensor(S2[k], dtype=dt).repeat(len(acts), 1), ta], dim=1)
                d = torch.tensor(R[k], dtype=dt) + torch.tensor(gamma, dtype=dt) * net(xs).max()
        q = net(torch.tensor(np.concatenate([S[k], A[k]]), dtype=dt)[None])[0]
        opt.zero_grad()
        (0.5 * (d - q) ** 2).backward()
        opt.step()


@pytest.mark.parametrize(
    ("kernel", "dtype", "atol"),
    [(sweep_specialized, torch.float64, 1e-12), (sweep_specialized_f32, torch.float32, 3e-6)],
    ids=["float64", "float32"],
)
def test_specialized_matches_torch_autograd(kernel, dtype, atol) -> None:
    """60 sequential updates equal SGD through torch autograd in the kernel's dtype, to that
    dtype's rounding; the float32 kernel is *not* that close to the float64 rule."""
    rng = np.random.default_rng(3)
    lay = Layout(3, (15, 15))
    params = init_params(lay, "lecun", rng)
    params = params.astype(np.float32).astype(np.float64)  # representable in both dtypes
    start = params.copy()
    net = QNetwork(3, (15, 15), dtype=dtype)
    net.load_flat(params)
    n = 60
    S, A, R, S2, T = samples(rng, n, 2, 1)
    S, A, S2 = (x.astype(np.float32).astype(np.float64) for x in (S, A, S2))
    acts = np.array([[-1.0], [0.0], [1.0]])
    alpha, gamma = 0.01, 0.95
    kernel(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, np.arange(n), 0, n, acts,
           alpha, gamma)  # fmt: skip
    torch_sgd(net, S, A, R, S2, T, acts, alpha, gamma)
    assert np.abs(params - start).max() > 1e-2
    np.testing.assert_allclose(params, net.to_flat(), rtol=0, atol=atol)
    if dtype == torch.float32:
        exact = start.copy()
        sweep_simd(exact, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, np.arange(n), 0, n,
                   acts, alpha, gamma)  # fmt: skip
        assert np.abs(params - exact).max() > 1e-8  # float32 rounding is visible...
        np.testing.assert_allclose(params, exact, rtol=0, atol=1e-5)  # ...and small


@pytest.mark.parametrize("kernel", ["specialized", "specialized_f32"])
def test_padding_units_stay_zero(kernel: str) -> None:
    """With H1 = 13, H2 = 6 (padded to 16 and 8, or 16 and 8 floats), 200 updates leave every
    padding weight exactly zero, while the real weights move."""
    rng = np.random.default_rng(7)
    lay = Layout(3, (13, 6))
    params = init_params(lay, "lecun", rng)
    shape = shape_of(lay.sizes, 2, 3, kernel)
    C, dt = shape.constants, DTYPES[shape.dtype]
    n = 50
    S, A, R, S2, T = samples(rng, n, 2, 1)
    acts = np.array([[-1.0], [0.0], [1.0]])

    @njit
    def run(params, woff, net, work, order):
        pack(params, woff, net, C)
        for k in range(order.shape[0]):
            nql_update(net, work, S, A, R, S2, T, order[k], acts, 0.05, 0.95, C, dt)

    net = np.empty(shape.n_net, dtype=dt)
    work = np.zeros(shape.n_work, dtype=dt)
    order = np.concatenate([rng.permutation(n) for _ in range(4)])
    before = net.copy()
    run(params, lay.woff, net, work, order)
    P1, P2 = shape.p1, shape.p2
    assert (P1, P2) == (16, 8)
    w1t = net[: shape.w2t].reshape(4, P1)
    w2t = net[shape.w2t : shape.w2].reshape(14, P2)
    w2 = net[shape.w2 : shape.wout].reshape(6, P1)
    wout = net[shape.wout :]
    for block, real in ((w1t, 13), (w2t, 6), (w2, 13)):
        assert np.all(block[:, real:] == 0.0)
    assert np.all(wout[1 + 6 :] == 0.0)
    np.testing.assert_array_equal(w2[:, :13], w2t[1:, :6].T)  # the two copies stay equal
    assert np.abs(w2t[:, :6]).min() > 0.0 and not np.array_equal(before, net)


def test_bad_kernel_names_and_shapes_rejected() -> None:
    base = dict(state_low=(-1.2, -0.07), state_high=(0.5, 0.07), actions=(-1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="unknown kernel 'specialized_f16'"):
        SONQLConfig(**base, kernel="specialized_f16")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="two hidden layers"):
        SONQLConfig(**base, kernel="specialized", hidden=(15,))  # type: ignore[arg-type]
    sizes = np.array([3, 15, 15, 1])
    with pytest.raises(ValueError, match="unknown specialized kernel 'f16'"):
        shape_of(sizes, 2, 3, "f16")
    with pytest.raises(ValueError, match="two hidden layers"):
        shape_of(np.array([3, 15, 1]), 2, 3, "specialized")
    with pytest.raises(ValueError, match="action set is empty"):
        shape_of(sizes, 2, 0, "specialized_f32")


@pytest.mark.parametrize(("kernel", "atol"), [("specialized", 0.0), ("specialized_f32", 1e-5)])
def test_agent_kernel_option(kernel: str, atol: float, kernel_pair) -> None:  # type: ignore[no-untyped-def]
    """The agent with a specialized kernel learns like the SIMD kernel (float64: exactly)."""
    a, b = kernel_pair("simd", kernel)
    assert a.updates == b.updates > 0
    np.testing.assert_allclose(b.params, a.params, rtol=0, atol=atol)


def run_loop(run, seed: int) -> tuple:
    lay = Layout(3, (15, 15))
    params = init_params(lay, "lecun", np.random.default_rng(seed))
    cap = 4096
    S, A, R = np.zeros((cap, 2)), np.zeros((cap, 1)), np.zeros(cap)
    S2, T = np.zeros((cap, 2)), np.zeros(cap, dtype=np.bool_)
    J.seed(seed)
    env = np.array([-0.5, 0.0, 0.0])
    n, upd = run(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, 0, env, 300,
                 1e-2, 0.95, 0.3, 0.075, 0, J.ORDER_SHUFFLED)  # fmt: skip
    return n, upd, params, env


def test_mountain_car_loop_retraces_simd_loop() -> None:
    """The benchmark's loop on the specialized kernel: float64 retraces ``sonql_run`` bit for
    bit (same samples, same random numbers, same weights, same greedy steps); float32 stays
    within 10⁻⁴."""
    n0, u0, p0, e0 = run_loop(J.sonql_run, 5)
    n1, u1, p1, e1 = run_loop(sonql_run_specialized("specialized"), 5)
    assert (n1, u1) == (n0, u0) and u0 > 1000
    np.testing.assert_array_equal(p1, p0)
    np.testing.assert_array_equal(e1, e0)
    starts = random_starts(60, np.random.default_rng(1))
    lay = Layout(3, (15, 15))
    steps = sonql_greedy_steps_specialized()(p1, lay.woff, starts)
    np.testing.assert_array_equal(
        steps, J.sonql_greedy_steps_packed(p0, lay.sizes, lay.woff, starts)
    )
    assert steps.min() < 200
    n2, u2, p2, _e2 = run_loop(sonql_run_specialized("specialized_f32"), 5)
    assert (n2, u2) == (n0, u0)
    np.testing.assert_allclose(p2, p0, rtol=0, atol=1e-4)
    assert np.array_equal(p2, p2.astype(np.float32))  # the weights are float32 values


def test_vector_ops() -> None:
    """Loads, stores, broadcast, arithmetic with scalars, |v|, copysign and 2^n per lane."""

    @njit
    def f(a, b, out, a32, out32):
        v = load(a, 0) * 2.0 + load(b, 0)
        store(out, 0, vcopysign(vabs(v), load(b, 0)) - 1.0)
        store(out, 4, pow2_shifted(load(a, 4) * 1.4426950408889634 + 6755399441055744.0))
        store(out, 8, 1.0 / splat(a[1]))
        store(out32, 0, load(a32, 0) * np.float32(2.0) + 1.0)

    a = np.array([1.0, -2, 3, -4, 0, 1, -3, 10])
    b = np.array([-1.0, 1, -1, 1])
    out, a32, out32 = np.zeros(12), np.arange(9, dtype=np.float32), np.zeros(8, np.float32)
    f(a, b, out, a32, out32)
    np.testing.assert_array_equal(out[:4], [-2.0, 2.0, -6.0, 6.0])
    np.testing.assert_array_equal(out[4:8], [1.0, 2.0, 1 / 16, 16384.0])
    np.testing.assert_array_equal(out[8:], [-0.5] * 4)
    np.testing.assert_array_equal(out32, 2 * np.arange(8, dtype=np.float32) + 1)


def test_vector_phi_float64_is_simd_phi_and_float32_within_a_few_ulp() -> None:
    """The float64 vector φ is :func:`.simd.phi_simd` lane by lane (to the bit); the float32
    one is within 3 float32 ulp of 1.7159 of 1.7159·tanh(0.6667·x) computed in float64 (2.2
    measured). Absolute error: like the float64 φ, (1 − t)/(1 + t) is not relatively accurate
    near 0."""

    @njit
    def phi_all(x):
        out = np.empty_like(x)
        lanes = 32 // x.itemsize
        for i in range(0, x.shape[0], lanes):
            store(out, i, _phi(load(x, i)))
        return out

    v = np.random.default_rng(2).uniform(-40, 40, 40_000)
    v[:8] = [0.0, -0.0, 1e-30, -1e-30, 1e3, -1e3, 0.5, -0.5]
    got64 = phi_all(v)
    np.testing.assert_array_equal(got64, np.array([phi_simd(x) for x in v]))
    v32 = v.astype(np.float32)
    got32 = phi_all(v32)
    ref = PHI_A * np.tanh(PHI_B * v32.astype(np.float64))
    assert np.abs(got32 - ref).max() <= 3 * float(np.spacing(np.float32(PHI_A)))
    assert got32[0] == 0.0 and got32[4] == np.float32(PHI_A) and got32[5] == -np.float32(PHI_A)
