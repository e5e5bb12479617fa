"""The NQL sweep compiled for one network shape, on vectors held in registers.

The same sequential per-sample rule as :mod:`.kernels` and :mod:`.simd` (Algorithm 3: one
update per sample, in order, each with the weights left by the previous one), for the thesis's
network family: ``n_in`` inputs → ``H1`` → ``H2`` → 1 (two hidden layers, φ = 1.7159·tanh
(0.6667·x), linear output), ``K`` discretized actions. Kernels: ``"specialized"`` (float64,
:func:`sweep_specialized`) and ``"specialized_f32"`` (float32, :func:`sweep_specialized_f32`).

How a shape is compiled in: the update (:func:`nql_update`, :func:`forward`, …) is written once
with its sizes and offsets taken from a named tuple ``C`` (:class:`Constants`); those
functions are ``inline="always"``, and :func:`compiled_sweep` (one per shape) calls them with
``C`` a closure constant, so after inlining LLVM sees every size as a constant. The closure holds
only numbers and the dtype, so numba's disk cache finds it again in a new process (a closure
over compiled functions would be recompiled in every process: their pickles differ).

Why it is faster than :mod:`.simd` (≈ 1.65× in float64 on this machine):

- **constant sizes**: loops over inputs, units and actions have constant bounds, LLVM unrolls
  them; offsets are immediates; nothing is read from size/offset arrays;
- **vectors are values** (:mod:`.simd_vec`): a group of ``lanes`` units' local fields, φ and
  deltas are LLVM vector values in registers; memory is touched for the weights and for each
  layer's outputs (read back one unit at a time, broadcast, by the next layer);
- **independent chains side by side**: layer 2 is summed for 4 columns at once (one weight load,
  4 accumulators) and φ runs on 4 vectors at a time in one basic block, so the long latency
  chains of the sums and of φ (exp polynomial, division) overlap instead of running one by one;
- **the state part of layer 1 is shared** by the ``K`` next-state columns: ``b + Σ w_i s′_i`` is
  summed once, then each action's ``Σ w_m a_k,m`` is added (the reference's input order, so the
  same value to the bit);
- **no per-sample overhead**: samples are read straight from the database arrays
  (``S[idx, i]``, no array views), the whole update is inlined into the sweep loop, and the
  network is packed once per sweep (or per call of the mountain-car loop).

The packed network is one vector ``net`` (float64, or float32 for ``"specialized_f32"``):

- ``W1T``: ``(n_in + 1) × P1`` input-major, row 0 = biases (forward sums and correction);
- ``W2T``: ``(H1 + 1) × P2`` input-major, row 0 = biases;
- ``W2``: ``H2 × P1`` unit-major (the backward sums δ1 = Σ_j W2[j]·δ2_j); it receives the same
  correction as ``W2T`` (the same products), so the two copies stay equal;
- ``wout``: ``1 + P2`` (bias first).

``P1``, ``P2``: H1, H2 rounded up to a multiple of the lanes of one AVX2 register (4 doubles or
8 floats). Padding units have zero weights, output φ(0) = 0 and a zero delta, and stay zero.

No fast-math flags and no FMA contraction anywhere. In float64 every weight, output and delta
is computed by the same IEEE operations in the same order as :func:`.simd.update_packed`, so
the two kernels give bitwise-equal networks (test) and the specialized kernel retraces SIMD
runs exactly; φ is :func:`.simd.phi_simd`'s (a few ulp from libm's tanh). The float32 kernel
does the same operations in float32 (inputs, α, γ and r rounded to float32; exp with a degree-7
polynomial, exact to float32 rounding): it equals a float32 torch network trained by autograd to
float32 rounding (test), and doubles the lanes per instruction.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numba import njit, types
from numba.extending import overload

from .kernels import PHI_A, PHI_B
from .simd import (
    _C2,
    _C3,
    _C4,
    _C5,
    _C6,
    _C7,
    _C8,
    _C9,
    _C10,
    _C11,
    _C12,
    _C13,
    _LN2_HI,
    _LN2_LO,
    _LOG2E,
    _SHIFT,
)
from .simd_vec import REGISTER_BYTES, load, pow2_shifted, splat, store, vabs, vcopysign, vmax_scalar

DTYPES = {"float64": np.float64, "float32": np.float32}
KERNELS = {"specialized": "float64", "specialized_f32": "float32"}

_PHI_AB = PHI_A * PHI_B
_M2B = -2.0 * PHI_B
# float32 exp: Cody–Waite split of ln 2 (n·LN2_HI exact for |n| < 2^15), 1.5·2^23 shift, degree-7
# Taylor polynomial on |r| ≤ ln 2 / 2 (truncation < 10⁻⁸, below float32's 6·10⁻⁸)
_LN2_HI32 = 0.693359375
_LN2_LO32 = -2.12194440e-4
_SHIFT32 = 12582912.0


class Constants(NamedTuple):
    """Sizes and offsets as the compiled functions see them (constants at every call site)."""

    n_in: int
    n_state: int
    h1: int
    h2: int
    n_actions: int
    lanes: int
    p1: int
    p2: int
    columns: int
    w2t: int
    w2: int
    wout: int
    y2: int
    d2: int
    g2: int


@dataclass(frozen=True)
class PackedShape:
    """Sizes of one specialized network and the offsets of its packed vectors (Python ints)."""

    n_in: int  # inputs: state + action dimensions
    n_state: int
    h1: int
    h2: int
    n_actions: int
    dtype: str  # "float64" or "float32"

    @property
    def lanes(self) -> int:
        return REGISTER_BYTES // np.dtype(self.dtype).itemsize

    def _pad(self, n: int) -> int:
        return -(-n // self.lanes) * self.lanes

    @property
    def p1(self) -> int:
        return self._pad(self.h1)

    @property
    def p2(self) -> int:
        return self._pad(self.h2)

    @property
    def w2t(self) -> int:
        return (self.n_in + 1) * self.p1

    @property
    def w2(self) -> int:
        return self.w2t + (self.h1 + 1) * self.p2

    @property
    def wout(self) -> int:
        return self.w2 + self.h2 * self.p1

    @property
    def n_net(self) -> int:
        return self.wout + 1 + self.p2

    @property
    def columns(self) -> int:
        """Forward columns per update, (s, a) and (s′, a_k) for each action, rounded up to a
        multiple of 4 (the forward pass works 4 columns at a time; extra columns unused)."""
        return -(-(self.n_actions + 1) // 4) * 4

    # the work vector: Y1 (columns × P1), Y2 (columns × P2), δ2 (P2), α·δ2 (P2)
    @property
    def y2(self) -> int:
        return self.columns * self.p1

    @property
    def d2(self) -> int:
        return self.y2 + self.columns * self.p2

    @property
    def g2(self) -> int:
        return self.d2 + self.p2

    @property
    def n_work(self) -> int:
        return self.g2 + self.p2

    @property
    def constants(self) -> Constants:
        """The named tuple ``C`` the compiled functions take."""
        return Constants(
            self.n_in, self.n_state, self.h1, self.h2, self.n_actions, self.lanes, self.p1,
            self.p2, self.columns, self.w2t, self.w2, self.wout, self.y2, self.d2, self.g2,
        )  # fmt: skip


def shape_of(sizes: np.ndarray, n_state: int, n_actions: int, kernel: str) -> PackedShape:
    """The :class:`PackedShape` of a flat-layout network (``Layout.sizes``), with clear errors."""
    if kernel not in KERNELS:
        raise ValueError(f"unknown specialized kernel {kernel!r}: use one of {sorted(KERNELS)}")
    if len(sizes) != 4 or int(sizes[-1]) != 1:
        raise ValueError(
            f"kernel {kernel!r} needs two hidden layers and one output, got sizes {list(sizes)}"
        )
    if n_actions < 1:
        raise ValueError(f"kernel {kernel!r}: the action set is empty")
    if not 0 < n_state < int(sizes[0]):
        raise ValueError(f"kernel {kernel!r}: {n_state} state inputs of {int(sizes[0])} inputs")
    return PackedShape(
        int(sizes[0]), int(n_state), int(sizes[1]), int(sizes[2]), int(n_actions), KERNELS[kernel]
    )


# -- φ on vectors ----------------------------------------------------------------------------
@njit(inline="always", error_model="numpy", cache=True)
def _exp_nonpos64(x):
    """:func:`.simd.exp_nonpos` on a float64 vector: the same operations in every lane."""
    x = vmax_scalar(x, -700.0)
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
    return p * pow2_shifted(k)


@njit(inline="always", error_model="numpy", cache=True)
def _exp_nonpos32(x):
    """e^x for x ≤ 0 on a float32 vector: clamp at −87 (2^n stays normal), Cody–Waite, degree 7."""
    x = vmax_scalar(x, -87.0)
    k = x * _LOG2E + _SHIFT32
    n = k - _SHIFT32
    r = (x - n * _LN2_HI32) - n * _LN2_LO32
    r2 = r * r
    r4 = r2 * r2
    q0 = (1.0 + r) + (_C2 + _C3 * r) * r2
    q1 = (_C4 + _C5 * r) + (_C6 + _C7 * r) * r2
    return (q0 + q1 * r4) * pow2_shifted(k)


def exp_nonpos_vec(x):
    """e^x (x ≤ 0) on a vector: :func:`_exp_nonpos64` or :func:`_exp_nonpos32` by dtype."""
    raise NotImplementedError("compiled code only")


@overload(exp_nonpos_vec, inline="always")
def _exp_nonpos_vec(x):
    if getattr(x, "dtype", None) == types.float64:
        return lambda x: _exp_nonpos64(x)
    if getattr(x, "dtype", None) == types.float32:
        return lambda x: _exp_nonpos32(x)
    return None


@njit(inline="always", error_model="numpy", cache=True)
def _phi(v):
    """φ(v) = 1.7159·tanh(0.6667·v), the expression of :func:`.simd.phi_simd`."""
    t = exp_nonpos_vec(_M2B * vabs(v))
    return vcopysign(PHI_A * (1.0 - t) / (1.0 + t), v)


@njit(inline="always", error_model="numpy", cache=True)
def _dphi(y, d):
    """φ'(v)·d from y = φ(v), the expression of :func:`.kernels.nql_update`."""
    yk = y / PHI_A
    return _PHI_AB * (1.0 - yk * yk) * d


