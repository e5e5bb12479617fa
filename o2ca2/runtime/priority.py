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
of priorities through the interpreter lock); threads started later take it as they start.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
import threading
from pathlib import Path
from typing import Any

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
    to new threads as well, every thread later started from :mod:`threading` (the transport's
    callback threads, thread pools) takes the nice itself as it starts (a one-shot
    :func:`threading.setprofile` hook; a profile function set before is kept). Returns how many
    threads were changed (0: not permitted, not Linux, or another mode).
    """
    if mode != "auto" or not _TASKS.is_dir() or not hasattr(os, "SCHED_RESET_ON_FORK"):
        return 0
    changed = 0
    for task in _TASKS.iterdir():
        try:
            changed += _favour(int(task.name))
        except ProcessLookupError:  # the thread ended meanwhile
            continue
        except PermissionError:
            return changed
    if changed:
        _favour_threads_started_later()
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


def _favour(tid: int) -> bool:
    """Thread ``tid`` at nice :data:`OTHER_THREADS_NICE` unless it is real-time (an object thread
    keeps its own priority); whether it was changed."""
    if os.sched_getscheduler(tid) & ~os.SCHED_RESET_ON_FORK != os.SCHED_OTHER:
        return False
    os.sched_setscheduler(tid, os.SCHED_OTHER | os.SCHED_RESET_ON_FORK, os.sched_param(0))
    os.setpriority(os.PRIO_PROCESS, tid, OTHER_THREADS_NICE)
    return True


def _favour_threads_started_later() -> None:
    previous = threading.getprofile()

    def favour_on_start(frame: Any, event: str, arg: Any) -> Any:
        sys.setprofile(previous)  # one shot: the thread's own profile function, if any, goes on
        with contextlib.suppress(OSError):
            _favour(threading.get_native_id())
        return previous(frame, event, arg) if previous is not None else None

    if getattr(previous, "__name__", "") != favour_on_start.__name__:  # once per process
        threading.setprofile(favour_on_start)
