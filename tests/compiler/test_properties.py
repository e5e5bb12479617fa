"""Property tests: random values of every generated type round-trip through JSON, and values
outside an IDL constraint are rejected with a message naming the field.

Values are drawn from the compiler's own model of each case (not from the generated code), so
the generated constraints are checked against what the IDL says.
"""

from __future__ import annotations

import importlib
from functools import cache
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel, ValidationError

from o2ca2.compiler import Compiler, load
from o2ca2.compiler import model as m
from o2ca2.compiler.annotations import annotation_value
from o2ca2.compiler.check import _all_members
from o2ca2.compiler.constants import underlying
from o2ca2.compiler.naming import NameTable, exported_decls

CASES = Path(__file__).parent / "cases"
ROOT = Path(__file__).resolve().parents[2]
CASE_NAMES = sorted(p.name for p in CASES.iterdir() if (p / f"{p.name}.idl").is_file())
PROJECT = sorted(
    "project:" + str(p.relative_to(ROOT / "idl").with_suffix(""))
    for p in (ROOT / "idl").rglob("*.idl")
)
TEXT = st.characters(exclude_categories=("Cs",))
MAX_DEPTH = 3


class Drawer:
    """Builds hypothesis strategies of JSON-like values for the types of one compiled case."""

    def __init__(self, idl: m.IdlFile, module: Any) -> None:
        self.names = NameTable(idl)
        self.module = module

    def python(self, decl: m.Decl) -> Any:
        """The generated class of ``decl`` (from the module of the file that declares it)."""
        module = self.module
        if not self.names.is_local(decl):
            module = importlib.import_module(self.names.module_of(decl))
        return getattr(module, self.names.home_name(decl))

    def type_(self, type_: m.TypeNode | None, dims: list[int], depth: int) -> st.SearchStrategy:
        if dims:
            inner = self.type_(type_, dims[1:], depth)
            return st.lists(inner, min_size=dims[0], max_size=dims[0])
        if isinstance(type_, m.NamedType) and isinstance(type_.target, m.Typedef):
            typedef = type_.target
            return self.ranged(typedef, typedef.type, typedef.dims, depth)
        target = underlying(type_)
        if isinstance(target, m.BasicType):
            return self.basic(target.kind)
        if isinstance(target, m.StringType):
            return st.text(TEXT, max_size=target.bound if target.bound is not None else 8)
        if isinstance(target, m.SequenceType):
            bound = min(target.bound if target.bound is not None else 3, 3)
            element = underlying(target.element)
            if isinstance(element, m.BasicType) and element.kind == "octet":
                return st.binary(max_size=bound)
            if depth >= MAX_DEPTH:
                return st.just([])
            return st.lists(self.type_(target.element, [], depth + 1), max_size=bound)
        if isinstance(target, m.Typedef):  # a typedef of an array
            return self.type_(target.type, target.dims, depth)
        if isinstance(target, m.Enum):
            return st.sampled_from(list(self.python(target)))
        if isinstance(target, m.Struct):
            return self.struct(target, depth + 1)
        if isinstance(target, m.Union_):
            return self.union(target, depth + 1)
        raise AssertionError(f"no strategy for {target}")

    def basic(self, kind: str) -> st.SearchStrategy:
        if kind in m.INTEGER_RANGES:
            low, high = m.INTEGER_RANGES[kind]
            return st.integers(low, high)
        if kind in m.FLOAT_KINDS:
            return st.floats(allow_nan=False, allow_infinity=False)
        if kind == "boolean":
            return st.booleans()
        return st.text(TEXT, min_size=1, max_size=1)

    def member(self, member: m.Member, depth: int) -> st.SearchStrategy:
        optional = member.annotation("optional") is not None
        if optional and depth >= MAX_DEPTH:
            return st.none()
        values = self.ranged(member, member.type, member.dims, depth)
        return st.none() | values if optional else values

    def ranged(
        self, decl: m.Decl, type_: m.TypeNode | None, dims: list[int], depth: int
    ) -> st.SearchStrategy:
        """Values of ``type_`` within the ``@range`` of ``decl`` (a member or a typedef)."""
        low = annotation_value(decl, "range", "min")
        high = annotation_value(decl, "range", "max")
        target = underlying(type_)
        if (low is None and high is None) or dims or not isinstance(target, m.BasicType):
            return self.type_(type_, dims, depth)
        if target.kind in m.FLOAT_KINDS:
            return st.floats(low, high, allow_nan=False, allow_infinity=False)
        type_low, type_high = m.INTEGER_RANGES[target.kind]
        return st.integers(type_low if low is None else low, type_high if high is None else high)

    def struct(self, struct: m.Struct | m.ExceptionDef, depth: int) -> st.SearchStrategy:
        members = _all_members(struct) if isinstance(struct, m.Struct) else struct.members
        return st.fixed_dictionaries({x.name: self.member(x, depth) for x in members})

    def union(self, union: m.Union_, depth: int) -> st.SearchStrategy:
        options = []
        for case in union.cases:
            for label in case.labels:
                value = (
                    self.python(label.enum)[label.enumerator.name]
                    if isinstance(label, m.EnumValue)
                    else label
                )
                options.append(
                    st.fixed_dictionaries(
                        {
                            "discriminator": st.just(value),
                            case.member.name: self.member(case.member, depth),
                        }
                    )
                )
        return st.one_of(options) if options else st.just({})