# -- the update, written once for every shape: ``C`` is a constant tuple at each call site ----
@njit(inline="always", error_model="numpy", cache=True)
def _field1(net, o, c, S, A, row, base, acts, C, dt):
    """Layer-1 local fields of units ``o .. o + lanes`` in forward column ``c``: column 0 from
    (S[row], A[row]); column 1 + k from ``base`` (the shared state part) and action ``k``;
    columns past K (padding of the 4-column blocks): zero."""
    n_in, s0, K, P1 = C.n_in, C.n_state, C.n_actions, C.p1
    if c == 0:
        v = load(net, o)
        for i in range(s0):
            v = v + load(net, (1 + i) * P1 + o) * splat(dt(S[row, i]))
        for i in range(n_in - s0):
            v = v + load(net, (1 + s0 + i) * P1 + o) * splat(dt(A[row, i]))
        return v
    if c <= K:
        v = base
        for i in range(n_in - s0):
            v = v + load(net, (1 + s0 + i) * P1 + o) * splat(dt(acts[c - 1, i]))
        return v
    return splat(dt(0.0))


@njit(inline="always", error_model="numpy", cache=True)
def forward(net, work, S, A, row, S2, row2, acts, C, dt):
    """Forward pass of column 0 = (S[row], A[row]) and columns 1..K = (S2[row2], acts[k]);
    the hidden layers' outputs into ``work``. Columns are done 4 at a time and φ is applied to
    the 4 vectors at once: four independent chains in one basic block, whose latencies overlap.
    """
    s0, h1, L, P1, P2 = C.n_state, C.h1, C.lanes, C.p1, C.p2
    NB, W2T, Y2 = C.columns, C.w2t, C.y2
    for o in range(0, P1, L):
        # the state part b + Σ w_i·s′_i, shared by the K next-state columns
        base = load(net, o)
        for i in range(s0):
            base = base + load(net, (1 + i) * P1 + o) * splat(dt(S2[row2, i]))
        for c in range(0, NB, 4):
            v0 = _field1(net, o, c, S, A, row, base, acts, C, dt)
            v1 = _field1(net, o, c + 1, S, A, row, base, acts, C, dt)
            v2 = _field1(net, o, c + 2, S, A, row, base, acts, C, dt)
            v3 = _field1(net, o, c + 3, S, A, row, base, acts, C, dt)
            store(work, c * P1 + o, _phi(v0))
            store(work, (c + 1) * P1 + o, _phi(v1))
            store(work, (c + 2) * P1 + o, _phi(v2))
            store(work, (c + 3) * P1 + o, _phi(v3))
    # layer 2: each weight vector loaded once for 4 columns
    for c in range(0, NB, 4):
        for o in range(0, P2, L):
            a0 = a1 = a2 = a3 = load(net, W2T + o)
            for i in range(h1):
                w = load(net, W2T + (1 + i) * P2 + o)
                a0 = a0 + w * splat(work[c * P1 + i])
                a1 = a1 + w * splat(work[(c + 1) * P1 + i])
                a2 = a2 + w * splat(work[(c + 2) * P1 + i])
                a3 = a3 + w * splat(work[(c + 3) * P1 + i])
            store(work, Y2 + c * P2 + o, _phi(a0))
            store(work, Y2 + (c + 1) * P2 + o, _phi(a1))
            store(work, Y2 + (c + 2) * P2 + o, _phi(a2))
            store(work, Y2 + (c + 3) * P2 + o, _phi(a3))


