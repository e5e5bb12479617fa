"""Forward declarations and recursive types through sequences and optional members."""


def test_recursive_structure(case):
    module = case("forward").module
    tree = module.Tree(roots=[{"name": "a", "children": [{"name": "b"}]}])
    assert tree.roots[0].children[0].name == "b"
    assert module.Tree.model_validate_json(tree.model_dump_json()) == tree


def test_used_before_definition(case):
    compiled = case("forward")
    assert 'Nodes = list["Node"]' in compiled.source
    visit = compiled.module.VISITOR_INTERFACE.operations["visit"]
    assert visit.args_model(node={"name": "x"}).node.name == "x"
    assert compiled.module.VISITOR_INTERFACE.operations["all"].reply_model(result=[]).result == []
