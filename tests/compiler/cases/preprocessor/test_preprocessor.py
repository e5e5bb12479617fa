"""Preprocessing: include guards accepted silently, #pragma ignored with a warning."""


def test_guards_and_pragma(case):
    compiled = case("preprocessor")
    assert compiled.module.Kept(value=1).value == 1
    assert compiled.warnings() == [
        "tests/compiler/cases/preprocessor/preprocessor.idl:3:1: warning: #pragma ignored: once"
    ] or compiled.warnings()[0].endswith("preprocessor.idl:3:1: warning: #pragma ignored: once")
