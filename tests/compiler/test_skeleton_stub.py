"""For every interface of the project and of the cases: the skeleton is abstract in exactly
the IDL's operations (a partial implementation cannot be instantiated) and the stub's
signatures match the operations table."""

from __future__ import annotations

import inspect
from functools import cache
from pathlib import Path
from typing import Any

import pytest

from o2ca2.compiler import load
from o2ca2.interface import InterfaceSpec, Skeleton, Stub

HERE = Path(__file__).parent
ROOT = HERE.parents[1]
FILES = sorted((ROOT / "idl").rglob("*.idl")) + sorted((HERE / "cases").glob("*/*.idl"))


@cache
def interfaces(path: Path) -> list[tuple[InterfaceSpec, type, type]]:
    dirs = [ROOT / "idl", path.parent, path.parent / "include"]
    module = load(path, dirs)
    found = []
    for name in module.__all__:
        spec = getattr(module, name)
        if isinstance(spec, InterfaceSpec):
            base = name.removesuffix("_INTERFACE")
            skeleton = next(
                getattr(module, n)
                for n in module.__all__
                if n.endswith("Skeleton") and getattr(module, n).interface is spec
            )
            stub = next(
                getattr(module, n)
                for n in module.__all__
                if n.endswith("Stub") and getattr(module, n).interface is spec
            )
            assert base
            found.append((spec, skeleton, stub))
    return found


CASES = [(path, i) for path in FILES for i in range(len(interfaces(path)))]


@pytest.mark.parametrize(("path", "index"), CASES, ids=[f"{p.stem}-{i}" for p, i in CASES])
def test_skeleton_and_stub_match_the_operations(path: Path, index: int) -> None:
    spec, skeleton, stub = interfaces(path)[index]
    assert issubclass(skeleton, Skeleton) and issubclass(stub, Stub)
    methods = {op.method for op in spec.operations.values()}
    expected = methods | ({"step"} if spec.periodic else set())
    assert skeleton.__abstractmethods__ == expected
    with pytest.raises(TypeError):
        skeleton()
    for op in spec.operations.values():
        inputs = [p.name for p in op.parameters if p.direction != "out"]
        stub_parameters = inspect.signature(getattr(stub, op.method)).parameters
        assert list(stub_parameters) == ["self", *inputs, "timeout"], op.name
        assert stub_parameters["timeout"].kind is inspect.Parameter.KEYWORD_ONLY
        skeleton_parameters = inspect.signature(getattr(skeleton, op.method)).parameters
        assert list(skeleton_parameters) == ["self", *inputs], op.name
        assert list(op.args_model.model_fields) == inputs
        reply: list[Any] = ["result"] if op.has_result else []
        assert list(op.reply_model.model_fields) == reply + list(op.out_names)


@pytest.mark.parametrize(("path", "index"), CASES[:1] + CASES[-1:])
def test_one_missing_method_is_enough_to_fail(path: Path, index: int) -> None:
    spec, skeleton, _ = interfaces(path)[index]
    required = sorted(skeleton.__abstractmethods__)
    for missing in required:
        body = {name: (lambda self, *a, **k: None) for name in required if name != missing}
        partial = type("Partial", (skeleton,), body)
        with pytest.raises(TypeError, match=missing):
            partial()
    complete = type("Complete", (skeleton,), {n: (lambda self, *a, **k: None) for n in required})
    assert complete().interface is spec
