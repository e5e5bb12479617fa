"""``o2ca2 launch`` on one machine: three simulated hosts, readiness, clean stop, no leftovers."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from o2ca2.deploy.certs import read_passwords
from o2ca2.testing import launched_pids, still_running

pytestmark = pytest.mark.zenoh

DEMO = """
system: {{name: demo, lease_s: 2, startup_timeout_s: {timeout}, stop_timeout_s: 5}}
hosts:
  onboard:
    local_port: {0}
    objects:
      - {{name: counter_a, class: "o2ca2.testing.demo:Counter", parameters: {{limit: 100}}}}
      - {{name: counter_b, class: "{klass}", depends_on: [counter_a]}}
  vision:
    local_port: {1}
    objects:
      - {{name: counter_c, class: "o2ca2.testing.demo:Counter", depends_on: [counter_a]}}
  supervision:
    local_port: {2}
"""


def _write(
    tmp_path: Path, ports: list[int], klass: str = "o2ca2.testing.demo:Counter", timeout: float = 90
) -> Path:
    path = tmp_path / "demo.yaml"
    path.write_text(DEMO.format(*ports, klass=klass, timeout=timeout))
    return path


def _launch(path: Path, tmp_path: Path, *extra: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "o2ca2.cli",
            "launch",
            str(path),
            "--log-dir",
            str(tmp_path / "logs"),
            *extra,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )


class Reader:
    """Collects a process's output on a thread (no blocking read in the test itself)."""

    def __init__(self, process: subprocess.Popen[bytes]) -> None:
        self.process = process
        self.lines: list[str] = []
        self.thread = threading.Thread(target=self._pump, daemon=True)
        self.thread.start()

    def _pump(self) -> None:
        assert self.process.stdout is not None
        for raw in iter(self.process.stdout.readline, b""):
            self.lines.append(raw.decode())

    def text(self) -> str:
        return "".join(self.lines)

    def wait(self, pattern: str, timeout: float, count: int = 1) -> str:
        """The output once ``pattern`` has matched ``count`` lines."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if sum(1 for line in list(self.lines) if re.search(pattern, line)) >= count:
                return self.text()
            time.sleep(0.05)
        raise AssertionError(f"no {pattern!r} (x{count}) within {timeout} s:\n{self.text()}")

    def finish(self, timeout: float = 90) -> str:
        self.process.wait(timeout=timeout)
        self.thread.join(timeout=10)
        return self.text()


@pytest.fixture
def launched(processes):  # type: ignore[no-untyped-def]
    return processes


@pytest.mark.timeout(180)
def test_launch_three_hosts_then_sigterm_stops_all_in_reverse(
    tmp_path: Path, free_ports, launched
) -> None:
    process = _launch(_write(tmp_path, free_ports(3)), tmp_path)
    launched.append(process)
    reader = Reader(process)
    text = reader.wait(r"3 object process\(es\) up", timeout=120)
    pids = launched_pids(text)
    assert len(pids) == 3 + 1 + 3  # routers, name server, object processes
    assert text.index("onboard/counter_a | --- up") < text.index("onboard/counter_b | --- started")
    # a crashed object process is restarted by its policy (on-failure) and registers again
    victim = int(re.search(r"vision/counter_c \| --- started, pid (\d+)", text).group(1))
    os.kill(victim, signal.SIGKILL)
    text = reader.wait(r"vision/counter_c \| --- started, pid", timeout=60, count=2)
    assert "vision/counter_c | --- exited (killed by SIGKILL)" in text
    assert "vision/counter_c | --- restarting in 0.50 s" in text
    reader.wait(r"counter_c registered", timeout=60, count=2)
    pids = launched_pids(reader.text())
    process.send_signal(signal.SIGTERM)
    rest = reader.finish().split("counter_c registered")[-1]
    assert process.returncode == 0, rest
    assert "stopped cleanly" in rest
    stops = [m.group(1) for m in re.finditer(r"(\S+) \| --- stopped \(exit 0\)", rest)]
    assert stops[:2] == ["vision/counter_c", "onboard/counter_b"]
    assert stops[-3:] == ["supervision/router", "vision/router", "onboard/router"]
    assert not still_running(pids)
    log = (tmp_path / "logs" / "vision" / "counter_c.log").read_text()
    assert "o2ca2-host ready: counter_c" in log


@pytest.mark.timeout(180)
def test_object_that_does_not_come_up_is_named_with_its_log(
    tmp_path: Path, free_ports, launched
) -> None:
    path = _write(tmp_path, free_ports(3), klass="o2ca2.testing.demo:NoSuchClass")
    process = _launch(path, tmp_path, "--no-check", "--no-name-server", "--only", "counter_b")
    launched.append(process)
    text = Reader(process).finish()
    assert process.returncode == 1
    assert re.search(r"error: onboard/counter_b \(counter_b\): (its process ended|not up)", text)
    assert "NoSuchClass" in text.split("error:")[1]  # its last log lines are quoted
    assert "stopped with errors" in text
    assert not still_running(launched_pids(text))


@pytest.mark.timeout(60)
def test_parameters_are_checked_before_anything_starts(tmp_path: Path, free_ports) -> None:
    path = _write(tmp_path, free_ports(3))
    path.write_text(path.read_text().replace("{limit: 100}", "{limit: many, colour: red}"))
    result = subprocess.run(
        [sys.executable, "-m", "o2ca2.cli", "launch", str(path)],
        capture_output=True,
        text=True,
        timeout=50,
    )
    assert result.returncode == 2
    assert "demo.yaml: hosts.onboard.objects[0].parameters.limit:" in result.stderr
    assert (
        "demo.yaml: hosts.onboard.objects[0].parameters.colour: unknown parameter" in result.stderr
    )


@pytest.mark.timeout(180)
def test_killed_launcher_leaves_no_process_behind(
    tmp_path: Path, free_ports, launched, monkeypatch: pytest.MonkeyPatch
) -> None:
    # a SIGKILLed launcher cannot remove its run directory: make it under tmp_path, not /tmp
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    process = _launch(
        _write(tmp_path, free_ports(3)), tmp_path, "--only", "counter_a", "--no-name-server"
    )
    launched.append(process)
    text = Reader(process).wait(r"1 object process\(es\) up", timeout=120)
    pids = launched_pids(text)
    assert len(pids) == 3 + 1  # routers, counter_a (readiness from its token)
    process.kill()
    process.wait()
    assert not still_running(pids)
    assert list(tmp_path.glob("o2ca2-demo-*"))  # the run directory stayed, in tmp_path


@pytest.mark.slow
@pytest.mark.timeout(300)
def test_uris_deployment_launches_doctor_agrees_and_stops_cleanly(
    tmp_path: Path, free_ports, launched
) -> None:
    source = Path(__file__).parents[2] / "deployments" / "uris.yaml"
    path = tmp_path / "uris.yaml"  # certificates are made beside the copy, not in the repository
    path.write_text(source.read_text())
    base = str(free_ports(1)[0])
    process = _launch(path, tmp_path, "--base-port", base)
    launched.append(process)
    reader = Reader(process)
    text = reader.wait(r"\d+ object process\(es\) up", timeout=240)
    doctor = subprocess.run(
        [sys.executable, "-m", "o2ca2.cli", "doctor", str(path), "--base-port", base],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert doctor.returncode == 0, doctor.stdout + doctor.stderr
    assert "everything looks right" in doctor.stdout
    assert "vision/localization: up" in doctor.stdout
    process.send_signal(signal.SIGINT)  # Ctrl-C
    rest = reader.finish()
    # a process killed after the grace printed its threads' stacks (o2ca2.runtime.host): show them
    killed = set(re.findall(r"^(\S+) \| --- stopped .* s grace$", rest, re.MULTILINE))
    theirs = "".join(line for line in rest.splitlines(True) if line.split(" | ")[0] in killed)
    assert process.returncode == 0, theirs[-8000:] + rest[-3000:]
    assert "stopped cleanly" in rest
    assert not still_running(launched_pids(text))
    # no secret in the terminal output, the log files or the doctor's report
    passwords = read_passwords(tmp_path / "certs" / "uris" / "users.txt").values()
    logs = "".join(p.read_text() for p in (tmp_path / "logs").rglob("*.log"))
    for password in passwords:
        assert password not in text + rest + logs + doctor.stdout


@pytest.mark.timeout(30)
def test_doctor_says_what_to_fix_when_nothing_runs(tmp_path: Path, free_ports) -> None:
    path = _write(tmp_path, free_ports(3))
    result = subprocess.run(
        [sys.executable, "-m", "o2ca2.cli", "doctor", str(path)],
        capture_output=True,
        text=True,
        timeout=25,
    )
    assert result.returncode == 1
    assert "FAIL  router onboard: tcp/127.0.0.1:" in result.stdout
    assert f"fix: o2ca2 launch {path}\n" in result.stdout
