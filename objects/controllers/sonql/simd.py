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
- Activations, layer-major: layer ``l``'s block holds ``nb`` columns of ``P_l`` values (column
  0 = (s, a), column ``1 + k`` = (s′, a_k)), so φ runs over a whole block in one loop (16
  independent vectors for 4 columns of 16 units: their latencies overlap).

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
from numba.core import cgutils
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
def packed_layout(sizes, nb):
    """Offsets of the packed layout: ``(P, wt_off, w_off, yoff, out_off, n_wt, n_w, n_y)``.

    ``P[l]``: padded width of layer ``l`` (inputs unpadded, output 1); ``wt_off[l]``/``w_off[l]``:
    start of ``WT_l``/``W_l`` in the packed vectors; ``yoff[l]``: start of layer ``l``'s block
    of ``nb`` columns in the activation vector of ``n_y`` values (column ``b`` at
    ``yoff[l] + b·P[l]``).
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
        yoff[layer] = yoff[layer - 1] + nb * P[layer - 1]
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


def _matvec4_intrinsic(bias: bool):
    """An intrinsic ``f(Y, o, M, m0, stride, X, xo, n)`` computing 4 sums at once:
    ``Y[o + k] = b_k + Σ_{i<n} M[m0 + (1 + i)·stride + k]·X[xo + i]`` with ``b_k = M[m0 + k]``
    (``bias``) or ``Y[o + k] = 0 + Σ_{i<n} M[m0 + i·stride + k]·X[xo + i]``, k = 0..3, summed
    in order of i in one vector register (as the scalar sums of :func:`.kernels.nql_update`).
    """

    @intrinsic
    def matvec4(typingctx, Y, o, M, m0, stride, X, xo, n):
        def codegen(context, builder, signature, args):
            ya = context.make_array(signature.args[0])(context, builder, args[0])
            ma = context.make_array(signature.args[2])(context, builder, args[2])
            xa = context.make_array(signature.args[5])(context, builder, args[5])
            o_, m0_, stride_, xo_, n_ = args[1], args[3], args[4], args[6], args[7]
            vty = ir.VectorType(ir.DoubleType(), LANES)
            undef = ir.Constant(vty, ir.Undefined)
            zeros = ir.Constant(ir.VectorType(ir.IntType(32), LANES), [0] * LANES)

            def vptr(arr, idx):
                return builder.bitcast(builder.gep(arr.data, [idx]), vty.as_pointer())

            acc = cgutils.alloca_once(builder, vty)
            if bias:
                builder.store(builder.load(vptr(ma, m0_), align=8), acc)
                first = builder.add(m0_, stride_)
            else:
                builder.store(ir.Constant(vty, [0.0] * LANES), acc)
                first = m0_
            with cgutils.for_range(builder, n_) as loop:
                i = loop.index
                wv = builder.load(vptr(ma, builder.add(first, builder.mul(i, stride_))), align=8)
                x = builder.load(builder.gep(xa.data, [builder.add(xo_, i)]))
                x0 = builder.insert_element(undef, x, ir.Constant(ir.IntType(32), 0))
                xv = builder.shuffle_vector(x0, undef, zeros)
                builder.store(builder.fadd(builder.load(acc), builder.fmul(wv, xv)), acc)
            builder.store(builder.load(acc), vptr(ya, o_), align=8)
            return context.get_dummy_value()

        return types.void(Y, o, M, m0, stride, X, xo, n), codegen

    return matvec4


_matvec4 = _matvec4_intrinsic(bias=True)
_sum4 = _matvec4_intrinsic(bias=False)


@njit(cache=True, error_model="numpy")
def forward_packed(WT, sizes, P, wt_off, yoff, out_off, Y, nb, q):
    """Forward pass of batch columns ``0 .. nb−1`` (inputs: column ``b`` at ``yoff[0] + b·P[0]``
    of ``Y``); writes Q of each column to ``q``. Each unit's local field is summed in input order
    from the bias, as in :func:`.kernels.forward`.
    """
    n_layers = sizes.shape[0] - 1
    for layer in range(1, n_layers):
        Pl = P[layer]
        Pp = P[layer - 1]
        w0 = wt_off[layer]
        for b in range(nb):
            o = yoff[layer] + b * Pl
            src = yoff[layer - 1] + b * Pp
            for c in range(0, Pl, LANES):
                _matvec4(Y, o + c, WT, w0 + c, Pl, Y, src, sizes[layer - 1])
        _phi_inplace(Y, yoff[layer], nb * Pl)
    last = n_layers - 1
    for b in range(nb):
        src = yoff[last] + b * P[last]
        v = WT[out_off]
        for i in range(sizes[last]):
            v += WT[out_off + 1 + i] * Y[src + i]
        q[b] = v


@njit(cache=True, error_model="numpy")
def update_packed(
    WT, W, sizes, P, wt_off, w_off, yoff, out_off, Y, s, a, r, s2, terminal, actions,
    alpha, gamma, delta, g, q,
):  # fmt: skip
    """One NQL update (Algorithm 3) on the packed network; returns the error e(k).

    ``Y``, ``delta``, ``g``: work vectors of the ``n_y`` of :func:`packed_layout` with
    ``nb = n_actions + 1``; ``q``: ``n_actions + 1`` work values.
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
            rb = (1 + k) * P[0]
            for i in range(n_s):
                Y[rb + i] = s2[i]
            for i in range(m):
                Y[rb + n_s + i] = actions[k, i]
    forward_packed(WT, sizes, P, wt_off, yoff, out_off, Y, nb, q)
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
        for c in range(0, Pp, LANES):
            _sum4(delta, dp + c, W, w_off[layer] + c, Pp, delta, yoff[layer], sizes[layer])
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
    n_act = actions.shape[0]
    P, wt_off, w_off, yoff, out_off, n_wt, n_w, n_y = packed_layout(sizes, n_act + 1)
    WT = np.empty(n_wt)
    W = np.empty(n_w)
    pack(params, sizes, woff, P, wt_off, w_off, out_off, WT, W)
    Y = np.zeros(n_y)
    delta = np.zeros(n_y)
    g = np.zeros(n_y)
    q = np.zeros(n_act + 1)
    sse = 0.0
    for k in range(start, stop):
        idx = order[k]
        e = update_packed(WT, W, sizes, P, wt_off, w_off, yoff, out_off, Y, S[idx], A[idx],
                          R[idx], S2[idx], T[idx], actions, alpha, gamma, delta, g, q)  # fmt: skip
        sse += e * e
    unpack(WT, sizes, woff, P, wt_off, out_off, params)
    return sse
