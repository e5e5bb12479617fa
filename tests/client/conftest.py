import pytest

from o2ca2.testing import o2ca2_memory, o2ca2_zenoh  # noqa: F401 - the fixtures
from o2ca2.testing.demo import Counter


@pytest.fixture
def counter_impl():
    return Counter()
