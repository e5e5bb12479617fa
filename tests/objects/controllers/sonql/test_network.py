"""Network forward/backward against hand-computed values and against torch autograd."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from objects.controllers.sonql.kernels import (
    PHI_A,
    PHI_B,
    best_action,
    forward,
    sweep,
    sweep_plain,
)
from objects.controllers.sonql.network import Layout, QNetwork, init_params
from objects.controllers.sonql.simd import sweep_simd

SWEEPS = pytest.mark.parametrize("kernel", [sweep, sweep_simd], ids=["fused", "simd"])


def random_samples(rng: np.random.Generator, n: int, discrete_actions: bool) -> tuple:
    """``n`` random database samples (S, A, R, S2, T) in the normalized space, 20 % terminal."""
    S = rng.uniform(-1, 1, (n, 2))
    A = rng.choice([-1.0, 0.0, 1.0], (n, 1)) if discrete_actions else rng.uniform(-1, 1, (n, 1))
    R = rng.choice([-1.0, 1.0], n)
    S2 = rng.uniform(-1, 1, (n, 2))
    T = rng.random(n) < 0.2
    return S, A, R, S2, T


def tiny() -> tuple[Layout, np.ndarray]:
    """2 inputs, 1 hidden neuron, linear output: w1 = [b, w_x1, w_x2], w2 = [b, w_h]."""
    lay = Layout(2, (1,))
    params = np.array([0.1, 0.5, -0.25, 0.2, 2.0])
    return lay, params


def test_forward_hand_computed() -> None:
    lay, params = tiny()
    x = np.array([0.4, 0.8])
    y = np.empty(int(lay.aoff[-1]))
    v1 = 0.1 + 0.5 * 0.4 - 0.25 * 0.8
    h = 1.7159 * math.tanh(0.6667 * v1)
    assert math.isclose(forward(params, lay.sizes, lay.woff, lay.aoff, x, y), 0.2 + 2.0 * h)


def test_backward_hand_computed() -> None:
    """One NQL update on a terminal sample: d = r, e = d − Q, Δw = α δ y (Algorithm 3)."""
    lay, params = tiny()
    s, a, r = np.array([0.4]), np.array([0.8]), 1.0
    v1 = 0.1 + 0.5 * 0.4 - 0.25 * 0.8
    h = PHI_A * math.tanh(PHI_B * v1)
    e = r - (0.2 + 2.0 * h)
    d_out = e
    d_hid = PHI_A * PHI_B * (1 - math.tanh(PHI_B * v1) ** 2) * d_out * 2.0
    alpha = 0.1
    expect = params + alpha * np.array([d_hid, d_hid * 0.4, d_hid * 0.8, d_out, d_out * h])
    S, A, R = s[None], a[None], np.array([r])
    sweep(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S.copy(), np.array([True]),
          np.arange(1), 0, 1, np.array([[0.0]]), alpha, 0.9)  # fmt: skip
    np.testing.assert_allclose(params, expect, rtol=1e-13, atol=1e-15)


@SWEEPS
def test_compiled_sweep_matches_torch_autograd(kernel) -> None:
    """The per-sample sequential sweep equals SGD on ½e² through torch, to float rounding."""
    rng = np.random.default_rng(3)
    lay = Layout(3, (15, 15))
    params = init_params(lay, "lecun", rng)
    net = QNetwork(3, (15, 15))
    net.load_flat(params)
    np.testing.assert_array_equal(net.to_flat(), params)
    n = 40
    S, A, R, S2, T = random_samples(rng, n, discrete_actions=True)
    acts = np.array([[-1.0], [0.0], [1.0]])
    alpha, gamma = 0.01, 0.95
    kernel(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, np.arange(n), 0, n, acts,
           alpha, gamma)  # fmt: skip
    opt = torch.optim.SGD(net.parameters(), lr=alpha)
    ta = torch.tensor(acts)
    for k in range(n):
        with torch.no_grad():
            if T[k]:
                d = torch.tensor(R[k])
            else:
                xs = torch.cat([torch.tensor(S2[k]).repeat(3, 1), ta], dim=1)
                d = R[k] + gamma * net(xs).max()
        q = net(torch.tensor(np.concatenate([S[k], A[k]]))[None])[0]
        opt.zero_grad()
        (0.5 * (d - q) ** 2).backward()
        opt.step()
    np.testing.assert_allclose(net.to_flat(), params, rtol=0, atol=1e-12)


def test_greedy_search_returns_first_maximum() -> None:
    lay = Layout(2, (1,))
    params = np.array([0.0, 0.0, 1.0, 0.0, 1.0])  # Q increases with the action input
    x, y = np.empty(2), np.empty(int(lay.aoff[-1]))
    acts = np.array([[-1.0], [0.5], [0.2]])
    k, q = best_action(params, lay.sizes, lay.woff, lay.aoff, np.array([0.3]), acts, x, y)
    assert k == 1
    assert math.isclose(q, PHI_A * math.tanh(PHI_B * 0.5))
    flat = np.zeros(5)  # all Q equal: the first action wins
    k, _ = best_action(flat, lay.sizes, lay.woff, lay.aoff, np.array([0.3]), acts, x, y)
    assert k == 0


def test_bounded_init_keeps_hidden_fields_in_linear_range() -> None:
    lay = Layout(3, (15, 15))
    params = init_params(lay, "bounded", np.random.default_rng(0))
    y = np.empty(int(lay.aoff[-1]))
    for x in np.random.default_rng(1).choice([-1.0, 1.0], (200, 3)):
        forward(params, lay.sizes, lay.woff, lay.aoff, x, y)
        hidden = y[lay.aoff[1] : lay.aoff[-2]]
        assert np.all(np.abs(hidden) <= PHI_A * math.tanh(PHI_B) + 1e-12)


@SWEEPS
@pytest.mark.parametrize(
    ("hidden", "n_actions"), [((15, 15), 3), ((15, 15), 2), ((15, 15), 5), ((7, 5, 6), 5),
                              ((4,), 3), ((1, 8), 3)]
)  # fmt: skip
def test_fast_sweeps_equal_plain_kernel(kernel, hidden: tuple[int, ...], n_actions: int) -> None:
    """The fused and SIMD sweeps are the same sequential rule as the straightforward kernel."""
    rng = np.random.default_rng(11)
    lay = Layout(3, hidden)
    params = init_params(lay, "lecun", rng)
    plain = params.copy()
    start = params.copy()
    n = 80
    S, A, R, S2, T = random_samples(rng, n, discrete_actions=False)
    acts = np.linspace(-1.0, 1.0, n_actions)[:, None]
    order = rng.permutation(n)
    args = (lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, order, 0, n, acts, 0.05, 0.95)
    sse = kernel(params, *args)
    sse_plain = sweep_plain(plain, *args)
    assert np.abs(params - start).max() > 1e-3  # the network did learn...
    np.testing.assert_allclose(params, plain, rtol=0, atol=1e-13)  # ...the same way
    assert sse == pytest.approx(sse_plain, rel=1e-12)
