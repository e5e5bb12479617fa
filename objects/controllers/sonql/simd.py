"""SIMD-friendly NQL sweep: the same sequential per-sample rule as :mod:`.kernels`, faster.

The flat parameter vector (see :mod:`.kernels`) is *packed* once per sweep into a layout whose
inner loops run over contiguous groups of 4 doubles (one AVX2 register): the backward pass and
the weight correction are explicit 4-wide vector operations (:func:`_vec4_intrinsic`), φ is a
loop LLVM vectorizes, and the forward sums keep 4 units' local fields in registers. Numba runs
LLVM's loop vectorizer but not its SLP vectorizer (off since numba PR #8852), and a loop whose
stores may alias its loads is vectorized only behind run-time checks; the explicit vectors avoid
both. The layout:

- hidden layer ``l``: ``WT_l`` (input-major, ``(sizes[l-1] + 1) × P_l``, row 0 = biases) for the
  forward pass and the weight correction, and for ``l ≥ 2`` also ``W_l`` (unit-major,
  ``sizes[l] × P_{l-1}``) for the backward pass; both receive the same correction, so they stay
  equal. ``P_l`` is the layer width rounded up to a multiple of 4; the padding units have zero
  weights, output φ(0) = 0, zero local gradient, and stay exactly zero;
- the output layer: ``w_out`` (bias first).
- Activations: one row of ``U`` values per batch column (column 0 = (s, a), column ``1 + k`` =
  (s′, a_k)).

Every weight, output and local gradient is computed by the same floating-point operations in the
same order as :func:`.kernels.nql_update` (forward sums in input order starting from the bias,
local gradients summed over the next layer's units in order, ``w ← w + (α·δ)·y``); the only
difference is φ, computed with :func:`exp_nonpos` instead of libm's ``tanh`` (a few ulp). The
packed parameters are unpacked into the flat vector at the end of every call.
``error_model="numpy"``: float division without Python's zero check, so the φ loop vectorizes;
unsigned indices in the φ loops: no negative-index wraparound, so their addresses are affine.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

from .kernels import PHI_A, PHI_B

LANES = 4  # doubles per AVX2 register


@intrinsic
def _f64_from_bits(typingctx, x):
    """Reinterpret an int64 as a float64 (an LLVM bitcast, so it vectorizes)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return types.float64(types.int64), codegen


@intrinsic
def _bits_from_f64(typingctx, x):
    """Reinterpret a float64 as an int64 (an LLVM bitcast, so it vectorizes)."""

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return types.int64(types.float64), codegen


_LOG2E = 1.4426950408889634
_LN2_HI = 6.93147180369123816490e-01  # fdlibm's split of ln 2: n·LN2_HI is exact for |n| < 2^20
_LN2_LO = 1.90821492927058770002e-10
_SHIFT = 6755399441055744.0  # 1.5·2^52: x + SHIFT rounds x to an integer held in the low bits
_C2, _C3, _C4, _C5 = 1 / 2, 1 / 6, 1 / 24, 1 / 120
_C6, _C7, _C8, _C9 = 1 / 720, 1 / 5040, 1 / 40320, 1 / 362880
_C10, _C11, _C12, _C13 = 1 / 3628800, 1 / 39916800, 1 / 479001600, 1 / 6227020800


@njit(cache=True, inline="always", error_model="numpy")
def exp_nonpos(x):
    """e^x for x ≤ 0 with no libm call, so a loop over it vectorizes.

    x is clamped at −700 (e^−700 ≈ 10^−304; φ cannot resolve anything below 10^−16).
    x = n·ln 2 + r with |r| ≤ ln 2 / 2 (Cody–Waite reduction), e^r by its degree-13 Taylor
    polynomial (truncation < 10^−17 relative; Estrin's scheme for short dependency chains),
    2^n written into the exponent bits. Within 2 ulp of ``np.exp`` (test).
    """
    x = max(x, -700.0)
    k = x * _LOG2E + _SHIFT
    n = k - _SHIFT
    r = (x - n * _LN2_HI) - n * _LN2_LO
    r2 = r * r
    r4 = r2 * r2
    q0 = (1.0 + r) + (_C2 + _C3 * r) * r2
    q1 = (_C4 + _C5 * r) + (_C6 + _C7 * r) * r2
    q2 = (_C8 + _C9 * r) + (_C10 + _C11 * r) * r2
    q3 = _C12 + _C13 * r
    p = (q0 + q1 * r4) + (q2 + q3 * r4) * (r4 * r4)
    return p * _f64_from_bits((_bits_from_f64(k) + 1023) << 52)


