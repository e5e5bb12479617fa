"""Compiled (numba) kernels of the Neural-Q network, the sample database and the NQL sweep.

The network parameters live in one flat float64 vector. Layer ``l`` (1..L) owns the matrix
``W_l`` of shape ``(sizes[l], sizes[l-1] + 1)`` stored row-major from ``woff[l - 1]``; column 0 of
each row is the bias weight ``w_j0`` (the thesis's constant input ``y_0 = 1``). Layer outputs are
kept in one work vector: layer ``l`` writes ``sizes[l]`` values from ``aoff[l]`` (``aoff[0]`` is
the input). Hidden layers use φ(x) = 1.7159·tanh(0.6667·x); the output layer is linear.

The update is the thesis's Algorithm 3 (``nql_update``, the straightforward reference;
``nql_update_fused``, the fast one used by ``sweep``: the forward passes at (s, a) and at
(s′, a_k) for every action batched in one pass over the weights, backward fused with the
weight correction, φ through one ``exp``; equal to the reference to float rounding):
forward, error ``e = d − Q(s, a)`` with
``d = r + γ·max_a' Q(s', a')`` (``d = r`` when ``s'`` is terminal), local gradients computed for
all layers with the weights before the update, then ``w ← w + α·δ·y``. Samples are processed one
at a time, in sequence, each target computed with the weights left by the previous sample.
"""

from __future__ import annotations

import numpy as np
from numba import njit

PHI_A = 1.7159
PHI_B = 0.6667


@njit(cache=True)
def forward(params, sizes, woff, aoff, x, y):
    """Propagate input ``x`` through the network; fill ``y`` with every layer's output.

    Returns the (single) linear output, Q(s, a).
    """
    n_layers = sizes.shape[0] - 1
    for i in range(sizes[0]):
        y[aoff[0] + i] = x[i]
    for layer in range(1, n_layers + 1):
        n_in = sizes[layer - 1]
        n_out = sizes[layer]
        base = woff[layer - 1]
        src = aoff[layer - 1]
        dst = aoff[layer]
        hidden = layer < n_layers
        for j in range(n_out):
            row = base + j * (n_in + 1)
            v = params[row]
            for i in range(n_in):
                v += params[row + 1 + i] * y[src + i]
            if hidden:
                y[dst + j] = PHI_A * np.tanh(PHI_B * v)
            else:
                y[dst + j] = v
    return y[aoff[n_layers]]


@njit(cache=True)
def best_action(params, sizes, woff, aoff, state, actions, x, y):
    """Greedy search over the discretized action set (rows of ``actions``, normalized).

    Returns ``(index, Q value)`` of the first action with the largest Q(state, a).
    """
    n_s = state.shape[0]
    m = actions.shape[1]
    for i in range(n_s):
        x[i] = state[i]
    best = 0
    best_q = -np.inf
    for k in range(actions.shape[0]):
        for i in range(m):
            x[n_s + i] = actions[k, i]
        q = forward(params, sizes, woff, aoff, x, y)
        if q > best_q:
            best_q = q
            best = k
    return best, best_q


@njit(cache=True)
def q_values(params, sizes, woff, aoff, state, actions, out):
    """Write Q(state, a_k) for every discretized action ``a_k`` into ``out``."""
    n_s = state.shape[0]
    m = actions.shape[1]
    x = np.empty(n_s + m)
    y = np.empty(aoff[-1])
    for i in range(n_s):
        x[i] = state[i]
    for k in range(actions.shape[0]):
        for i in range(m):
            x[n_s + i] = actions[k, i]
        out[k] = forward(params, sizes, woff, aoff, x, y)


@njit(cache=True)
def nql_update(
    params, sizes, woff, aoff, s, a, r, s2, terminal, actions, alpha, gamma, x, y, delta
):
    """One NQL iteration (Algorithm 3) with one learning sample; returns the error e(k)."""
    n_layers = sizes.shape[0] - 1
    n_s = s.shape[0]
    m = a.shape[0]
    if terminal:
        d = r
    else:
        _, q_next = best_action(params, sizes, woff, aoff, s2, actions, x, y)
        d = r + gamma * q_next
    for i in range(n_s):
        x[i] = s[i]
    for i in range(m):
        x[n_s + i] = a[i]
    q = forward(params, sizes, woff, aoff, x, y)
    e = d - q
    # local gradients, output layer first, with the weights before this update
    delta[aoff[n_layers]] = e
    for layer in range(n_layers - 1, 0, -1):
        n_here = sizes[layer]
        n_next = sizes[layer + 1]
        base = woff[layer]
        for j in range(n_here):
            acc = 0.0
            for i in range(n_next):
                acc += delta[aoff[layer + 1] + i] * params[base + i * (n_here + 1) + 1 + j]
            yj = y[aoff[layer] + j] / PHI_A
            delta[aoff[layer] + j] = PHI_A * PHI_B * (1.0 - yj * yj) * acc
    # weight correction w_ji += α δ_j y_i (y_0 = 1 for the bias)
    for layer in range(1, n_layers + 1):
        n_in = sizes[layer - 1]
        base = woff[layer - 1]
        src = aoff[layer - 1]
        for j in range(sizes[layer]):
            g = alpha * delta[aoff[layer] + j]
            row = base + j * (n_in + 1)
            params[row] += g
            for i in range(n_in):
                params[row + 1 + i] += g * y[src + i]
    return e


