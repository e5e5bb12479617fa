"""A small SIMD vector type for numba: ``Vector(dtype, lanes)`` values live in vector registers.

Numba has no vector type, runs LLVM's loop vectorizer only (its SLP vectorizer is off since
numba PR #8852) and vectorizes a loop that stores into one array and loads from another only
behind run-time alias checks. This module gives compiled code an explicit vector value: an LLVM
``<lanes x double>`` (or ``float``) held in a register, with loads, stores, broadcasts and the
arithmetic operators ``+ − * /`` (vector ⊕ vector, vector ⊕ scalar, scalar ⊕ vector; a scalar
is broadcast to every lane and converted to the vector's dtype). Every lane is the same IEEE
operation as the scalar code would do: no fast-math flags, no FMA contraction.

    v = load(a, i)             # a[i : i + 4] as one <4 x double> (a: 1-D float64 array)
    store(a, i, v * 2.0 + w)   # back into memory
    s = splat(x)               # x (a float64) in every lane

Also ``vmax_scalar``, ``vabs``, ``vcopysign`` and ``pow2_shifted`` (the 2^n of an exp written
into the exponent bits), the pieces of a libm-free φ. A vector is one AVX2 register: 4 float64
or 8 float32 lanes, fixed by the dtype.
"""

from __future__ import annotations

import operator

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.core.errors import TypingError
from numba.extending import intrinsic, models, overload, register_model


class Vector(types.Type):
    """A SIMD vector of ``lanes`` values of the float type ``dtype`` (a numba type)."""

    def __init__(self, dtype: types.Float, lanes: int):
        self.dtype = dtype
        self.lanes = lanes
        super().__init__(name=f"Vector({dtype}, {lanes})")


@register_model(Vector)
class VectorModel(models.PrimitiveModel):
    """Held as one LLVM vector value (a register)."""

    def __init__(self, dmm: object, fe_type: Vector):
        elem = dmm.lookup(fe_type.dtype).get_value_type()  # type: ignore[attr-defined]
        super().__init__(dmm, fe_type, ir.VectorType(elem, fe_type.lanes))


def _float_array(arr: types.Type, op: str) -> types.Float:
    if not (isinstance(arr, types.Array) and isinstance(arr.dtype, types.Float) and arr.ndim == 1):
        raise TypingError(f"simd_vec.{op}: needs a 1-D float array, got {arr}")
    return arr.dtype


def _splat(builder: ir.IRBuilder, vty: ir.VectorType, x: ir.Value) -> ir.Value:
    v = builder.insert_element(ir.Constant(vty, ir.Undefined), x, ir.Constant(ir.IntType(32), 0))
    mask = ir.Constant(ir.VectorType(ir.IntType(32), vty.count), [0] * vty.count)
    return builder.shuffle_vector(v, ir.Constant(vty, ir.Undefined), mask)


def _declare(builder: ir.IRBuilder, llvm: str, vty: ir.VectorType, n_args: int) -> ir.Function:
    """The LLVM intrinsic ``llvm`` overloaded on the vector type (e.g. ``llvm.fabs.v4f64``)."""
    suffix = f"v{vty.count}f{64 if isinstance(vty.element, ir.DoubleType) else 32}"
    fnty = ir.FunctionType(vty, [vty] * n_args)
    return cgutils.get_or_insert_function(builder.module, fnty, f"{llvm}.{suffix}")


def _vptr(context, builder, arrty, arr, idx, vty):
    data = context.make_array(arrty)(context, builder, arr).data
    return builder.bitcast(builder.gep(data, [idx]), vty.as_pointer())


REGISTER_BYTES = 32  # one AVX2 register: 4 float64 or 8 float32


def lanes_of(dtype: types.Float) -> int:
    """Lanes of one register of ``dtype``."""
    return REGISTER_BYTES // (dtype.bitwidth // 8)


