"""Thread priorities through the OS scheduler (thesis §6.4.1: each object thread has a priority).

An o2ca2 priority is an integer 1..99, higher = more urgent (the SCHED_FIFO range). Where the
process may use real-time scheduling (root or CAP_SYS_NICE) the thread gets ``SCHED_FIFO`` with
``SCHED_RESET_ON_FORK`` (child processes never inherit it). Otherwise it stays ``SCHED_OTHER`` and
gets a nice value: unprivileged processes can only lower their priority, so priorities below the
default (50) map to positive nice values and higher ones stay at nice 0. One warning per process
says which fallback is in use.

The process's other threads (the main thread, the transport's callback threads) run no object
code on a schedule but often hold the interpreter lock an object thread waits for: where
real-time scheduling is permitted, :func:`favour_other_threads` gives them nice
:data:`OTHER_THREADS_NICE` once the process serves objects, so that programs starting on the
same machine cannot keep a lock holder off the CPU while the object threads wait (an inversion
of priorities through the interpreter lock).
"""

from __future__ import annotations

import logging
import os
import threading
from pathlib import Path

__all__ = [
    "DEFAULT_PRIORITY",
    "OTHER_THREADS_NICE",
    "apply_thread_priority",
    "favour_other_threads",
    "favour_this_process",
    "nice_for",
]

DEFAULT_PRIORITY = 50
OTHER_THREADS_NICE = -10  # the process's SCHED_OTHER threads once it serves objects (auto mode)
_TASKS = Path("/proc/self/task")
_log = logging.getLogger("o2ca2.runtime.priority")
_warned = threading.Event()


def nice_for(priority: int) -> int:
    """The nice value used for ``priority`` when real-time scheduling is not permitted."""
    return max(0, min(19, (DEFAULT_PRIORITY - priority) * 19 // (DEFAULT_PRIORITY - 1)))


def apply_thread_priority(priority: int | None, who: str, mode: str = "auto") -> str:
    """Apply ``priority`` to the calling thread; return a description of what was applied.

    ``mode``: ``auto`` (real-time where permitted), ``nice`` (never real-time), ``off``.
    """
    if priority is None or mode == "off":
        return "default"
    priority = max(1, min(99, int(priority)))
    tid = threading.get_native_id()
    reason = "real-time disabled by the system config"
    if mode == "auto" and hasattr(os, "sched_setscheduler"):
        try:
            policy = os.SCHED_FIFO | getattr(os, "SCHED_RESET_ON_FORK", 0)
            os.sched_setscheduler(tid, policy, os.sched_param(priority))
            return f"SCHED_FIFO {priority}"
        except (PermissionError, OSError) as exc:
            reason = str(exc)
    nice = nice_for(priority)
    try:
        os.setpriority(os.PRIO_PROCESS, tid, nice)
        applied = f"SCHED_OTHER nice {nice}"
    except (PermissionError, OSError) as exc:
        applied = f"SCHED_OTHER unchanged ({exc})"
    if mode == "auto" and not _warned.is_set():
        _warned.set()
        _log.warning(
            "real-time priorities are not permitted (%s): %s threads use %s "
            "(run with CAP_SYS_NICE for SCHED_FIFO)",
            reason,
            who,
            applied,
        )
    return applied


def favour_other_threads(mode: str = "auto") -> int:
    """Give every ``SCHED_OTHER`` thread of this process nice :data:`OTHER_THREADS_NICE`.

    Only in ``auto`` mode and where permitted (the same privilege as real-time scheduling).
    Children never inherit it (``SCHED_RESET_ON_FORK``), and since the kernel applies that reset
    to new threads as well, threads started later (the transport's callback threads, thread
    pools) start at nice 0: giving them the nice too was measured and not kept
    (docs/performance.md, "Threads started later"). Returns how many threads were changed (0:
    not permitted, not Linux, or another mode).
    """
    if mode != "auto" or not _TASKS.is_dir() or not hasattr(os, "SCHED_RESET_ON_FORK"):
        return 0
    changed = 0
    for task in _TASKS.iterdir():
        tid = int(task.name)
        try:
            if os.sched_getscheduler(tid) & ~os.SCHED_RESET_ON_FORK != os.SCHED_OTHER:
                continue  # an object thread (real-time) keeps its own priority
            os.sched_setscheduler(tid, os.SCHED_OTHER | os.SCHED_RESET_ON_FORK, os.sched_param(0))
            os.setpriority(os.PRIO_PROCESS, tid, OTHER_THREADS_NICE)
            changed += 1
        except ProcessLookupError:  # the thread ended meanwhile
            continue
        except PermissionError:
            return changed
    return changed


def favour_this_process(mode: str = "auto") -> bool:
    """The calling thread, and every thread started from it later, at nice
    :data:`OTHER_THREADS_NICE`: for a process that runs no object but carries the objects'
    messages (a host's router), called before it starts its threads. Plain inheritance, no
    ``SCHED_RESET_ON_FORK``: such a process starts no other program. Only in ``auto`` mode and
    where permitted; whether it was applied.
    """
    if mode != "auto" or not hasattr(os, "SCHED_RESET_ON_FORK"):
        return False
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), OTHER_THREADS_NICE)
    except PermissionError:
        return False
    return True
