"""The README's example (``examples/counter``): its generated module, the object, and the
deployment with its client, run as the README says (the ``o2ca2`` console script, from the
repository root)."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import o2ca2
from examples.counter.counter import CounterStub, TooBig
from examples.counter.counter_object import Counter
from o2ca2.compiler import generate_source
from o2ca2.testing import launched_pids, memory_system, still_running
from o2ca2.testing.harness import free_port

ROOT = Path(__file__).parents[2]
EXAMPLE = ROOT / "examples" / "counter"


def test_the_committed_module_is_what_the_compiler_generates() -> None:
    generated = generate_source(EXAMPLE / "counter.idl", [])
    assert (EXAMPLE / "counter.py").read_text(encoding="utf-8") == generated


@pytest.mark.timeout(30)
def test_the_counter_counts_refuses_past_its_limit_and_publishes_its_rate() -> None:
    with memory_system() as h:
        h.serve(Counter(limit=50), "counter", period_s=0.05)
        counter = h.connect("counter", CounterStub)
        assert [counter.add(20), counter.add(20)] == [20, 40]
        with pytest.raises(TooBig) as refused:
            counter.add(20)
        assert (refused.value.count, refused.value.limit) == (40, 50)
        with pytest.raises(o2ca2.InvalidArgument, match="n"):
            counter.add(101)  # outside the IDL's Step range, refused before it is sent
        deadline = time.monotonic() + 5
        while counter.reading().count != 40 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert counter.reading().count == 40
        counter.reset()
        assert counter.add(1) == 1


def test_a_limit_that_is_not_positive_is_refused_by_name() -> None:
    with pytest.raises(ValueError, match="Counter: limit must be > 0, got 0"):
        Counter(limit=0)


def _wait_for(path: Path, pattern: str, process: subprocess.Popen[bytes], timeout_s: float) -> str:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        text = path.read_text(errors="replace") if path.exists() else ""
        if re.search(pattern, text):
            return text
        if process.poll() is not None:
            break
        time.sleep(0.1)
    raise AssertionError(f"no {pattern!r} within {timeout_s} s:\n{text}")


def _run(argv: list[str]) -> subprocess.CompletedProcess[str]:
    result = subprocess.run(argv, cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, f"{argv}: {result.stdout}{result.stderr}"
    return result


@pytest.mark.zenoh
@pytest.mark.timeout(200)
def test_the_deployment_serves_the_counter_to_the_client_in_another_process(
    tmp_path: Path,
) -> None:
    port = free_port()
    console_script = Path(sys.executable).with_name("o2ca2")
    out = tmp_path / "launch.out"
    with out.open("wb") as sink:
        launch = subprocess.Popen(
            [
                str(console_script),
                "launch",
                "examples/counter/counter.yaml",
                "--base-port",
                str(port),
                "--log-dir",
                str(tmp_path / "logs"),
            ],
            cwd=ROOT,
            stdout=sink,
            stderr=subprocess.STDOUT,
        )
    try:
        _wait_for(out, r"1 object process\(es\) up", launch, timeout_s=90)
        router = ["--connect", f"tcp/127.0.0.1:{port}"]
        call = _run([str(console_script), "call", "counter", "add", '{"n": 5}', *router])
        assert call.stdout.strip() == "5", call.stdout
        watch = _run([str(console_script), "watch", "counter", "reading", "--count", "1", *router])
        assert "count" in watch.stdout, watch.stdout
        client = _run([sys.executable, "-m", "examples.counter.client", "--port", str(port)])
        assert "add(30) -> 90" in client.stdout
        assert "refused: count 90, limit 100" in client.stdout
        assert "published: count=90" in client.stdout
        assert "reading() -> count=90" in client.stdout
    finally:
        launch.send_signal(signal.SIGTERM)
        try:
            launch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            launch.kill()
            launch.wait()
    text = out.read_text()
    assert launch.returncode == 0, text
    assert "stopped cleanly" in text
    pids = launched_pids(text)
    assert len(pids) == 3  # the router, the name server, the counter's process
    assert not still_running(pids)
