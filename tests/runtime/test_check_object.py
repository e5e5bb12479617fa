from __future__ import annotations

import pytest

from o2ca2.testing import check_object
from o2ca2.testing.demo import Counter


def test_demo_object_passes():
    assert check_object(Counter()) == []


def test_wrong_signature_is_reported():
    class Bad(Counter):
        def add(self):  # missing n
            return 0

    with pytest.raises(AssertionError, match=r"add: .*does not take \(n\)"):
        check_object(Bad())


def test_not_a_skeleton():
    with pytest.raises(AssertionError, match="does not implement"):
        check_object(object())
