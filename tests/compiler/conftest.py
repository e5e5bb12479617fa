"""Fixtures of the compiler tests: compile a case folder in memory and import the result."""

from __future__ import annotations

import types
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import pytest

from o2ca2.compiler import Compiler, load
from o2ca2.compiler.diagnostics import Diagnostics
from o2ca2.compiler.model import IdlFile

CASES = Path(__file__).parent / "cases"
ERRORS = Path(__file__).parent / "errors"


@dataclass
class CompiledCase:
    """A compiled case: the generated module, its source, the model and the warnings."""

    module: types.ModuleType
    source: str
    idl: IdlFile
    diagnostics: Diagnostics

    def warnings(self) -> list[str]:
        return [str(w) for w in self.diagnostics.warnings]


@cache
def compile_case(name: str, file: str | None = None) -> CompiledCase:
    """Compile ``cases/<name>/<file or name>.idl`` (its folder is an include directory).

    Compiled once per test session: tests must not change the module they get.
    """
    folder = CASES / name
    path = folder / f"{file or name}.idl"
    compiler = Compiler([folder, folder / "include"])
    source = compiler.source(path)
    idl = compiler.parse(path)
    module = load(path, [folder, folder / "include"])
    return CompiledCase(module, source, idl, compiler.diagnostics)


@pytest.fixture
def case() -> Callable[..., CompiledCase]:
    """``case("structs")`` compiles the case folder of that name."""
    return compile_case
