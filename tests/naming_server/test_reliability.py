"""Crashes and restarts across processes (loopback Zenoh, processes killed by pid)."""

from __future__ import annotations

import signal
import threading
import time

import pytest

import o2ca2
from naming_server import naming_stub
from o2ca2.testing import zenoh_system
from o2ca2.testing.demo import CounterStub

pytestmark = [pytest.mark.zenoh, pytest.mark.slow, pytest.mark.timeout(90)]

COUNTER = "o2ca2.testing.demo:Counter"


def _names(system) -> set[str]:
    return {r.name for r in naming_stub(system).list("*", timeout=1.0)}


def _wait(predicate, timeout_s: float) -> float:
    t0 = time.monotonic()
    while not predicate():
        if time.monotonic() - t0 > timeout_s:
            raise AssertionError(f"condition not met within {timeout_s} s")
        time.sleep(0.01)
    return time.monotonic() - t0


def test_killed_object_is_dropped_and_found_again_after_restart():
    with zenoh_system() as h:
        proc = h.spawn_host([{"name": "c", "class": COUNTER}])
        stub = h.connect("c", CounterStub)
        assert stub.add(2) == 2
        _wait(lambda: "c" in _names(h.client), 3.0)
        h.kill(proc)  # SIGKILL
        assert _wait(lambda: "c" not in _names(h.client), 1.0) < 1.0
        t0 = time.monotonic()
        with pytest.raises(o2ca2.Unavailable, match=r"c\.add"):
            stub.add(1, timeout=0.5)
        assert time.monotonic() - t0 < 1.0  # within its timeout, no hang
        h.spawn_host([{"name": "c", "class": COUNTER}])
        assert stub.add(3) == 3  # same stub, restarted object (fresh state)


def test_name_server_restart_under_load_loses_no_call():
    with zenoh_system(naming=False) as h:
        ns = h.spawn_host([], naming_server=True)
        h.spawn_host([{"name": "a", "class": COUNTER}, {"name": "b", "class": COUNTER}])
        _wait(lambda: {"a", "b"} <= _names(h.client), 5.0)
        stub = h.connect("a", CounterStub)
        failures: list[BaseException] = []
        calls = [0]
        stop = threading.Event()

        def caller() -> None:
            next_t = time.monotonic()
            while not stop.is_set():
                try:
                    stub.add(0, timeout=1.0)
                    calls[0] += 1
                except o2ca2.CallError as exc:
                    failures.append(exc)
                next_t += 0.01  # 100 calls/s
                time.sleep(max(0.0, next_t - time.monotonic()))

        thread = threading.Thread(target=caller)
        thread.start()
        try:
            time.sleep(0.5)
            h.kill(ns)  # kill -9 the name server
            time.sleep(0.5)
            h.spawn_host([], naming_server=True)
            t0 = time.monotonic()
            _wait(lambda: {"a", "b", "naming"} <= _names(h.client), 3.0)
            rebuilt = time.monotonic() - t0
            time.sleep(0.3)
        finally:
            stop.set()
            thread.join()
        assert failures == []
        assert calls[0] > 100
        assert rebuilt < 3.0


def test_two_name_servers_agree():
    with zenoh_system() as h:  # one name server in the harness ("naming")
        h.spawn_host([], naming_server=True)  # a replica in another process
        h.spawn_host([{"name": "x", "class": COUNTER}])
        _wait(lambda: len(naming_stub(h.client).list("naming*")) == 2, 5.0)
        replica = next(r.name for r in naming_stub(h.client).list("naming.*"))
        from naming_server import NamingServerStub

        first = h.connect("naming", NamingServerStub)
        second = h.connect(replica, NamingServerStub)
        _wait(lambda: "x" in {r.name for r in second.list("*")}, 3.0)
        assert [r.name for r in first.list("*")] == [r.name for r in second.list("*")]


def test_host_exits_by_itself_when_its_objects_stop_and_on_sigterm():
    with zenoh_system() as h:
        proc = h.spawn_host([{"name": "p", "class": COUNTER}, {"name": "q", "class": COUNTER}])
        h.client.meta("p", "shutdown")
        time.sleep(0.3)
        assert proc.poll() is None  # q still runs
        h.client.meta("q", "shutdown")
        assert proc.wait(10) == 0
        proc = h.spawn_host([{"name": "r", "class": COUNTER}])
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(10) == 0
