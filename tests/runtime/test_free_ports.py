"""o2ca2.testing.free_ports: a run of free loopback ports for a local launch's routers."""

from __future__ import annotations

import socket

from o2ca2.testing import free_ports


def test_free_ports_gives_a_run_that_can_be_bound() -> None:
    first = free_ports(3)
    sockets = [socket.socket() for _ in range(3)]
    try:
        for i, s in enumerate(sockets):
            s.bind(("127.0.0.1", first + i))
    finally:
        for s in sockets:
            s.close()


def test_free_ports_skips_a_run_with_a_busy_port(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    import o2ca2.testing.harness as harness

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        taken = busy.getsockname()[1]
        offers = iter([taken - 1, taken + 1])  # the first offer's run holds the busy port
        monkeypatch.setattr(harness, "free_port", lambda: next(offers))
        assert harness.free_ports(2) == taken + 1