@njit(cache=True, inline="always", error_model="numpy")
def phi_simd(v):
    """φ(v) = 1.7159·tanh(0.6667·v) through :func:`exp_nonpos`; a few ulp from ``np.tanh``."""
    t = exp_nonpos(-2.0 * PHI_B * np.abs(v))
    return np.copysign(PHI_A * (1.0 - t) / (1.0 + t), v)


@njit(cache=True)
def packed_layout(sizes):
    """Offsets of the packed layout: ``(P, wt_off, w_off, yoff, out_off, n_wt, n_w, U)``.

    ``P[l]``: padded width of layer ``l`` (inputs unpadded, output 1); ``wt_off[l]``/``w_off[l]``:
    start of ``WT_l``/``W_l`` in the packed vectors; ``yoff[l]``: start of layer ``l``'s outputs
    in an activation row of ``U`` values.
    """
    n_layers = sizes.shape[0] - 1
    P = np.empty(n_layers + 1, dtype=np.int64)
    P[0] = sizes[0]
    for layer in range(1, n_layers):
        P[layer] = (sizes[layer] + LANES - 1) // LANES * LANES
    P[n_layers] = 1
    wt_off = np.zeros(n_layers + 1, dtype=np.int64)
    w_off = np.zeros(n_layers + 1, dtype=np.int64)
    yoff = np.zeros(n_layers + 2, dtype=np.int64)
    n_wt = 0
    n_w = 0
    for layer in range(1, n_layers):
        wt_off[layer] = n_wt
        n_wt += (sizes[layer - 1] + 1) * P[layer]
        w_off[layer] = n_w
        if layer >= 2:
            n_w += sizes[layer] * P[layer - 1]
    for layer in range(1, n_layers + 2):
        yoff[layer] = yoff[layer - 1] + P[layer - 1]
    out_off = n_wt
    n_wt += 1 + P[n_layers - 1]
    return P, wt_off, w_off, yoff, out_off, n_wt, max(n_w, 1), yoff[n_layers + 1]


@njit(cache=True)
def pack(params, sizes, woff, P, wt_off, w_off, out_off, WT, W):
    """Copy the flat parameters into the packed ``WT`` / ``W`` vectors (padding = 0)."""
    n_layers = sizes.shape[0] - 1
    WT[:] = 0.0
    W[:] = 0.0
    for layer in range(1, n_layers):
        n_in = sizes[layer - 1]
        Pl = P[layer]
        for j in range(sizes[layer]):
            row = woff[layer - 1] + j * (n_in + 1)
            for i in range(n_in + 1):
                WT[wt_off[layer] + i * Pl + j] = params[row + i]
            if layer >= 2:
                for i in range(n_in):
                    W[w_off[layer] + j * P[layer - 1] + i] = params[row + 1 + i]
    n_in = sizes[n_layers - 1]
    for i in range(n_in + 1):
        WT[out_off + i] = params[woff[n_layers - 1] + i]


@njit(cache=True)
def unpack(WT, sizes, woff, P, wt_off, out_off, params):
    """Copy the packed ``WT`` back into the flat parameter vector."""
    n_layers = sizes.shape[0] - 1
    for layer in range(1, n_layers):
        n_in = sizes[layer - 1]
        for j in range(sizes[layer]):
            row = woff[layer - 1] + j * (n_in + 1)
            for i in range(n_in + 1):
                params[row + i] = WT[wt_off[layer] + i * P[layer] + j]
    n_in = sizes[n_layers - 1]
    for i in range(n_in + 1):
        params[woff[n_layers - 1] + i] = WT[out_off + i]