@njit(inline="always", cache=True)
def q_of(net, work, b, C):
    """Q of forward column ``b``: the linear output, summed in input order from the bias."""
    h2, P2, WOUT, Y2 = C.h2, C.p2, C.wout, C.y2
    v = net[WOUT]
    for i in range(h2):
        v += net[WOUT + 1 + i] * work[Y2 + b * P2 + i]
    return v


@njit(inline="always", error_model="numpy", cache=True)
def nql_update(net, work, S, A, R, S2, T, idx, acts, alpha, gamma, C, dt):
    """One NQL update (Algorithm 3) with database sample ``idx``; returns e(k)."""
    n_in, s0, h1, h2, K, L = C.n_in, C.n_state, C.h1, C.h2, C.n_actions, C.lanes
    P1, P2, W2T, W2, WOUT, Y2, D2, G2 = C.p1, C.p2, C.w2t, C.w2, C.wout, C.y2, C.d2, C.g2
    forward(net, work, S, A, idx, S2, idx, acts, C, dt)
    q0 = q_of(net, work, 0, C)
    if T[idx]:
        d = dt(R[idx])
    else:
        q_next = dt(-np.inf)
        for k in range(K):
            qk = q_of(net, work, 1 + k, C)
            if qk > q_next:
                q_next = qk
        d = dt(R[idx]) + dt(gamma) * q_next
    e = d - q0
    al = dt(alpha)
    # δ2 = φ'·(e·w_out) and α·δ2, with the weights before this update
    for o in range(0, P2, L):
        d2 = _dphi(load(work, Y2 + o), e * load(net, WOUT + 1 + o))
        store(work, D2 + o, d2)
        store(work, G2 + o, al * d2)
    # δ1 = φ'·(Σ_j W2[j]·δ2_j) and at once the layer-1 correction (W1 is not read again)
    for o in range(0, P1, L):
        acc = splat(dt(0.0))
        for j in range(h2):
            acc = acc + load(net, W2 + j * P1 + o) * work[D2 + j]
        g1 = al * _dphi(load(work, o), acc)
        store(net, o, load(net, o) + g1)
        for i in range(s0):
            w = (1 + i) * P1 + o
            store(net, w, load(net, w) + g1 * dt(S[idx, i]))
        for i in range(n_in - s0):
            w = (1 + s0 + i) * P1 + o
            store(net, w, load(net, w) + g1 * dt(A[idx, i]))
    # output layer: w ← w + (α·e)·y
    ge = al * e
    net[WOUT] += ge
    for o in range(0, P2, L):
        store(net, WOUT + 1 + o, load(net, WOUT + 1 + o) + load(work, Y2 + o) * ge)
    # layer 2, both copies: W2T[i] += (α·δ2)·y1_i and W2[j] += y1·(α·δ2_j)
    for o in range(0, P2, L):
        g2 = load(work, G2 + o)
        store(net, W2T + o, load(net, W2T + o) + g2)
        for i in range(h1):
            w = W2T + (1 + i) * P2 + o
            store(net, w, load(net, w) + g2 * work[i])
    for j in range(h2):
        g2j = work[G2 + j]
        for o in range(0, P1, L):
            w = W2 + j * P1 + o
            store(net, w, load(net, w) + load(work, o) * g2j)
    return e


