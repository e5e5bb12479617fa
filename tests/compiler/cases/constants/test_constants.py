"""Constants: every literal kind, constant expressions, enum-valued constants."""


def test_values(case):
    module = case("constants").module
    assert module.BASE == 10
    assert module.DERIVED == (10 * 3 + 4) // 2 - 10 % 3
    assert module.MASK == (1 << 4) | 0x3 & ~0 ^ 1
    assert module.SHIFTED == 64
    assert module.NEGATIVE == -3  # C truncation toward zero
    assert module.OCTAL == 15
    assert module.HALF == 0.5 and module.EXP == 1500.0
    assert module.ENABLED is True and module.DISABLED is False
    assert module.NAME == "uris-robot" and module.LETTER == "x"
    assert module.START is module.Mode.RUN and module.QUALIFIED is module.Mode.IDLE
    assert module.BIG == 2**63 - 1


def test_exported(case):
    module = case("constants").module
    assert {"BASE", "NAME", "START"} <= set(module.__all__)
