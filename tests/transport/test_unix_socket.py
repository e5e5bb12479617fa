"""An o2ca2 system over ``unixsock-stream/`` links (a local-only option, docs/performance.md)."""

from __future__ import annotations

import os
import uuid

import pytest

from o2ca2.config import SystemConfig, ZenohConfig
from o2ca2.runtime.system import System
from o2ca2.testing.demo import Counter, CounterStub

pytestmark = [pytest.mark.zenoh, pytest.mark.timeout(60)]


def test_calls_through_a_router_on_a_unix_socket() -> None:
    sock = f"/tmp/o2ca2-test-{uuid.uuid4().hex[:8]}.sock"  # (socket paths must be short)
    endpoint = f"unixsock-stream/{sock}"
    base = SystemConfig(transport="zenoh", priorities="off")
    systems = []
    try:
        systems.append(
            System(
                base.model_copy(update={"zenoh": ZenohConfig(mode="router", listen=(endpoint,))})
            )
        )
        assert os.path.exists(sock)
        client = base.model_copy(update={"zenoh": ZenohConfig(mode="client", connect=(endpoint,))})
        server_side, caller_side = System(client), System(client)
        systems += [server_side, caller_side]
        server_side.serve(Counter(), "c")
        stub = caller_side.connect("c", CounterStub, timeout_s=5.0)
        assert stub.add(2) == 2
        assert stub.echo(bytes(70_000)) == bytes(70_000)  # larger than one batch
    finally:
        for system in reversed(systems):
            system.close()
        if os.path.exists(sock):
            os.unlink(sock)
