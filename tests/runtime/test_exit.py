"""Processes exit by themselves: no hang from an unclosed Zenoh session; host params."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from o2ca2.runtime.host import STOP_REPORT_AFTER_S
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


def _stop_a_host(obj: dict, running_s: float) -> tuple[str, int, float]:
    """Run one object in a host process (memory transport), SIGTERM it after ``running_s``:
    its output, exit status and how long it took to stop [s]."""
    config = {"system": {"transport": "memory", "priorities": "off"}, "objects": [obj]}
    proc = subprocess.Popen(
        [sys.executable, "-m", "o2ca2.runtime.host", "--config", json.dumps(config)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert proc.stdout.readline().startswith(f"o2ca2-host ready: {obj['name']}")
        time.sleep(running_s)
        started = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        output = proc.communicate(timeout=30)[0]
        return output, proc.returncode, time.monotonic() - started
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stdout.close()


def test_a_host_whose_stop_hangs_prints_where_each_thread_is():
    # the periodic step busy-works 6 s: stopping waits for it, and past STOP_REPORT_AFTER_S the
    # host prints every thread's stack, the step's frame among them
    slow = {"name": "slow", "class": "o2ca2.testing.demo:Counter", "period_s": 0.01}
    output, _, stop_s = _stop_a_host({**slow, "params": {"step_work_s": 6.0}}, running_s=0.5)
    assert stop_s >= STOP_REPORT_AFTER_S
    assert "Timeout (0:00:03)!" in output
    assert "o2ca2/testing/demo.py" in output and " in step" in output


def test_a_host_that_stops_promptly_prints_no_stack():
    quick = {"name": "quick", "class": "o2ca2.testing.demo:Counter", "period_s": 0.01}
    output, status, _ = _stop_a_host(quick, running_s=0.2)
    assert status == 0
    assert "Timeout" not in output and "Thread 0x" not in output