@njit(inline="always", error_model="numpy", cache=True)
def greedy_action(net, work, s, acts, C, dt):
    """Index of the first action with the largest Q(s, a_k); ``s``: a 1 × n_state array."""
    K = C.n_actions
    forward(net, work, s, acts, 0, s, 0, acts, C, dt)
    best, best_q = 0, q_of(net, work, 1, C)
    for k in range(1, K):
        qk = q_of(net, work, 1 + k, C)
        if qk > best_q:
            best, best_q = k, qk
    return best


@njit(inline="always", cache=True)
def pack(params, woff, net, C):
    """Copy the flat parameters (:mod:`.kernels` layout) into ``net`` (padding = 0)."""
    n_in, h1, h2, P1, P2, W2T, W2, WOUT = C.n_in, C.h1, C.h2, C.p1, C.p2, C.w2t, C.w2, C.wout
    net[:] = 0.0
    for j in range(h1):
        row = woff[0] + j * (n_in + 1)
        for i in range(n_in + 1):
            net[i * P1 + j] = params[row + i]
    for j in range(h2):
        row = woff[1] + j * (h1 + 1)
        for i in range(h1 + 1):
            net[W2T + i * P2 + j] = params[row + i]
        for i in range(h1):
            net[W2 + j * P1 + i] = params[row + 1 + i]
    for i in range(h2 + 1):
        net[WOUT + i] = params[woff[2] + i]