def _vec4_intrinsic(op: str):
    """An intrinsic ``f(Y, yo, X, xo, c)`` on the 4 doubles at ``Y[yo:yo+4]``, written as one
    LLVM vector operation (so it is SIMD whatever the auto-vectorizers decide):
    ``axpy``: Y += X·c; ``scale``: Y = c·X; ``add``: Y += X (``c`` unused).
    Each lane is the same IEEE operation as the scalar code of :func:`.kernels.nql_update`.
    """

    @intrinsic
    def vec4(typingctx, Y, yo, X, xo, c):
        def codegen(context, builder, signature, args):
            ya = context.make_array(signature.args[0])(context, builder, args[0])
            xa = context.make_array(signature.args[2])(context, builder, args[2])
            vty = ir.VectorType(ir.DoubleType(), LANES)
            yp = builder.bitcast(builder.gep(ya.data, [args[1]]), vty.as_pointer())
            xv = builder.load(
                builder.bitcast(builder.gep(xa.data, [args[3]]), vty.as_pointer()), align=8
            )
            if op in ("axpy", "scale"):
                cv = builder.insert_element(
                    ir.Constant(vty, ir.Undefined), args[4], ir.Constant(ir.IntType(32), 0)
                )
                zeros = ir.Constant(ir.VectorType(ir.IntType(32), LANES), [0] * LANES)
                cv = builder.shuffle_vector(cv, ir.Constant(vty, ir.Undefined), zeros)
            if op == "axpy":
                out = builder.fadd(builder.load(yp, align=8), builder.fmul(xv, cv))
            elif op == "scale":
                out = builder.fmul(cv, xv)
            else:
                out = builder.fadd(builder.load(yp, align=8), xv)
            builder.store(out, yp, align=8)
            return context.get_dummy_value()

        return types.void(Y, yo, X, xo, c), codegen

    return vec4


_axpy4 = _vec4_intrinsic("axpy")
_scale4 = _vec4_intrinsic("scale")
_add4 = _vec4_intrinsic("add")


# Loops over n values, n a multiple of LANES (the padded layer widths).
@njit(cache=True, inline="always")
def _axpy(Y, o, X, xo, c, n):
    """Y[o + j] += X[xo + j]·c."""
    for j in range(0, n, LANES):
        _axpy4(Y, o + j, X, xo + j, c)


@njit(cache=True, inline="always")
def _scale(Y, o, X, xo, c, n):
    """Y[o + j] = c·X[xo + j]."""
    for j in range(0, n, LANES):
        _scale4(Y, o + j, X, xo + j, c)


@njit(cache=True, inline="always")
def _add(Y, o, X, xo, n):
    for j in range(0, n, LANES):
        _add4(Y, o + j, X, xo + j, 0.0)


@njit(cache=True, inline="always", error_model="numpy")
def _phi_inplace(Y, o, n):
    for j in range(n):
        k = np.uint64(o + j)
        Y[k] = phi_simd(Y[k])


@njit(cache=True, inline="always", error_model="numpy")
def _dphi_inplace(D, Y, o, n):
    """D[o + j] = φ'(v_j)·D[o + j] from the outputs y_j = φ(v_j) (the expression of nql_update)."""
    for j in range(n):
        k = np.uint64(o + j)
        yk = Y[k] / PHI_A
        D[k] = PHI_A * PHI_B * (1.0 - yk * yk) * D[k]


@njit(cache=True, inline="always")
def _matvec4(Y, o, WT, w0, stride, X, xo, n_in):
    """Y[o + k] = WT[w0 + k] + Σ_i WT[w0 + (1 + i)·stride + k]·X[xo + i], k = 0..3, summed in
    input order; the four sums stay in registers (the inner loop only loads, so it vectorizes).
    """
    u = np.uint64
    a0 = WT[u(w0)]
    a1 = WT[u(w0 + 1)]
    a2 = WT[u(w0 + 2)]
    a3 = WT[u(w0 + 3)]
    for i in range(n_in):
        xi = X[u(xo + i)]
        w = w0 + (1 + i) * stride
        a0 += WT[u(w)] * xi
        a1 += WT[u(w + 1)] * xi
        a2 += WT[u(w + 2)] * xi
        a3 += WT[u(w + 3)] * xi
    Y[u(o)] = a0
    Y[u(o + 1)] = a1
    Y[u(o + 2)] = a2
    Y[u(o + 3)] = a3


@njit(cache=True, error_model="numpy")
def forward_packed(WT, sizes, P, wt_off, yoff, out_off, U, Y, nb, q):
    """Forward pass of batch columns ``0 .. nb−1``; row ``b`` of ``Y`` (flat, ``U`` per row)
    holds column ``b``'s input in its first ``sizes[0]`` values. Writes Q of each column to ``q``.
    Each unit's local field is summed in input order from the bias, as in :func:`.kernels.forward`.
    """
    n_layers = sizes.shape[0] - 1
    for b in range(nb):
        rb = b * U
        for layer in range(1, n_layers):
            Pl = P[layer]
            o = rb + yoff[layer]
            src = rb + yoff[layer - 1]
            w0 = wt_off[layer]
            for c in range(0, Pl, LANES):
                _matvec4(Y, o + c, WT, w0 + c, Pl, Y, src, sizes[layer - 1])
            _phi_inplace(Y, o, Pl)
        src = rb + yoff[n_layers - 1]
        v = WT[out_off]
        for i in range(sizes[n_layers - 1]):
            v += WT[out_off + 1 + i] * Y[src + i]
        q[b] = v


