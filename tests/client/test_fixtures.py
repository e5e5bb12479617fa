"""The o2ca2.testing fixtures, as an object author uses them."""

from __future__ import annotations

import time

import pytest

from o2ca2.testing.demo import Counter, CounterStub, Relay


def test_memory_fixture(o2ca2_memory):
    stub = o2ca2_memory.serve_and_connect(Counter(), "c", CounterStub)
    relay = o2ca2_memory.serve_and_connect(Relay(stub), "r", CounterStub)
    assert relay.add(3) == 3 and stub.count == 3


@pytest.mark.zenoh
@pytest.mark.timeout(60)
def test_zenoh_fixture(o2ca2_zenoh):
    stub = o2ca2_zenoh.serve_and_connect(Counter(), "c", CounterStub)
    assert stub.add(2) == 2
    from naming_server import naming_stub

    # the name server learns of "c" from its liveliness token, then describes it: eventually
    names = naming_stub(o2ca2_zenoh.client)
    deadline = time.monotonic() + 10
    while "c" not in {r.name for r in names.list("*")} and time.monotonic() < deadline:
        time.sleep(0.05)
    assert "c" in {r.name for r in names.list("*")}