@intrinsic
def load(typingctx, arr, i):
    """``arr[i : i + lanes]`` as one vector (one register of the array's dtype; unaligned
    load, no bounds check)."""
    dtype = _float_array(arr, "load")
    vt = Vector(dtype, lanes_of(dtype))

    def codegen(context, builder, sig, args):
        vty = context.get_value_type(vt)
        ptr = _vptr(context, builder, sig.args[0], args[0], args[1], vty)
        return builder.load(ptr, align=dtype.bitwidth // 8)

    return vt(arr, i), codegen


@intrinsic
def store(typingctx, arr, i, v):
    """Write the vector ``v`` to ``arr[i : i + lanes]`` (no bounds check)."""
    if not isinstance(v, Vector) or v.dtype != _float_array(arr, "store"):
        raise TypingError(f"simd_vec.store: cannot store {v} into {arr}")

    def codegen(context, builder, sig, args):
        vty = context.get_value_type(sig.args[2])
        ptr = _vptr(context, builder, sig.args[0], args[0], args[1], vty)
        builder.store(args[2], ptr, align=v.dtype.bitwidth // 8)
        return context.get_dummy_value()

    return types.void(arr, i, v), codegen


def _splat_typed(context, builder, fromty, x, vt):
    x = context.cast(builder, x, fromty, vt.dtype)
    return _splat(builder, context.get_value_type(vt), x)


@intrinsic
def splat(typingctx, x):
    """The float scalar ``x`` in every lane of one register of its dtype (float32 → 8 lanes,
    float64 → 4)."""
    if not isinstance(x, types.Float):
        raise TypingError(f"simd_vec.splat: needs a float scalar, got {x}")
    vt = Vector(x, lanes_of(x))

    def codegen(context, builder, sig, args):
        return _splat_typed(context, builder, sig.args[0], args[0], vt)

    return vt(x), codegen


def _binary(name: str, emit: str) -> object:
    @intrinsic
    def op(typingctx, a, b):
        vt = a if isinstance(a, Vector) else b
        if not isinstance(vt, Vector):
            return None
        for x in (a, b):
            if isinstance(x, Vector) and x != vt:
                raise TypingError(f"simd_vec.{name}: mixed vector types {a} and {b}")
            if not isinstance(x, Vector | types.Number):
                return None

        def codegen(context, builder, sig, args):
            vals = [
                v if isinstance(t, Vector) else _splat_typed(context, builder, t, v, vt)
                for t, v in zip(sig.args, args, strict=True)
            ]
            return getattr(builder, emit)(*vals)

        return vt(a, b), codegen

    op.__name__ = name
    return op


vadd = _binary("vadd", "fadd")
vsub = _binary("vsub", "fsub")
vmul = _binary("vmul", "fmul")
vdiv = _binary("vdiv", "fdiv")

for _op, _impl in ((operator.add, vadd), (operator.sub, vsub), (operator.mul, vmul),
                   (operator.truediv, vdiv)):  # fmt: skip

    def _register(op: object, impl: object) -> None:
        @overload(op)
        def _ov(a, b):
            if isinstance(a, Vector) or isinstance(b, Vector):
                return lambda a, b: impl(a, b)  # type: ignore[operator]
            return None

    _register(_op, _impl)


@intrinsic
def vmax_scalar(typingctx, v, c):
    """Lane-wise ``v if v > c else c`` (``c`` a scalar): the scalar ``max(v, c)`` of numba."""
    if not isinstance(v, Vector):
        return None

    def codegen(context, builder, sig, args):
        cv = _splat_typed(context, builder, sig.args[1], args[1], v)
        return builder.select(builder.fcmp_ordered(">", args[0], cv), args[0], cv)

    return v(v, c), codegen


def _llvm_unary(name: str, llvm: str, doc: str) -> object:
    @intrinsic
    def op(typingctx, v):
        if not isinstance(v, Vector):
            return None

        def codegen(context, builder, sig, args):
            fn = _declare(builder, llvm, args[0].type, 1)
            return builder.call(fn, [args[0]])

        return v(v), codegen

    op.__name__, op.__doc__ = name, doc
    return op


vabs = _llvm_unary("vabs", "llvm.fabs", "Lane-wise |v| (clears the sign bit).")


@intrinsic
def vcopysign(typingctx, mag, sign):
    """Lane-wise magnitude of ``mag`` with the sign of ``sign`` (``np.copysign``)."""
    if not (isinstance(mag, Vector) and mag == sign):
        return None

    def codegen(context, builder, sig, args):
        fn = _declare(builder, "llvm.copysign", args[0].type, 2)
        return builder.call(fn, list(args))

    return mag(mag, sign), codegen


@intrinsic
def pow2_shifted(typingctx, k):
    """2^n per lane from ``k = x·log2(e) + 1.5·2^m`` (m = mantissa bits), whose low bits hold
    the integer n = round(x·log2 e): (bits(k) + bias) << m reinterpreted as a float. Valid for
    n in the normal exponent range (callers clamp x)."""
    if not isinstance(k, Vector):
        return None
    ibits, mant, bias = (64, 52, 1023) if k.dtype == types.float64 else (32, 23, 127)

    def codegen(context, builder, sig, args):
        vty = args[0].type
        ity = ir.VectorType(ir.IntType(ibits), vty.count)
        bits = builder.bitcast(args[0], ity)
        bits = builder.add(bits, ir.Constant(ity, [bias] * vty.count))
        bits = builder.shl(bits, ir.Constant(ity, [mant] * vty.count))
        return builder.bitcast(bits, vty)

    return k(k), codegen


__all__ = [
    "REGISTER_BYTES",
    "Vector",
    "lanes_of",
    "load",
    "pow2_shifted",
    "splat",
    "store",
    "vabs",
    "vadd",
    "vcopysign",
    "vdiv",
    "vmax_scalar",
    "vmul",
    "vsub",
]  # fmt: skip
