"""The session's warm-up message: once, before the first object of a process starts."""

from __future__ import annotations

import threading

import pytest

from o2ca2.config import SystemConfig, ZenohConfig
from o2ca2.runtime.system import System
from o2ca2.testing.demo import Counter
from o2ca2.transport.memory import MemoryTransport
from o2ca2.transport.zenoh_transport import ZenohTransport


class RecordingTransport(MemoryTransport):
    def __init__(self) -> None:
        super().__init__()
        self.system: System | None = None
        self.warm_ups: list[tuple[str, int, list[str]]] = []  # key, size, servants' states

    def warm_up(self, key: str, size_bytes: int) -> float:
        assert self.system is not None
        states = [s.state for s in self.system.servants()]
        self.warm_ups.append((key, size_bytes, states))
        return 0.0


def test_one_warm_up_before_the_first_object_starts() -> None:
    transport = RecordingTransport()
    with System(SystemConfig(warm_up_bytes=4096), transport=transport) as system:
        transport.system = system
        system.serve(Counter(), "first", period_s=0.05)
        system.serve(Counter(), "second", period_s=0.05)
        assert len(transport.warm_ups) == 1
        key, size, states = transport.warm_ups[0]
        assert (key, size) == ("o2ca2/warm-up", 4096)
        assert "running" not in states  # the first object was not started yet


def test_no_warm_up_with_zero_bytes() -> None:
    transport = RecordingTransport()
    with System(SystemConfig(warm_up_bytes=0), transport=transport) as system:
        transport.system = system
        system.serve(Counter(), "only")
    assert transport.warm_ups == []


def test_a_failing_warm_up_does_not_stop_the_object(caplog: pytest.LogCaptureFixture) -> None:
    class Failing(RecordingTransport):
        def warm_up(self, key: str, size_bytes: int) -> float:
            raise RuntimeError("session closed")

    with System(SystemConfig(), transport=Failing()) as system:
        servant = system.serve(Counter(), "still_served")
        assert servant.state == "running"
    assert "warm-up of the memory session failed: session closed" in caplog.text


@pytest.mark.zenoh
@pytest.mark.timeout(60)
def test_the_zenoh_warm_up_sends_one_message_of_that_size() -> None:
    transport = ZenohTransport(ZenohConfig(mode="peer", listen=("tcp/127.0.0.1:0",)))
    try:
        got: list[int] = []
        arrived = threading.Event()

        def on_sample(key: str, payload: bytes, attachment: bytes | None) -> None:
            got.append(len(payload))
            arrived.set()

        transport.subscribe("o2ca2/warm-up", on_sample)
        took_s = transport.warm_up("o2ca2/warm-up", 300_000)
        assert arrived.wait(5.0)
        assert got == [300_000]
        assert took_s > 0.0
    finally:
        transport.close()
