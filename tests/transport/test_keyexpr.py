from __future__ import annotations

import pytest

from o2ca2.transport.keyexpr import Keys, check_name, intersects


@pytest.mark.parametrize(
    ("a", "b", "expected"),
    [
        ("a/b/c", "a/b/c", True),
        ("a/*/c", "a/b/c", True),
        ("a/**", "a/b/c", True),
        ("a/**", "a", True),
        ("a/*", "a/b/c", False),
        ("o2ca2/obj/x/**", "o2ca2/obj/x/call/add", True),
        ("o2ca2/obj/x/**", "o2ca2/obj/xy/call/add", False),
        ("o2ca2/alive/*", "o2ca2/alive/thruster_x1", True),
        ("**/c", "a/b/c", True),
        ("a/*/c", "a/**", True),
    ],
)
def test_intersects(a, b, expected):
    assert intersects(a, b) is expected
    assert intersects(b, a) is expected


def test_key_scheme():
    k = Keys("o2ca2")
    root = k.object_root("thruster_x1")
    assert root == "o2ca2/obj/thruster_x1"
    assert k.call(root, "set_velocity") == "o2ca2/obj/thruster_x1/call/set_velocity"
    assert k.meta(root, "status") == "o2ca2/obj/thruster_x1/meta/status"
    assert k.attribute(root, "reading") == "o2ca2/obj/thruster_x1/attr/reading"
    assert k.notification(root, "deadline_missed").endswith("/notify/deadline_missed")
    assert k.token("thruster_x1") == "o2ca2/alive/thruster_x1"
    assert k.naming_root() == "o2ca2/ns"


@pytest.mark.parametrize("bad", ["", "a/b", "a*", "@x", "a b", "a?b", "a$b"])
def test_bad_names_rejected(bad):
    with pytest.raises(ValueError):
        check_name(bad)
