"""ZenohTransport's querier cache: lock-free hits, bounded, emptied at close (one Zenoh peer)."""

from __future__ import annotations

import pytest

from o2ca2.config import ZenohConfig
from o2ca2.transport import zenoh_transport
from o2ca2.transport.base import NoRoute
from o2ca2.transport.zenoh_transport import ZenohTransport

pytestmark = [pytest.mark.zenoh, pytest.mark.timeout(60)]


@pytest.fixture
def transport():
    tr = ZenohTransport(ZenohConfig(mode="peer", listen=("tcp/127.0.0.1:0",)))
    yield tr
    tr.close()


def test_same_key_and_timeout_reuse_one_querier(transport):
    a = transport._querier("t/q/a", 0.5)
    assert transport._querier("t/q/a", 0.5) is a
    assert transport._querier("t/q/a", 0.495) is a  # rounded up to the same 10 ms querier
    assert transport._querier("t/q/a", 0.8) is not a
    assert transport._querier("t/q/b", 0.5) is not a
    assert len(transport._queriers) == 3


def test_eviction_empties_the_hit_path(transport, monkeypatch):
    monkeypatch.setattr(zenoh_transport, "_QUERIER_CACHE", 2)
    first = transport._querier("t/q/1", 0.5)
    transport._querier("t/q/2", 0.5)
    transport._querier("t/q/3", 0.5)  # evicts t/q/1 (undeclared)
    assert len(transport._queriers) == 2
    assert ("t/q/1", 0.5) not in transport._hot
    assert transport._querier("t/q/1", 0.5) is not first  # declared again


def test_query_without_a_queryable_is_no_route_and_close_empties_the_caches(transport):
    with pytest.raises(NoRoute):
        transport.query("t/none/x", b"{}", None, 0.5, "v=1")
    assert transport._hot
    transport.close()
    assert not transport._hot and not transport._queriers
