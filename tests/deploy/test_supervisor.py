"""The supervisor with fake object processes: restarts, back-off, crash loops, clean stops."""

from __future__ import annotations

import io
import sys
import time
from pathlib import Path

import pytest

from o2ca2.deploy.logs import LogSink
from o2ca2.deploy.schema import RestartPolicy
from o2ca2.deploy.supervisor import ChildSpec, State, Supervisor
from o2ca2.testing import is_running

FAKE = str(Path(__file__).with_name("fake_process.py"))


def _spec(name: str, *args: str, **restart: object) -> ChildSpec:
    policy = RestartPolicy(**restart) if restart else RestartPolicy(policy="never")
    return ChildSpec("h", name, [sys.executable, FAKE, *args], restart=policy)


def _wait(predicate, timeout: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.02)
    return False


@pytest.fixture
def supervisor(tmp_path: Path):
    out = io.StringIO()
    sup = Supervisor(LogSink(tmp_path / "logs", out))
    sup.out = out  # type: ignore[attr-defined]
    yield sup
    sup.stop_all(grace_s=0.5)


@pytest.mark.timeout(30)
def test_stops_in_reverse_order_and_cleanly(supervisor: Supervisor, tmp_path: Path) -> None:
    a = supervisor.start(_spec("a", "serve"))
    b = supervisor.start(_spec("b", "serve"))
    assert _wait(lambda: a.log.said("fake serve up") and len(b.log.last_lines()) > 0)
    assert _wait(lambda: a.log.said("up"))
    assert supervisor.stop_all(grace_s=5.0) is True
    text = supervisor.out.getvalue()  # type: ignore[attr-defined]
    assert text.index("h/b | --- stopped") < text.index("h/a | --- stopped")
    assert "h/a | fake serve up" in text
    log = (tmp_path / "logs" / "h" / "a.log").read_text()
    assert "fake serve up" in log and "| fake" not in log
    assert a.exit_status == 0 and not is_running(a.pid)


@pytest.mark.timeout(30)
def test_on_failure_restarts_with_backoff_then_gives_up(supervisor: Supervisor) -> None:
    given_up = []
    supervisor.on_give_up = given_up.append
    child = supervisor.start(
        _spec("c", "crash", "0", policy="on-failure", backoff_s=0.1, max_restarts=3, stable_s=5)
    )
    assert _wait(lambda: (supervisor.poll(), child.state is State.CRASH_LOOP)[1], timeout=20)
    assert child.restarts == 3 and given_up == [child]
    events = [line for line in supervisor.out.getvalue().splitlines() if "restarting in" in line]
    delays = [float(line.split("restarting in ")[1].split(" s")[0]) for line in events]
    assert delays == [0.1, 0.2, 0.4]
    assert child.exit_status == 3


@pytest.mark.timeout(30)
def test_never_policy_leaves_failed_process_stopped(supervisor: Supervisor) -> None:
    child = supervisor.start(_spec("n", "crash", "0"))
    assert _wait(lambda: (supervisor.poll(), child.state is State.FAILED)[1])
    time.sleep(0.3)
    supervisor.poll()
    assert child.restarts == 0 and supervisor.failed() == [child]


@pytest.mark.timeout(30)
def test_stubborn_process_is_killed_and_stop_is_unclean(supervisor: Supervisor) -> None:
    child = supervisor.start(_spec("s", "stubborn"))
    assert _wait(lambda: len(child.log.last_lines()) > 0)
    assert supervisor.stop_all(grace_s=0.5) is False
    assert child.killed and not is_running(child.pid)


@pytest.mark.timeout(30)
def test_no_grandchild_left_behind(supervisor: Supervisor, tmp_path: Path) -> None:
    pidfile = tmp_path / "grandchild.pid"
    supervisor.start(_spec("p", "parent", "0", str(pidfile)))
    assert _wait(lambda: pidfile.exists() and pidfile.read_text() != "")
    grandchild = int(pidfile.read_text())
    assert is_running(grandchild)
    supervisor.stop_all(grace_s=5.0)
    assert _wait(lambda: not is_running(grandchild), timeout=5)