@njit(cache=True)
def sweep(params, sizes, woff, aoff, S, A, R, S2, T, order, start, stop, actions, alpha, gamma):
    """Update the network with samples ``order[start:stop]`` in sequence.

    Returns the sum of squared errors over the processed samples.
    """
    Y = np.zeros((aoff[-1], actions.shape[0] + 1))
    delta = np.empty(aoff[-1])
    sse = 0.0
    for k in range(start, stop):
        idx = order[k]
        e = nql_update_fused(
            params, sizes, woff, aoff, S[idx], A[idx], R[idx], S2[idx], T[idx],
            actions, alpha, gamma, Y, delta,
        )  # fmt: skip
        sse += e * e
    return sse


@njit(cache=True)
def sweep_plain(
    params, sizes, woff, aoff, S, A, R, S2, T, order, start, stop, actions, alpha, gamma
):  # fmt: skip
    """:func:`sweep` with the straightforward per-sample kernel :func:`nql_update` (reference)."""
    x = np.empty(sizes[0])
    y = np.empty(aoff[-1])
    delta = np.empty(aoff[-1])
    sse = 0.0
    for k in range(start, stop):
        idx = order[k]
        e = nql_update(
            params, sizes, woff, aoff, S[idx], A[idx], R[idx], S2[idx], T[idx],
            actions, alpha, gamma, x, y, delta,
        )  # fmt: skip
        sse += e * e
    return sse


@njit(cache=True)
def db_insert(S, A, R, S2, T, n, s, a, r, s2, terminal, density, cursor):
    """Insert a learning sample into the database arrays holding ``n`` samples (§5.4).

    Every stored sample whose (s, a, r) vector lies closer than ``density`` to the new one is
    removed; the rest keep their order and the new sample is appended last. ``cursor`` is the
    position of the next sample of an unfinished sweep; it is moved back by the number of
    removed samples before it. Returns ``(new n, new cursor)``. Capacity must exceed ``n``.
    """
    no_groups = np.empty(0, dtype=np.int64)
    return _insert(S, A, R, S2, T, no_groups, n, s, a, r, s2, terminal, 0, density, cursor, False)


@njit(cache=True)
def db_insert_grouped(S, A, R, S2, T, G, n, s, a, r, s2, terminal, g, density, cursor):
    """:func:`db_insert` within a group: only stored samples of group ``g`` (``G[k] == g``) can be
    removed by the new sample, which is stored with group ``g``. With one group it is
    :func:`db_insert`. Returns ``(new n, new cursor)``. Capacity must exceed ``n``."""
    return _insert(S, A, R, S2, T, G, n, s, a, r, s2, terminal, g, density, cursor, True)


@njit(cache=True, inline="always")
def _insert(S, A, R, S2, T, G, n, s, a, r, s2, terminal, g, density, cursor, grouped):
    """The replacement rule of :func:`db_insert` (``grouped``: within group ``g`` of ``G``)."""
    n_s = s.shape[0]
    m = a.shape[0]
    t2 = density * density
    keep = 0
    new_cursor = cursor
    for k in range(n):
        if not grouped or G[k] == g:
            d2 = (R[k] - r) ** 2
            for i in range(n_s):
                d2 += (S[k, i] - s[i]) ** 2
            for i in range(m):
                d2 += (A[k, i] - a[i]) ** 2
            if d2 < t2:
                if k < cursor:
                    new_cursor -= 1
                continue
        if keep != k:
            S[keep] = S[k]
            A[keep] = A[k]
            R[keep] = R[k]
            S2[keep] = S2[k]
            T[keep] = T[k]
            if grouped:
                G[keep] = G[k]
        keep += 1
    S[keep] = s
    A[keep] = a
    R[keep] = r
    S2[keep] = s2
    T[keep] = terminal
    if grouped:
        G[keep] = g
    return keep + 1, new_cursor


@njit(cache=True, inline="always")
def phi(v):
    """φ(v) = 1.7159·tanh(0.6667·v) through one exp (about 2× faster than libm's tanh).

    tanh(u) = sign(u)·(1 − e^{−2|u|}) / (1 + e^{−2|u|}); it differs from ``np.tanh`` by at most
    a few units in the last place (absolute error < 4·10⁻¹⁶ on φ), i.e. float rounding.
    """
    t = np.exp(-2.0 * PHI_B * abs(v))
    th = PHI_A * (1.0 - t) / (1.0 + t)
    return th if v >= 0.0 else -th


