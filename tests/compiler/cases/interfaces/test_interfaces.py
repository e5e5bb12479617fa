"""Interfaces: operations table, skeleton (abstract), stub (typed, delegates), defaults."""

import inspect

import pytest

from o2ca2.interface import OperationSpec, Skeleton, Stub, Tick, unpack_reply


class RecordingCaller:
    """A Caller that records calls and answers with a fixed reply."""

    def __init__(self, reply_values=None):
        self.calls = []
        self.reply_values = reply_values or {}

    def call(self, op: OperationSpec, args, timeout_s):
        self.calls.append((op.name, args.model_dump(), timeout_s))
        if op.oneway:
            return None
        fields = op.reply_model.model_fields
        return op.reply_model(**{k: v for k, v in self.reply_values.items() if k in fields})


def test_operations_table(case):
    spec = case("interfaces").module.THRUSTER_INTERFACE
    assert spec.name == "robot::Thruster"
    assert list(spec.operations) == [
        "set_velocity",
        "measure",
        "limits",
        "last",
        "ping",
        "enable",
        "_get_reading",
        "_get_gain",
        "_set_gain",
    ]
    set_velocity = spec.operations["set_velocity"]
    assert set_velocity.timeout_s == 0.2 and set_velocity.has_result is False
    assert [e.idl_name for e in set_velocity.raises] == ["robot::OutOfRange", "robot::Jammed"]
    assert set_velocity.doc == "Set the velocity set-point."
    assert spec.operations["ping"].oneway
    assert spec.operations["enable"].allowed_when_disabled
    assert spec.operations["_get_reading"].allowed_when_disabled
    assert not spec.operations["_set_gain"].allowed_when_disabled
    assert spec.operations["_set_gain"].method == "set_gain"
    assert spec.operations["_get_gain"].timeout_s == spec.operations["_set_gain"].timeout_s == 0.05
    measure = spec.operations["measure"]
    assert list(measure.args_model.model_fields) == ["samples", "label"]
    assert list(measure.reply_model.model_fields) == ["result", "mean", "label"]
    assert measure.out_names == ("mean", "label")


def test_interface_defaults(case):
    module = case("interfaces").module
    spec = module.THRUSTER_INTERFACE
    assert (spec.period_s, spec.priority, spec.published) == (0.1, 20, ("reading",))
    assert set(spec.exceptions) == {"robot::OutOfRange", "robot::Jammed"}
    assert spec.doc == "A thruster."
    smart = module.SMART_INTERFACE
    assert smart.bases == ("robot::Thruster",) and smart.period_s == 0.1
    assert smart.operations["calibrate"].timeout_s == 1.5
    assert smart.operations["set_velocity"].timeout_s == 0.2
    assert set(spec.operations) < set(smart.operations)


def test_partial_skeleton_cannot_be_instantiated(case):
    module = case("interfaces").module

    class Partial(module.ThrusterSkeleton):
        def set_velocity(self, rpm: float) -> None:
            pass

    with pytest.raises(TypeError, match="abstract"):
        Partial()
    missing = module.ThrusterSkeleton.__abstractmethods__
    assert missing == {
        "step",
        "set_velocity",
        "measure",
        "limits",
        "last",
        "ping",
        "enable",
        "reading",
        "gain",
        "set_gain",
    }
    assert module.SmartSkeleton.__abstractmethods__ == missing | {"calibrate"}


def test_complete_skeleton(case):
    module = case("interfaces").module
    methods = {
        name: (lambda self, *a, **k: None) for name in module.SmartSkeleton.__abstractmethods__
    }
    complete = type("Complete", (module.SmartSkeleton,), methods)
    obj = complete()
    assert isinstance(obj, Skeleton) and obj.interface is module.SMART_INTERFACE
    assert obj.step(Tick(0, 0.0, 0.0, 0.1)) is None


def test_signatures_match_idl(case):
    module = case("interfaces").module
    stub_sig = inspect.signature(module.ThrusterStub.measure)
    assert list(stub_sig.parameters) == ["self", "samples", "label", "timeout"]
    assert stub_sig.parameters["timeout"].kind is inspect.Parameter.KEYWORD_ONLY
    assert stub_sig.return_annotation == "tuple[Int32, float, str]"
    skeleton_sig = inspect.signature(module.ThrusterSkeleton.measure)
    assert list(skeleton_sig.parameters) == ["self", "samples", "label"]
    for name, op in module.SMART_INTERFACE.operations.items():
        stub_params = list(inspect.signature(getattr(module.SmartStub, op.method)).parameters)
        expected = [p.name for p in op.parameters if p.direction != "out"]
        assert stub_params == ["self", *expected, "timeout"], name


def test_stub_delegates(case):
    module = case("interfaces").module
    caller = RecordingCaller({"result": 3, "mean": 1.5, "label": "x"})
    stub = module.ThrusterStub(caller, "thruster_x1")
    assert isinstance(stub, Stub)
    assert stub.measure(5, "a", timeout=0.5) == (3, 1.5, "x")
    assert caller.calls[-1] == ("measure", {"samples": 5, "label": "a"}, 0.5)
    stub.set_velocity(100.0)
    assert caller.calls[-1] == ("set_velocity", {"rpm": 100.0}, 0.2)
    stub.ping(1)
    stub.set_gain(2.0)
    assert caller.calls[-1][:2] == ("_set_gain", {"value": 2.0})


def test_reply_mapping(case):
    spec = case("interfaces").module.THRUSTER_INTERFACE
    limits, last = spec.operations["limits"], spec.operations["last"]
    assert unpack_reply(limits, limits.reply_model(low=1, high=2)) == (1.0, 2.0)
    assert unpack_reply(last, last.reply_model(value=1)) == 1.0


def test_version_hash(case):
    spec = case("interfaces").module.THRUSTER_INTERFACE
    assert len(spec.version_hash) == 16
    assert "interface robot::Thruster" in spec.idl_text and "struct robot::Reading" in spec.idl_text
