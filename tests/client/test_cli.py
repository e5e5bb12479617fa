"""The o2ca2 CLI commands against a loopback Zenoh system."""

from __future__ import annotations

import json
import threading
import time

import pytest

from o2ca2.cli import main
from o2ca2.testing import zenoh_system
from o2ca2.testing.demo import Counter

pytestmark = [pytest.mark.zenoh, pytest.mark.timeout(60)]


@pytest.fixture(scope="module")
def system():
    with zenoh_system() as h:
        h.serve(Counter(), "cli_counter", period_s=0.05)
        yield h


def run(capsys, system, *argv: str) -> tuple[int, str, str]:
    capsys.readouterr()
    rc = main([*argv, "--connect", system.endpoint])
    out, err = capsys.readouterr()
    return rc, out, err


def test_ls(capsys, system):
    rc, out, _ = run(capsys, system, "ls")
    assert rc == 0 and "cli_counter" in out and "demo::Counter" in out and "naming" in out
    rc, out, _ = run(capsys, system, "ls", "cli_*", "--json")
    records = json.loads(out)
    assert [r["name"] for r in records] == ["cli_counter"]


def test_info(capsys, system):
    _, out, _ = run(capsys, system, "info", "cli_counter", "--json")
    data = json.loads(out)
    assert data["describe"]["interface"] == "demo::Counter"
    assert data["status"]["state"] == "running"


def test_call(capsys, system):
    rc, out, _ = run(capsys, system, "call", "cli_counter", "add", '{"n": 3}')
    assert rc == 0 and out.strip() == "3"
    rc, out, _ = run(capsys, system, "call", "cli_counter", "divide", '{"a": 7, "b": 2}', "--json")
    assert json.loads(out) == {"result": 3.0, "remainder": 1.0}
    rc, _, err = run(capsys, system, "call", "cli_counter", "add", '{"n": 99999}')
    assert rc == 1 and "cli_counter.add: n:" in err
    rc, out, _ = run(capsys, system, "call", "cli_counter", "meta/status", "--json")
    assert json.loads(out)["name"] == "cli_counter"


def test_stats(capsys, system):
    rc, out, _ = run(capsys, system, "stats")
    assert rc == 0 and "OVERRUNS" in out and "cli_counter" in out
    rc, out, _ = run(capsys, system, "stats", "cli_*", "--json")
    assert json.loads(out)[0]["period_s"] == 0.05


def test_watch(capsys, system):
    rc, out, _ = run(capsys, system, "watch", "cli_counter", "count", "--count", "2", "--json")
    lines = [json.loads(line) for line in out.splitlines()]
    assert rc == 0 and len(lines) == 2 and lines[0]["key"].endswith("/attr/count")

    def disable_soon() -> None:
        time.sleep(0.5)
        system.client.meta("cli_counter", "disable")
        system.client.meta("cli_counter", "enable")

    thread = threading.Thread(target=disable_soon)
    thread.start()
    rc, out, _ = run(capsys, system, "watch", "cli_counter", "notifications", "--count", "1")
    thread.join()
    assert "disabled" in out


def test_router_and_naming_server_commands():
    import signal
    import subprocess
    import sys

    from naming_server import naming_stub
    from o2ca2.config import SystemConfig
    from o2ca2.runtime.system import System
    from o2ca2.testing import free_port

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    cli = [sys.executable, "-m", "o2ca2.cli"]
    procs = [
        subprocess.Popen([*cli, "router", "--listen", endpoint], stdout=subprocess.PIPE, text=True)
    ]
    try:
        assert "listening on" in procs[0].stdout.readline()
        procs.append(
            subprocess.Popen(
                [*cli, "naming-server", "--connect", endpoint], stdout=subprocess.PIPE, text=True
            )
        )
        assert "ready" in procs[1].stdout.readline()
        config = SystemConfig.loopback(port, priorities="off")
        with System(config) as a, System(config) as b:
            a.serve(Counter(), "via_router")
            from o2ca2.testing.demo import CounterStub

            assert b.connect("via_router", CounterStub).add(5) == 5
            deadline = time.monotonic() + 3
            while "via_router" not in {r.name for r in naming_stub(b).list("*")}:
                assert time.monotonic() < deadline
                time.sleep(0.05)
        for proc in reversed(procs):
            proc.send_signal(signal.SIGTERM)
            assert proc.wait(10) == 0
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            proc.stdout.close()