@njit(inline="always", cache=True)
def unpack(net, woff, params, C):
    """Copy ``net`` back into the flat parameter vector."""
    n_in, h1, h2, P1, P2, W2T, WOUT = C.n_in, C.h1, C.h2, C.p1, C.p2, C.w2t, C.wout
    for j in range(h1):
        row = woff[0] + j * (n_in + 1)
        for i in range(n_in + 1):
            params[row + i] = net[i * P1 + j]
    for j in range(h2):
        row = woff[1] + j * (h1 + 1)
        for i in range(h1 + 1):
            params[row + i] = net[W2T + i * P2 + j]
    for i in range(h2 + 1):
        params[woff[2] + i] = net[WOUT + i]


# -- one compiled sweep per shape ---------------------------------------------------------------
@functools.cache
def compiled_sweep(shape: PackedShape) -> Any:
    """The compiled sweep of one shape: ``f(params, woff, S, A, R, S2, T, order, start, stop,
    acts, alpha, gamma) → sum of squared errors``. Its closure holds only numbers and the dtype,
    so numba's disk cache recognizes it in a new process."""
    C, dt, n_net, n_work = shape.constants, DTYPES[shape.dtype], shape.n_net, shape.n_work

    @njit(error_model="numpy", cache=True)
    def sweep(params, woff, S, A, R, S2, T, order, start, stop, acts, alpha, gamma):
        net = np.empty(n_net, dtype=dt)
        work = np.zeros(n_work, dtype=dt)
        pack(params, woff, net, C)
        sse = 0.0
        for k in range(start, stop):
            e = nql_update(net, work, S, A, R, S2, T, order[k], acts, alpha, gamma, C, dt)
            sse += float(e) * float(e)
        unpack(net, woff, params, C)
        return sse

    return sweep


def _sweep(kernel: str):
    def run(params, sizes, woff, aoff, S, A, R, S2, T, order, start, stop, actions, alpha, gamma):
        fn = compiled_sweep(shape_of(sizes, S.shape[1], actions.shape[0], kernel))
        return fn(params, woff, S, A, R, S2, T, order, start, stop, actions, alpha, gamma)

    run.__name__ = run.__qualname__ = f"sweep_{kernel}"
    return run


sweep_specialized = _sweep("specialized")
sweep_specialized.__doc__ = """:func:`.kernels.sweep` (same arguments, same rule) on the specialized
float64 kernel: bitwise equal to :func:`.simd.sweep_simd`. Returns the sum of squared errors."""
sweep_specialized_f32 = _sweep("specialized_f32")
sweep_specialized_f32.__doc__ = """:func:`sweep_specialized` with a float32 network during the sweep
(``params`` stays float64 and receives the float32 weights at the end)."""
