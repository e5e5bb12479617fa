"""Structs: several declarators per line, nested structs, IDL 4 inheritance."""


def test_several_declarators(case):
    point = case("structs").module.Point(x=1, y=2, a=1, b=2, c=3)
    assert (point.x, point.y, point.a, point.b, point.c) == (1.0, 2.0, 1, 2, 3)


def test_inheritance_is_subclass(case):
    module = case("structs").module
    assert issubclass(module.Point3, module.Point)
    assert list(module.Point3.model_fields) == ["x", "y", "a", "b", "c", "z"]


def test_nested_default_is_fresh_instance(case):
    module = case("structs").module
    one, two = module.Segment(), module.Segment()
    assert one.start == module.Point() and one.start is not two.start


def test_json_round_trip(case):
    module = case("structs").module
    segment = module.Segment(start={"x": 1.5}, end=module.Point(y=-2))
    assert module.Segment.model_validate_json(segment.model_dump_json()) == segment


def test_members_named_like_model_methods(case):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = case("structs").module.Shadowing
    value = model(json=1, copy=2, schema=3, validate=4)
    assert model.model_validate_json(value.model_dump_json()) == value
