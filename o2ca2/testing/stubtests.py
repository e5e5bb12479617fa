"""Generated stub tests: drive every operation of a stub against an implementation, in memory.

``stub_cases(StubClass)`` lists the cases of one interface; ``case.run(impl)`` runs one on a fresh
in-memory system (the call crosses the codec):

- ``roundtrip``: a call with example arguments returns a reply of the right type (or a declared
  exception); a ``RemoteError`` or ``InvalidArgument`` fails it;
- ``invalid``: every argument constraint (bounds, lengths, types, enum members) is rejected with
  ``InvalidArgument`` naming the operation and the field, by the stub and by the object;
- ``raises``: each declared exception, raised by the operation, arrives as its class;
- ``oneway``: a oneway call returns at once even if the operation is slow;
- ``timeout``: a call that outlives its timeout raises ``CallTimeout``.

``emit_stub_tests(module, stubs)`` writes the pytest module ``o2ca2 stub-tests`` generates; it
expects a fixture ``<snake_case_interface>_impl`` returning a fresh implementation.

An implementation may set a class attribute ``o2ca2_examples = {"op": {"arg": value}}`` to give
the arguments its round-trip and error cases use (``{"op": None}`` skips that operation's
round trip, e.g. for an operation that needs peers).
"""

from __future__ import annotations

import contextlib
import inspect
import json
import re
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from o2ca2 import errors
from o2ca2.interface import OperationSpec, Stub
from o2ca2.testing.examples import NoExample, constraint_violations, example

__all__ = ["StubCase", "emit_stub_tests", "fixture_name", "stub_cases", "write_stub_tests"]


def fixture_name(stub_cls: type[Stub]) -> str:
    """``actuators::Thruster`` → ``thruster_impl``."""
    short = stub_cls.interface.name.rsplit("::", 1)[-1]
    return re.sub(r"(?<!^)(?=[A-Z])", "_", short).lower() + "_impl"


def _example_args(op: OperationSpec) -> dict[str, Any]:
    return {p.name: example(p.annotation) for p in op.parameters if p.direction != "out"}


@dataclass
class StubCase:
    """One generated test case."""

    kind: str
    stub_cls: type[Stub]
    op: OperationSpec
    detail: str = ""
    value: Any = None

    def __str__(self) -> str:
        return f"{self.op.name}-{self.kind}" + (f"-{self.detail}" if self.detail else "")

    def run(self, impl: Any) -> None:
        """Run the case against ``impl`` (a fresh object implementing the skeleton)."""
        from o2ca2.config import SystemConfig
        from o2ca2.testing.harness import memory_system

        impl.step = lambda tick: None  # stub tests exercise requests, not the periodic work
        with memory_system(SystemConfig(priorities="off", default_timeout_s=2.0)) as h:
            h.serve(impl, "impl")
            stub = h.connect("impl", self.stub_cls)
            getattr(self, f"_{self.kind}")(h, impl, stub)

    # ---------------------------------------------------------------------------- kinds

    def _call(self, stub: Stub, args: dict[str, Any], timeout: float | None = None) -> Any:
        # the stub's own method (what generated code offers); _invoke for a hand-written stub
        # that maps the operation to something else (e.g. an attribute to a property)
        method = inspect.getattr_static(type(stub), self.op.method, None)
        if inspect.isfunction(method):
            return getattr(stub, self.op.method)(**args, timeout=timeout)
        return stub._invoke(self.op.name, timeout, **args)

    def _args(self, impl: Any) -> dict[str, Any]:
        given = getattr(impl, "o2ca2_examples", {}).get(self.op.name)
        return _example_args(self.op) if given is None else dict(given)

    def _roundtrip(self, h: Any, impl: Any, stub: Stub) -> None:
        if getattr(impl, "o2ca2_examples", {}).get(self.op.name, ...) is None:
            import pytest

            pytest.skip(f"{self.op.name}: round trip skipped by o2ca2_examples")
        # a declared refusal is a valid answer to arbitrary arguments
        with contextlib.suppress(errors.IdlException, errors.Disabled, errors.Busy):
            self._call(stub, self._args(impl))

    def _invalid(self, h: Any, impl: Any, stub: Stub) -> None:
        field = self.detail.split(":")[0]
        args = {**self._args(impl), field: self.value}
        try:
            self._call(stub, args)
        except errors.InvalidArgument as exc:
            assert exc.operation == self.op.name and field in exc.detail, str(exc)
        else:
            raise AssertionError(f"{self}: the stub accepted {self.value!r}")
        if self.op.oneway:
            return  # oneway calls get no reply, not even an error
        # the object itself must reject it too (a client that skips validation)
        payload = json.dumps(_jsonable(args)).encode()
        reply = h.client.transport.query(
            h.client.keys.call("o2ca2/obj/impl", self.op.name), payload, None, 2.0
        )
        assert not reply.ok, f"{self}: the object accepted {self.value!r}"
        body = json.loads(reply.payload)
        assert body["code"] == "invalid_argument" and field in body["message"], body

    def _raises(self, h: Any, impl: Any, stub: Stub) -> None:
        exc_cls = next(e for e in self.op.raises if e.__name__ == self.detail)
        members = {
            name: example(f.annotation) for name, f in exc_cls.fields_model.model_fields.items()
        }
        _patch(impl, self.op, lambda *a: (_ for _ in ()).throw(exc_cls(**members)))
        try:
            self._call(stub, self._args(impl))
        except exc_cls:
            return
        raise AssertionError(f"{self}: {exc_cls.__name__} did not arrive")

    def _oneway(self, h: Any, impl: Any, stub: Stub) -> None:
        _patch(impl, self.op, lambda *a: time.sleep(0.6))
        t0 = time.monotonic()
        assert self._call(stub, self._args(impl)) is None
        assert time.monotonic() - t0 < 0.4, f"{self}: a oneway call waited"

    def _timeout(self, h: Any, impl: Any, stub: Stub) -> None:
        _patch(impl, self.op, lambda *a: time.sleep(0.35))
        try:
            self._call(stub, self._args(impl), timeout=0.1)
        except errors.CallTimeout as exc:
            assert exc.operation == self.op.name
            return
        raise AssertionError(f"{self}: no CallTimeout")


