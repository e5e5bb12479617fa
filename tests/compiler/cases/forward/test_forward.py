"""Forward declarations and recursive types through sequences and optional members."""


def test_recursive_structure(case):
    module = case("forward").module
    tree = module.Tree(roots=[{"name": "a", "children": [{"name": "b"}]}])
    assert tree.roots[0].children[0].name == "b"
    assert module.Tree.model_validate_json(tree.model_dump_json()) == tree
    assert "visit" in module.VISITOR_INTERFACE.operations