@njit(cache=True)
def forward_batch(params, sizes, woff, aoff, Y, nb):
    """Propagate ``nb`` inputs at once: column ``b`` of ``Y`` (units × batch) is one input.

    The inputs are ``Y[aoff[0]:aoff[1], :nb]``; every layer's outputs are written below them.
    Each weight is read once for the whole batch and the batch loop is innermost (contiguous),
    so it vectorizes; each column is summed in the same order as :func:`forward` (bitwise equal).
    """
    n_layers = sizes.shape[0] - 1
    for layer in range(1, n_layers + 1):
        n_in = sizes[layer - 1]
        base = woff[layer - 1]
        src = aoff[layer - 1]
        dst = aoff[layer]
        for j in range(sizes[layer]):
            row = base + j * (n_in + 1)
            out = Y[dst + j]
            w0 = params[row]
            for b in range(nb):
                out[b] = w0
            for i in range(n_in):
                w = params[row + 1 + i]
                inp = Y[src + i]
                for b in range(nb):
                    out[b] += w * inp[b]
            if layer < n_layers:
                for b in range(nb):
                    out[b] = phi(out[b])
    return Y[aoff[n_layers], 0]


@njit(cache=True)
def forward_batch4(params, sizes, woff, aoff, Y):
    """:func:`forward_batch` for exactly 4 columns, unrolled: the accumulators stay in registers.

    Used for the 3-action sets (column 0 = (s, a), columns 1–3 = (s′, a_k)); bitwise equal to it.
    """
    n_layers = sizes.shape[0] - 1
    for layer in range(1, n_layers + 1):
        n_in = sizes[layer - 1]
        base = woff[layer - 1]
        src = aoff[layer - 1]
        dst = aoff[layer]
        for j in range(sizes[layer]):
            row = base + j * (n_in + 1)
            a0 = a1 = a2 = a3 = params[row]
            for i in range(n_in):
                w = params[row + 1 + i]
                a0 += w * Y[src + i, 0]
                a1 += w * Y[src + i, 1]
                a2 += w * Y[src + i, 2]
                a3 += w * Y[src + i, 3]
            if layer < n_layers:
                a0, a1, a2, a3 = phi(a0), phi(a1), phi(a2), phi(a3)
            Y[dst + j, 0] = a0
            Y[dst + j, 1] = a1
            Y[dst + j, 2] = a2
            Y[dst + j, 3] = a3
    return Y[aoff[n_layers], 0]


@njit(cache=True)
def nql_update_fused(
    params, sizes, woff, aoff, s, a, r, s2, terminal, actions, alpha, gamma, Y, delta
):
    """:func:`nql_update` with the forward passes batched and backward fused with the update.

    ``Y`` is a work array ``(aoff[-1], actions + 1)``, allocated once by the caller (zeros):
    column 0 is (s, a), column ``1 + k`` is (s′, a_k). All forward passes use the weights
    before this sample's update, as in Algorithm 3. The local gradients of layer ``l − 1``
    are accumulated in the same pass that corrects ``W_l``, each read of a weight preceding
    its write, so they use the old weights.
    Equal to :func:`nql_update` to float rounding (φ through :func:`phi`). Returns e(k).
    """
    n_layers = sizes.shape[0] - 1
    n_s = s.shape[0]
    m = a.shape[0]
    n_act = actions.shape[0]
    for i in range(n_s):
        Y[i, 0] = s[i]
    for i in range(m):
        Y[n_s + i, 0] = a[i]
    nb = 1
    if not terminal:
        nb = n_act + 1
        for k in range(n_act):
            for i in range(n_s):
                Y[i, 1 + k] = s2[i]
            for i in range(m):
                Y[n_s + i, 1 + k] = actions[k, i]
    if n_act == 3 and Y.shape[1] == 4:
        q = forward_batch4(params, sizes, woff, aoff, Y)  # a goal sample's columns 1–3: unused
    else:
        q = forward_batch(params, sizes, woff, aoff, Y, nb)
    if terminal:
        d = r
    else:
        top = Y[aoff[n_layers]]
        q_next = -np.inf
        for k in range(n_act):
            if top[1 + k] > q_next:
                q_next = top[1 + k]
        d = r + gamma * q_next
    e = d - q
    delta[aoff[n_layers]] = e
    for layer in range(n_layers, 0, -1):
        n_in = sizes[layer - 1]
        base = woff[layer - 1]
        src = aoff[layer - 1]
        dst = aoff[layer]
        if layer > 1:
            for i in range(n_in):
                delta[src + i] = 0.0
        for j in range(sizes[layer]):
            dj = delta[dst + j]
            g = alpha * dj
            row = base + j * (n_in + 1)
            params[row] += g
            if layer > 1:
                for i in range(n_in):
                    w = params[row + 1 + i]
                    delta[src + i] += dj * w
                    params[row + 1 + i] = w + g * Y[src + i, 0]
            else:
                for i in range(n_in):
                    params[row + 1 + i] += g * Y[src + i, 0]
        if layer > 1:
            for i in range(n_in):
                yi = Y[src + i, 0] / PHI_A
                delta[src + i] = PHI_A * PHI_B * (1.0 - yi * yi) * delta[src + i]
    return e
