import pytest

from o2ca2.testing.demo import Counter


@pytest.fixture
def counter_impl():
    return Counter()