def _patch(impl: Any, op: OperationSpec, fn: Callable[..., Any]) -> None:
    object.__setattr__(impl, op.method, fn)


def _jsonable(value: Any) -> Any:
    import enum

    from pydantic import BaseModel

    if isinstance(value, BaseModel):
        return value.model_dump(mode="json")
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, bytes):
        return value.decode("latin-1")
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return value


def stub_cases(stub_cls: type[Stub]) -> list[StubCase]:
    """Every case for ``stub_cls``'s interface (operations without example arguments skip the
    cases that need them)."""
    cases: list[StubCase] = []
    for op in stub_cls.interface.operations.values():
        try:
            _example_args(op)
        except NoExample:
            continue
        cases.append(StubCase("oneway" if op.oneway else "roundtrip", stub_cls, op))
        for p in op.parameters:
            if p.direction == "out":
                continue
            for label, value in constraint_violations(p.annotation):
                cases.append(StubCase("invalid", stub_cls, op, f"{p.name}:{label}", value))
        for exc in op.raises:
            cases.append(StubCase("raises", stub_cls, op, exc.__name__))
        if not op.oneway and op.kind == "operation":
            cases.append(StubCase("timeout", stub_cls, op))
    return cases


_TEMPLATE = '''\
# Generated by `o2ca2 stub-tests` from {module} — do not edit.
"""Stub tests of {names}: every operation, on the in-memory transport."""

import pytest

{import_lines}
{blocks}'''

_BLOCK = '''

@pytest.mark.timeout(60)
@pytest.mark.parametrize("case", stub_cases({stub}), ids=str)
def test_{snake}(case, {fixture}):
    """{idl}; needs the fixture ``{fixture}`` (a fresh implementation)."""
    case.run({fixture})
'''


def emit_stub_tests(module: str, stubs: list[type[Stub]]) -> str:
    """The source of a pytest module testing ``stubs`` (classes of the generated ``module``)."""
    blocks = "".join(
        _BLOCK.format(
            stub=s.__name__,
            snake=fixture_name(s)[: -len("_impl")],
            fixture=fixture_name(s),
            idl=s.interface.name,
        )
        for s in stubs
    )
    lines = sorted(
        [
            "from o2ca2.testing.stubtests import stub_cases",
            f"from {module} import {', '.join(sorted(s.__name__ for s in stubs))}",
        ]
    )
    return _TEMPLATE.format(
        module=module,
        names=", ".join(s.interface.name for s in stubs),
        import_lines="\n".join(lines),
        blocks=blocks,
    )


def write_stub_tests(modules: list[str], out_dir: str | Path) -> list[tuple[Path, list[str]]]:
    """Write ``test_<module>_stubs.py`` into ``out_dir`` for each generated module (a dotted
    name such as ``idl.actuators.thruster``, or the path of its ``.idl``); returns each file
    with the fixtures it needs. For ``o2ca2 idl compile --emit-tests DIR`` too."""
    import importlib
    import inspect

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for target in modules:
        name = str(target)
        if name.endswith(".idl"):  # idl/actuators/thruster.idl -> idl.actuators.thruster
            name = ".".join(Path(name).with_suffix("").parts)
        module = importlib.import_module(name)
        stubs = [
            c
            for _, c in inspect.getmembers(module, inspect.isclass)
            if issubclass(c, Stub) and c is not Stub and c.__module__ == module.__name__
        ]
        if not stubs:
            raise errors.ConfigError(f"{target}: no generated stub in {name}")
        path = out / f"test_{name.rsplit('.', 1)[-1]}_stubs.py"
        path.write_text(emit_stub_tests(name, stubs))
        written.append((path, [fixture_name(s) for s in stubs]))
    return written