@njit(cache=True, error_model="numpy")
def update_packed(
    WT, W, sizes, P, wt_off, w_off, yoff, out_off, U, Y, s, a, r, s2, terminal, actions,
    alpha, gamma, delta, g, q,
):  # fmt: skip
    """One NQL update (Algorithm 3) on the packed network; returns the error e(k).

    ``Y``: ``(n_actions + 1)·U`` work values; ``delta``, ``g``: ``U`` work values; ``q``:
    ``n_actions + 1`` work values.
    """
    n_layers = sizes.shape[0] - 1
    n_s = s.shape[0]
    m = a.shape[0]
    n_act = actions.shape[0]
    for i in range(n_s):
        Y[i] = s[i]
    for i in range(m):
        Y[n_s + i] = a[i]
    nb = 1
    if not terminal:
        nb = n_act + 1
        for k in range(n_act):
            rb = (1 + k) * U
            for i in range(n_s):
                Y[rb + i] = s2[i]
            for i in range(m):
                Y[rb + n_s + i] = actions[k, i]
    forward_packed(WT, sizes, P, wt_off, yoff, out_off, U, Y, nb, q)
    if terminal:
        d = r
    else:
        q_next = -np.inf
        for k in range(n_act):
            if q[1 + k] > q_next:
                q_next = q[1 + k]
        d = r + gamma * q_next
    e = d - q[0]
    # local gradients (all with the weights before this update), last hidden layer first
    last = n_layers - 1
    _scale(delta, yoff[last], WT, out_off + 1, e, P[last])
    _dphi_inplace(delta, Y, yoff[last], P[last])
    for layer in range(last, 1, -1):
        Pp = P[layer - 1]
        dp = yoff[layer - 1]
        delta[dp : dp + Pp] = 0.0
        for j in range(sizes[layer]):
            _axpy(delta, dp, W, w_off[layer] + j * Pp, delta[yoff[layer] + j], Pp)
        _dphi_inplace(delta, Y, dp, Pp)
    # weight correction w ← w + (α·δ)·y, y_0 = 1 for the bias
    ge = alpha * e
    WT[out_off] += ge
    _axpy(WT, out_off + 1, Y, yoff[last], ge, P[last])
    for layer in range(1, n_layers):
        Pl = P[layer]
        src = yoff[layer - 1]
        w0 = wt_off[layer]
        _scale(g, 0, delta, yoff[layer], alpha, Pl)
        _add(WT, w0, g, 0, Pl)
        for i in range(sizes[layer - 1]):
            _axpy(WT, w0 + (1 + i) * Pl, g, 0, Y[src + i], Pl)
        if layer >= 2:
            Pp = P[layer - 1]
            for j in range(sizes[layer]):
                _axpy(W, w_off[layer] + j * Pp, Y, src, g[j], Pp)
    return e


@njit(cache=True)
def sweep_simd(params, sizes, woff, aoff, S, A, R, S2, T, order, start, stop, actions, alpha,
               gamma):  # fmt: skip
    """:func:`.kernels.sweep` (same arguments, same rule) on the packed network.

    Updates ``params`` with samples ``order[start:stop]`` in sequence; returns the sum of
    squared errors.
    """
    P, wt_off, w_off, yoff, out_off, n_wt, n_w, U = packed_layout(sizes)
    WT = np.empty(n_wt)
    W = np.empty(n_w)
    pack(params, sizes, woff, P, wt_off, w_off, out_off, WT, W)
    n_act = actions.shape[0]
    Y = np.zeros((n_act + 1) * U)
    delta = np.zeros(U)
    g = np.zeros(U)
    q = np.zeros(n_act + 1)
    sse = 0.0
    for k in range(start, stop):
        idx = order[k]
        e = update_packed(WT, W, sizes, P, wt_off, w_off, yoff, out_off, U, Y, S[idx], A[idx],
                          R[idx], S2[idx], T[idx], actions, alpha, gamma, delta, g, q)  # fmt: skip
        sse += e * e
    unpack(WT, sizes, woff, P, wt_off, out_off, params)
    return sse
