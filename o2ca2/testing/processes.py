"""For tests that launch a deployment: the processes its log names, and whether they are gone."""

from __future__ import annotations

import os
import re
import time

__all__ = ["is_running", "launched_pids", "still_running"]

_STARTED = re.compile(r"started, pid (\d+)")  # the supervisor's line for each process it starts


def launched_pids(log_text: str) -> list[int]:
    """The pid of every process a launch log says was started, in order."""
    return [int(pid) for pid in _STARTED.findall(log_text)]


def still_running(pids: list[int], timeout_s: float = 5.0) -> list[int]:
    """Those of ``pids`` still running after waiting up to ``timeout_s`` for all to end."""
    deadline = time.monotonic() + timeout_s
    while True:
        alive = [pid for pid in pids if is_running(pid)]
        if not alive or time.monotonic() > deadline:
            return alive
        time.sleep(0.05)


def is_running(pid: int) -> bool:
    """Whether a process ``pid`` exists (a zombie not yet reaped counts)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True
