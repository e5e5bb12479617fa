"""IDL comments become docstrings of modules, classes, fields and methods."""


def test_docstrings(case):
    module = case("comments").module
    assert module.__doc__.startswith("Module docstring\nfrom a block comment.")
    assert module.Thing.__doc__ == "A documented struct."
    assert module.Thing.model_fields["size"].description == "The size of the thing."
    assert module.Thing.model_fields["count"].description == "how many"
    assert module.Mode.__doc__ == "Modes, documented."
    assert module.DoerSkeleton.__doc__ == "A documented interface."
    assert module.DoerSkeleton.act.__doc__ == "Do it now."
    assert module.DOER_INTERFACE.operations["act"].doc == "Do it now."


def test_one_line_declarations(case):
    module = case("comments").module
    assert module.OneLine.__doc__ == "A one-line enum: its enumerators do not repeat this."
    assert "repeat" not in case("comments").source.split("class OneLine")[1].split("FIRST")[1]
