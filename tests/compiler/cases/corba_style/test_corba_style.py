"""A CORBA-style IDL file compiles: pragma (warned), guards, typedefs, inheritance, inout."""

import inspect


def test_corba_file(case):
    compiled = case("corba_style")
    module = compiled.module
    assert any("#pragma ignored" in w for w in compiled.warnings())
    assert module.MAX_ITEMS == 255
    spec = module.CONTROLLER_INTERFACE
    assert list(spec.operations)[:3] == ["_get_count", "_get_owner", "_set_owner"]
    assert spec.bases == ("Robotics::Registry",)
    swap = spec.operations["swap"]
    assert list(swap.reply_model.model_fields) == ["result", "a", "b"]
    signature = inspect.signature(module.RegistryStub.swap)
    assert list(signature.parameters) == ["self", "a", "b", "timeout"]
    assert signature.return_annotation == "tuple[bool, Item, Item]"
