"""A process's log: its last lines read by the launcher while the pump thread appends."""

from __future__ import annotations

import threading

import pytest

from o2ca2.deploy.logs import LogSink

pytestmark = pytest.mark.timeout(60)


def test_the_last_lines_can_be_read_while_lines_arrive() -> None:
    log = LogSink(None, stream=None).open("onboard", "simulator")
    done = threading.Event()

    def pump() -> None:
        for i in range(100_000):
            log.line(f"line {i}\n")
        done.set()

    thread = threading.Thread(target=pump)
    thread.start()
    reads = 0
    try:
        while not done.is_set():  # "deque mutated during iteration" before the lock
            log.said("o2ca2-host ready")
            log.last_lines(40)
            reads += 1
    finally:
        thread.join()
    assert reads > 0
    assert log.last_lines(2) == ["line 99998", "line 99999"]
    assert log.said("line 99999") and not log.said("o2ca2-host ready")
