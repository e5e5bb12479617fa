"""IDL names that are Python keywords become ``name_`` in Python; JSON keeps the IDL name."""

import inspect


def test_members(case):
    module = case("keywords").module
    value = module.Transition(from_=1, to=2)
    assert value.model_dump(mode="json") == {"from": 1, "to": 2, "class": 0, "lambda": []}
    assert module.Transition.model_validate({"from": 3}).from_ == 3
    assert module.Transition.model_validate_json(value.model_dump_json()) == value


def test_enumerators_and_union_branches(case):
    module = case("keywords").module
    assert module.Kind.None_ == 0 and module.Kind.pass_ == 2
    union = module.U.model_validate({"discriminator": 2, "yield": 2.0})
    assert union.yield_ == 2.0 and union.active_branch() == "yield_"


def test_operations_and_exceptions(case):
    module = case("keywords").module
    op = module.I_INTERFACE.operations["from"]
    assert op.method == "from_" and [p.name for p in op.parameters] == ["global_", "return_"]
    assert op.args_model(global_=1).model_dump() == {"global": 1}
    signature = inspect.signature(module.IStub.from_)
    assert list(signature.parameters) == ["self", "global_", "timeout"]
    assert module.I_INTERFACE.operations["_get_with"].method == "with_"
    assert module.E(def_="x").def_ == "x"
