"""The console over Zenoh on loopback: the CLI commands and their exit codes, a name-server
restart, and a network cut (the router killed and restarted)."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from console_fakes import FakeHighLevel, FakeThruster

from o2ca2.config import SystemConfig
from o2ca2.console.backend import Backend
from o2ca2.runtime.system import System
from o2ca2.testing import zenoh_system
from o2ca2.testing.harness import free_port

pytestmark = pytest.mark.zenoh

ROOT = Path(__file__).resolve().parents[2]


def wait_for(predicate: Callable[[], object], timeout_s: float = 10.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    raise AssertionError("condition not met in time")


def o2ca2(*args: str, timeout: float = 60.0) -> subprocess.CompletedProcess[str]:
    """Run the ``o2ca2`` CLI in a fresh process (killed by pid on timeout)."""
    env = {k: v for k, v in os.environ.items() if k != "O2CA2_CONFIG"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "o2ca2.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        env=env,
        start_new_session=True,
    )
    try:
        out, err = proc.communicate(timeout=timeout)
    finally:
        if proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(proc.pid, signal.SIGKILL)
            proc.wait(5)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


@pytest.mark.timeout(120)
def test_cli_commands_and_exit_codes() -> None:
    with zenoh_system() as harness:
        ep = harness.endpoint
        none = o2ca2("estop", "--connect", ep)
        assert none.returncode == 3 and "no thruster" in none.stderr
        thrusters = {n: FakeThruster() for n in ("thruster_x1", "thruster_x2")}
        for name, obj in thrusters.items():
            harness.serve(obj, name)
        hlc = FakeHighLevel()
        harness.serve(hlc, "high_level")

        done = o2ca2("estop", "--connect", ep)
        assert done.returncode == 0, done.stderr
        assert all(t.calls == ["disable"] for t in thrusters.values())
        assert "thruster_x1: disable()" in done.stdout

        enabled = o2ca2("enable", "thruster_x1", "--connect", ep)
        assert enabled.returncode == 0, enabled.stderr
        assert thrusters["thruster_x1"].calls[-1] == "enable"
        off = o2ca2("disable", "high_level", "--behaviour", "wall_avoidance", "--connect", ep)
        assert off.returncode == 0 and hlc.enabled["wall_avoidance"] is False
        missing = o2ca2("disable", "nobody", "--connect", ep)
        assert missing.returncode == 3 and "nobody" in missing.stderr

        drive = o2ca2(
            "teleop", "--surge", "0.5", "--yaw", "-0.25", "--duration", "1.0", "--connect", ep
        )
        assert drive.returncode == 0, drive.stderr
        assert 3 <= len(hlc.commands) <= 6  # one per controller period (0.3 s) for 1 s
        assert {(s, y) for _, s, y in hlc.commands} == {(0.5, -0.25)}
        unreachable = o2ca2("estop", "--connect", f"tcp/127.0.0.1:{free_port()}")
        assert unreachable.returncode == 2 and "cannot join" in unreachable.stderr


@pytest.mark.timeout(60)
def test_survives_a_name_server_restart() -> None:
    from naming_server import serve_naming

    with zenoh_system() as harness:
        harness.serve(FakeThruster(), "thruster_x1")
        with Backend(harness.client, poll_s=0.2, status_timeout_s=0.3) as backend:
            wait_for(lambda: backend.naming_ok and backend.row("thruster_x1") is not None)
            wait_for(lambda: backend.row("thruster_x1").status is not None)
            harness.naming.stop()
            wait_for(lambda: backend.naming_ok is False)
            time.sleep(0.5)
            row = backend.row("thruster_x1")
            assert row.state == "running" and row.status_age_s < 1.0  # still polled directly
            harness.naming = serve_naming(harness.router)
            wait_for(lambda: backend.naming_ok is True)
            kinds = [e.kind for e in backend.feed()]
            assert "naming_unreachable" in kinds and "naming_back" in kinds


@pytest.mark.timeout(60)
def test_a_slow_object_shows_as_unreachable_and_reading_never_waits() -> None:
    with zenoh_system() as harness:
        for name in ("thruster_x1", "thruster_x2"):
            harness.serve(FakeThruster(), name)
        servant = harness.server.local_servant("thruster_x2")
        answer = servant.meta

        def slow(service: str):  # the object stops answering in time
            if service == "status":
                time.sleep(1.0)
            return answer(service)

        with Backend(harness.client, poll_s=0.2, status_timeout_s=0.3) as backend:
            wait_for(lambda: (r := backend.row("thruster_x2")) and r.status is not None)
            servant.meta = slow
            try:
                wait_for(lambda: backend.row("thruster_x2").state == "unreachable")
                t0 = time.monotonic()
                rows = {r.name: r for r in backend.rows()}
                assert time.monotonic() - t0 < 0.05  # the UI reads a picture, not the network
                assert rows["thruster_x1"].state == "running"
                assert "thruster_x2" in rows["thruster_x2"].status_error
            finally:
                servant.meta = answer
            wait_for(lambda: backend.row("thruster_x2").state == "running")


def _router(endpoint: str) -> subprocess.Popen[str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "o2ca2.cli", "router", "--listen", endpoint],
        stdout=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        start_new_session=True,
    )
    assert proc.stdout is not None and "listening" in proc.stdout.readline()
    return proc


def _kill(proc: subprocess.Popen[str]) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait(10)
    if proc.stdout is not None:
        proc.stdout.close()


@pytest.mark.timeout(90)
def test_reconnects_after_a_network_cut() -> None:
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    config = SystemConfig.loopback(port, start_epoch=time.time())
    routers = [_router(endpoint)]
    try:
        with System(config) as server, System(config, configure_clock=False) as client:
            server.serve(FakeThruster(), "thruster_x1")
            with Backend(client, poll_s=0.2, status_timeout_s=0.3) as backend:
                wait_for(lambda: (r := backend.row("thruster_x1")) and r.state == "running")
                _kill(routers[0])  # the network is cut
                wait_for(lambda: backend.row("thruster_x1").state in ("gone", "unreachable"))
                routers.append(_router(endpoint))  # and comes back
                wait_for(
                    lambda: (
                        (r := backend.row("thruster_x1")).state == "running"
                        and r.status_age_s < 1.0
                    ),
                    20.0,
                )
                kinds = [(e.object, e.kind) for e in backend.feed()]
                assert ("thruster_x1", "gone") in kinds
                assert kinds.count(("thruster_x1", "appeared")) == 2
    finally:
        for proc in routers:
            _kill(proc)
