"""Constant expressions (OMG IDL 4.2 §7.4.1.4.4): evaluation and conversion to a declared type.

Integer arithmetic is exact (Python ints) and then checked against the target type's range;
``/`` on integers truncates toward zero and ``%`` takes the sign of the dividend, as in C.
Mixing an integer and a float gives a float. Bit operators and shifts need integers.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from o2ca2.compiler import model as m
from o2ca2.compiler.diagnostics import Diagnostics

__all__ = ["ConstantEvaluator", "describe_value", "underlying"]

FLOAT32_MAX = 3.4028234663852886e38

Lookup = Callable[[m.Expr], Any]  # resolves a "name" expression to its value


def underlying(type_: m.TypeNode | None) -> m.TypeNode | m.Decl | None:
    """The type behind typedefs: a basic/string/sequence node or a declaration."""
    seen = 0
    while isinstance(type_, m.NamedType) and type_.target is not None:
        target = type_.target
        if isinstance(target, m.Typedef) and not target.dims and seen < 100:
            type_ = target.type
            seen += 1
            continue
        return target
    return type_


def describe_value(value: Any) -> str:
    """A value as IDL text (used in messages and in normalized IDL)."""
    if isinstance(value, bool):
        return "TRUE" if value else "FALSE"
    if isinstance(value, m.EnumValue):
        return value.enumerator.scoped_name
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(value)


class ConstantEvaluator:
    """Evaluates expressions; ``lookup`` gives the value of a name (a constant or enumerator)."""

    def __init__(self, lookup: Lookup, diagnostics: Diagnostics) -> None:
        self._lookup = lookup
        self._diag = diagnostics

    def evaluate(self, expr: m.Expr) -> Any:
        """The value of ``expr``: int, float, bool, str or :class:`~model.EnumValue`."""
        if expr.op in ("int", "float", "string", "char", "bool"):
            return expr.value
        if expr.op == "name":
            return self._lookup(expr)
        values = [self.evaluate(operand) for operand in expr.operands]
        return self._apply(expr, values)

    def _apply(self, expr: m.Expr, values: list[Any]) -> Any:
        op = expr.op
        for value in values:
            if isinstance(value, (bool, str, m.EnumValue)) or not isinstance(value, (int, float)):
                raise self._diag.error(
                    expr.pos,
                    f"operator '{_SYMBOLS[op]}' needs numbers, got {describe_value(value)}",
                )
        integers = all(isinstance(v, int) for v in values)
        if not integers and op in _INTEGER_OPS:
            raise self._diag.error(expr.pos, f"operator '{_SYMBOLS[op]}' needs integers")
        if op == "neg":
            return -values[0]
        if op == "pos":
            return values[0]
        if op == "invert":
            return ~values[0]
        a, b = values
        if op in ("div", "mod") and b == 0:
            raise self._diag.error(expr.pos, "division by zero in constant expression")
        if op in ("shift_left", "shift_right") and not 0 <= b < 64:
            raise self._diag.error(expr.pos, f"shift count {b} out of range (0..63)")
        if op == "div" and integers:
            quotient = abs(a) // abs(b)
            return quotient if (a >= 0) == (b >= 0) else -quotient
        if op == "mod":
            return int(math.fmod(a, b))
        return _OPERATIONS[op](a, b)

    def convert(self, value: Any, type_: m.TypeNode | None, pos: m.Position, what: str) -> Any:
        """``value`` as a value of ``type_``; an error names ``what`` when it does not fit."""
        target = underlying(type_)
        if isinstance(target, m.BasicType):
            return self._convert_basic(value, target.kind, pos, what)
        if isinstance(target, m.StringType):
            if not isinstance(value, str):
                raise self._mismatch(value, "string", pos, what)
            if target.bound is not None and len(value) > target.bound:
                raise self._diag.error(
                    pos, f"{what}: string of {len(value)} characters exceeds bound {target.bound}"
                )
            return value
        if isinstance(target, m.Enum):
            if not isinstance(value, m.EnumValue) or value.enum is not target:
                raise self._mismatch(value, f"enum {target.scoped_name}", pos, what)
            return value
        raise self._diag.error(pos, f"{what}: type cannot hold a constant")

    def _convert_basic(self, value: Any, kind: str, pos: m.Position, what: str) -> Any:
        if kind == "boolean":
            if not isinstance(value, bool):
                raise self._mismatch(value, kind, pos, what)
            return value
        if kind in m.CHAR_KINDS:
            if not (isinstance(value, str) and len(value) == 1):
                raise self._mismatch(value, kind, pos, what)
            return value
        if kind in m.FLOAT_KINDS:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise self._mismatch(value, kind, pos, what)
            value = float(value)
            if kind == "float" and math.isfinite(value) and abs(value) > FLOAT32_MAX:
                raise self._diag.error(pos, f"{what}: value {value!r} out of range for float")
            return value
        low, high = m.INTEGER_RANGES[kind]
        if isinstance(value, bool) or not isinstance(value, int):
            raise self._mismatch(value, kind, pos, what)
        if not low <= value <= high:
            raise self._diag.error(
                pos, f"{what}: value {value} out of range for {kind} ({low}..{high})"
            )
        return value

    def _mismatch(self, value: Any, expected: str, pos: m.Position, what: str) -> Exception:
        return self._diag.error(
            pos, f"{what}: expected a {expected} value, got {describe_value(value)}"
        )

    def positive_integer(self, expr: m.Expr, what: str) -> int:
        """The value of an array size or bound, which must be a positive integer constant."""
        value = self.evaluate(expr)
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            raise self._diag.error(
                expr.pos, f"{what} must be a positive integer constant, got {describe_value(value)}"
            )
        return value


_INTEGER_OPS = ("bit_or", "bit_xor", "bit_and", "shift_left", "shift_right", "invert", "mod")

_SYMBOLS = {
    "bit_or": "|",
    "bit_xor": "^",
    "bit_and": "&",
    "shift_left": "<<",
    "shift_right": ">>",
    "add": "+",
    "sub": "-",
    "mul": "*",
    "div": "/",
    "mod": "%",
    "neg": "-",
    "pos": "+",
    "invert": "~",
}

_OPERATIONS: dict[str, Callable[[Any, Any], Any]] = {
    "bit_or": lambda a, b: a | b,
    "bit_xor": lambda a, b: a ^ b,
    "bit_and": lambda a, b: a & b,
    "shift_left": lambda a, b: a << b,
    "shift_right": lambda a, b: a >> b,
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
}
