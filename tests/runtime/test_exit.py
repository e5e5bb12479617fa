"""Processes exit by themselves: no hang from an unclosed Zenoh session; host params."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from o2ca2.testing import free_port, zenoh_system
from o2ca2.testing.demo import CounterStub

pytestmark = [pytest.mark.zenoh, pytest.mark.timeout(60)]

SCRIPT = textwrap.dedent(
    """
    import o2ca2
    from o2ca2.testing.demo import Counter
    port = {port}
    router = o2ca2.System(o2ca2.SystemConfig(transport="zenoh", zenoh=o2ca2.ZenohConfig(
        mode="router", listen=(f"tcp/127.0.0.1:{{port}}",))))
    o2ca2.init(o2ca2.SystemConfig.loopback(port, priorities="off"))
    o2ca2.serve(Counter(), name="left_running", period_s=0.01)
    o2ca2.watch("left_running", "count", lambda v: None)
    print("served", flush=True)
    # no close(), no stop(): the framework must still let the process exit
    """
)


def test_script_that_never_closes_still_exits():
    proc = subprocess.Popen(
        [sys.executable, "-c", SCRIPT.format(port=free_port())], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.wait(30) == 0
        assert "served" in proc.stdout.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stdout.close()


def test_host_connects_stub_parameters():
    with zenoh_system(naming=False) as h:
        h.spawn_host([{"name": "base", "class": "o2ca2.testing.demo:Counter"}])
        peer = {"$connect": "base", "stub": "o2ca2.testing.demo:CounterStub"}
        h.spawn_host(
            [{"name": "relay", "class": "o2ca2.testing.demo:Relay", "params": {"peer": peer}}]
        )
        relay = h.connect("relay", CounterStub)
        assert relay.add(2) == 2
        assert h.connect("base", CounterStub).count == 2


def test_sigterm_stops_a_plain_script_cleanly():
    import signal

    script = textwrap.dedent(
        """
        import o2ca2
        from o2ca2.testing.demo import Counter
        system = o2ca2.init(o2ca2.SystemConfig.loopback({port}, mode="peer", priorities="off"))
        handle = o2ca2.serve(Counter(), name="t", period_s=0.01)
        try:
            print("served", flush=True)
            handle.wait()
        finally:
            print("stopped", handle.stopped or "closing", flush=True)
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script.format(port=free_port())], stdout=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout.readline().strip() == "served"
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(20) == 128 + signal.SIGTERM
        assert "stopped" in proc.stdout.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stdout.close()
