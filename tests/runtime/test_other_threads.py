"""The process's other threads favoured once it serves objects (priority.favour_other_threads).

Each case runs in a child process: nice values stay with the threads that got them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from o2ca2.runtime.priority import OTHER_THREADS_NICE

pytestmark = pytest.mark.timeout(60)

SCRIPT = """
import json, os, threading, time
from o2ca2.config import SystemConfig
from o2ca2.runtime.system import System
from o2ca2.testing.demo import Counter

before = os.getpriority(os.PRIO_PROCESS, 0)
with System(SystemConfig(priorities={mode!r}, warm_up_bytes=0)) as system:
    system.serve(Counter(), "c", period_s=0.01, priority=60)
    time.sleep(0.1)
    threads = {{}}
    for t in threading.enumerate():
        tid = t.native_id
        policy = os.sched_getscheduler(tid) & ~os.SCHED_RESET_ON_FORK
        threads[t.name] = [policy == os.SCHED_FIFO, os.getpriority(os.PRIO_PROCESS, tid)]
    child = int(os.popen("nice").read())  # a child process of the favoured main thread
print(json.dumps({{"before": before, "threads": threads, "child": child}}))
"""


def _run(mode: str, script: str = SCRIPT) -> dict:
    """``script`` for ``mode`` in a child process; its last line, as JSON."""
    out = subprocess.run(
        [sys.executable, "-c", script.format(mode=mode)],
        capture_output=True,
        text=True,
        timeout=50,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def _may_favour() -> bool:
    return hasattr(os, "sched_setscheduler") and os.geteuid() == 0


@pytest.mark.skipif(not _may_favour(), reason="needs root (or CAP_SYS_NICE) and Linux")
def test_auto_gives_the_other_threads_their_nice_and_keeps_object_threads_real_time() -> None:
    got = _run("auto")
    threads = got["threads"]
    assert threads["MainThread"] == [False, OTHER_THREADS_NICE]
    assert threads["c:periodic"][0] is True  # the object's threads stay SCHED_FIFO
    assert threads["c:requests"][0] is True
    assert got["child"] == got["before"]  # never inherited by a child process


PROCESS_SCRIPT = """
import json, os, threading, time
from o2ca2.runtime.priority import favour_this_process

before = os.getpriority(os.PRIO_PROCESS, 0)
applied = favour_this_process({mode!r})
nices = {{}}
def record():
    nices["started-later"] = os.getpriority(os.PRIO_PROCESS, threading.get_native_id())
t = threading.Thread(target=record)
t.start()
t.join()
nices["MainThread"] = os.getpriority(os.PRIO_PROCESS, threading.get_native_id())
print(json.dumps({{"before": before, "applied": applied, "nices": nices}}))
"""


@pytest.mark.skipif(not _may_favour(), reason="needs root (or CAP_SYS_NICE) and Linux")
def test_a_router_process_favours_itself_and_every_thread_it_starts() -> None:
    got = _run("auto", PROCESS_SCRIPT)
    assert got["applied"] is True
    assert got["nices"] == {"MainThread": OTHER_THREADS_NICE, "started-later": OTHER_THREADS_NICE}
    off = _run("off", PROCESS_SCRIPT)
    assert off["applied"] is False
    assert set(off["nices"].values()) == {off["before"]}


def test_off_leaves_every_thread_as_it_was() -> None:
    got = _run("off")
    assert {nice for _fifo, nice in got["threads"].values()} == {got["before"]}
    assert not any(fifo for fifo, _nice in got["threads"].values())
