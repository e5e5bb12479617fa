"""Two "hosts" (a router each, meshed), a name server on each: they agree; calls cross routers."""

from __future__ import annotations

import time

import pytest

from naming_server import NamingServerStub, serve_naming
from o2ca2.config import SystemConfig, ZenohConfig
from o2ca2.runtime.system import System
from o2ca2.testing import free_port
from o2ca2.testing.demo import Counter, CounterStub

pytestmark = [pytest.mark.zenoh, pytest.mark.timeout(60)]


def test_name_servers_on_two_hosts_agree():
    pa, pb = free_port(), free_port()
    base = SystemConfig(transport="zenoh", priorities="off", start_epoch=time.time())
    systems: list[System] = []
    try:
        router_a = System(
            base.model_copy(
                update={
                    "host": "onboard",
                    "zenoh": ZenohConfig(mode="router", listen=(f"tcp/127.0.0.1:{pa}",)),
                }
            )
        )
        systems.append(router_a)
        router_b = System(
            base.model_copy(
                update={
                    "host": "vision",
                    "zenoh": ZenohConfig(
                        mode="router",
                        listen=(f"tcp/127.0.0.1:{pb}",),
                        connect=(f"tcp/127.0.0.1:{pa}",),
                    ),
                }
            )
        )
        systems.append(router_b)
        serve_naming(router_a)
        deadline = time.monotonic() + 5  # let the routers exchange their declarations first
        while not router_b.transport.liveliness_list("o2ca2/alive/naming", 0.2):
            assert time.monotonic() < deadline
            time.sleep(0.02)
        replica = serve_naming(router_b)  # "naming" is taken: a replica name
        assert replica.name.startswith("naming.vision.")
        vision = System(SystemConfig.loopback(pb, host="vision", priorities="off"))
        systems.append(vision)
        vision.serve(Counter(), "tracker")
        onboard = System(SystemConfig.loopback(pa, host="onboard", priorities="off"))
        systems.append(onboard)
        assert onboard.connect("tracker", CounterStub, timeout_s=5.0).add(2) == 2  # across routers
        first = onboard.connect("naming", NamingServerStub)
        second = onboard.connect(replica.name, NamingServerStub)
        deadline = time.monotonic() + 5
        while True:
            names_a = [r.name for r in first.list("*")]
            names_b = [r.name for r in second.list("*")]
            if names_a == names_b and "tracker" in names_a:
                break
            assert time.monotonic() < deadline, (names_a, names_b)
            time.sleep(0.05)
        assert first.resolve("tracker").host == "vision"
    finally:
        for system in reversed(systems):
            system.close()