@cache
def compiled(name: str) -> tuple[m.IdlFile, Any]:
    """A case folder by name, or a project file as ``project:<category>/<file>``."""
    if name.startswith("project:"):
        path = ROOT / "idl" / (name.removeprefix("project:") + ".idl")
        dirs = [ROOT / "idl"]
    else:
        folder = CASES / name
        path = folder / f"{name}.idl"
        dirs = [folder, folder / "include"]
    return Compiler(dirs).parse(path), load(path, dirs)


@cache
def model_types(name: str) -> list[tuple[str, m.Decl]]:
    idl, _ = compiled(name)
    return [
        (f"{name}.{d.name}", d)
        for d in exported_decls(idl.definitions)
        if isinstance(d, (m.Struct, m.Union_, m.ExceptionDef))
    ]


ALL_TYPES = [item for name in CASE_NAMES + PROJECT for item in model_types(name)]


@pytest.mark.parametrize("label", [label for label, _ in ALL_TYPES])
def test_json_round_trip(label: str) -> None:
    case_name = label.rsplit(".", 1)[0]
    idl, module = compiled(case_name)
    drawer = Drawer(idl, module)
    decl = next(d for lbl, d in model_types(case_name) if lbl == label)
    model: type[BaseModel] = drawer.python(decl)
    if isinstance(decl, m.ExceptionDef):
        model = model.fields_model
        strategy = drawer.struct(decl, 0)
    elif isinstance(decl, m.Union_):
        strategy = drawer.union(decl, 0)
    else:
        strategy = drawer.struct(decl, 0)

    @settings(max_examples=15, deadline=None, suppress_health_check=list(HealthCheck))
    @given(strategy)
    def round_trip(data: dict[str, Any]) -> None:
        value = model.model_validate(data)
        assert model.model_validate_json(value.model_dump_json()) == value
        assert model.model_validate(value.model_dump()) == value

    round_trip()


def out_of_range_cases() -> list[tuple[str, str, Any]]:
    """(case.Type, member, a value breaking its constraint) for every constrained member."""
    found = []
    for label, decl in ALL_TYPES:
        if not isinstance(decl, m.Struct):
            continue
        for member in _all_members(decl):
            bad = breaking_value(member)
            if bad is not None:
                found.append((label, member.name, bad))
    return found


def breaking_value(member: m.Member) -> Any:
    if member.dims:
        return [None] * (member.dims[0] + 1)
    high = annotation_value(member, "range", "max")
    if high is not None:
        return high + 1
    target = underlying(member.type)
    if isinstance(target, m.BasicType) and target.kind in m.INTEGER_RANGES:
        return m.INTEGER_RANGES[target.kind][1] + 1
    if isinstance(target, m.StringType) and target.bound is not None:
        return "x" * (target.bound + 1)
    if isinstance(target, m.SequenceType) and target.bound is not None:
        element = underlying(target.element)
        if isinstance(element, m.BasicType) and element.kind == "octet":
            return b"x" * (target.bound + 1)
        return [] if target.bound is None else [None] * (target.bound + 1)
    return None


@pytest.mark.parametrize(("label", "member", "bad"), out_of_range_cases())
def test_out_of_range_rejected_naming_the_field(label: str, member: str, bad: Any) -> None:
    case_name = label.rsplit(".", 1)[0]
    idl, module = compiled(case_name)
    decl = next(d for lbl, d in model_types(case_name) if lbl == label)
    model = Drawer(idl, module).python(decl)
    with pytest.raises(ValidationError) as caught:
        model(**{member: bad})
    assert member in str(caught.value)
    locations = {error["loc"][0] for error in caught.value.errors()}
    assert locations == {member}


def test_there_are_enough_cases() -> None:
    assert len(ALL_TYPES) >= 20 and len(out_of_range_cases()) >= 30
