"""Start, watch, restart and stop child processes.

The :class:`Supervisor` runs on the launcher's main thread: :meth:`Supervisor.poll` reaps exits and
performs due restarts; :meth:`Supervisor.stop_all` stops every process in the reverse order of their
first start (SIGTERM, then SIGKILL after the grace period). Each child runs in its own session
(process group), so the terminal's Ctrl-C reaches only the launcher, which then stops the children
in order, and a stop kills any grandchildren too. On Linux each child also gets SIGKILL if the
launcher dies without stopping it (``PR_SET_PDEATHSIG``), so no process is left behind.

Restart policy (see :class:`o2ca2.deploy.schema.RestartPolicy`): the back-off doubles from
``backoff_s`` to ``backoff_max_s``; a run of ``max_restarts`` restarts, none lasting ``stable_s``,
is a crash loop: the process is left stopped and reported.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

from o2ca2.deploy.logs import LogSink, ProcessLog
from o2ca2.deploy.schema import RestartPolicy

__all__ = ["Child", "ChildSpec", "State", "Supervisor", "describe_status"]

_PR_SET_PDEATHSIG = 1


def _pdeathsig() -> Callable[[], None] | None:
    """A ``preexec_fn`` asking the kernel to SIGKILL the child when the launcher dies (Linux)."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None

    def set_death_signal() -> None:
        prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)

    return set_death_signal


_PREEXEC = _pdeathsig()


class State(Enum):
    """Where a supervised process is in its life."""

    RUNNING = "running"
    BACKOFF = "backoff"  # exited, restart scheduled
    EXITED = "exited"  # exited and not restarted (policy), status 0
    FAILED = "failed"  # exited with an error and not restarted (policy never)
    CRASH_LOOP = "crash-loop"  # gave up after max_restarts quick restarts
    STOPPED = "stopped"  # stopped by the supervisor


@dataclass(frozen=True)
class ChildSpec:
    """How to run one process. ``host``/``name`` label its logs (``host/name``)."""

    host: str
    name: str
    argv: Sequence[str]
    restart: RestartPolicy = field(default_factory=lambda: RestartPolicy(policy="never"))
    env: Mapping[str, str] | None = None  # added to the launcher's environment
    cwd: Path | None = None


@dataclass
class Child:
    """One supervised process and its history."""

    spec: ChildSpec
    log: ProcessLog
    process: subprocess.Popen[bytes] | None = None
    state: State = State.RUNNING
    started_at: float = 0.0  # [s] monotonic
    quick_restarts: int = 0  # consecutive restarts that did not reach stable_s
    restarts: int = 0  # every restart
    restart_at: float = 0.0  # [s] monotonic, when in BACKOFF
    exit_status: int | None = None  # last return code (negative: killed by that signal)
    killed: bool = False  # the last stop needed SIGKILL

    @property
    def label(self) -> str:
        return self.log.label

    @property
    def pid(self) -> int | None:
        return None if self.process is None else self.process.pid

    def alive(self) -> bool:
        return self.process is not None and self.process.poll() is None


def describe_status(status: int | None) -> str:
    """``0`` → ``exit 0``, ``-9`` → ``killed by SIGKILL``."""
    if status is None:
        return "running"
    if status < 0:
        try:
            return f"killed by {signal.Signals(-status).name}"
        except ValueError:
            return f"killed by signal {-status}"
    return f"exit {status}"


class Supervisor:
    """Owns every child process of one launcher."""

    def __init__(self, sink: LogSink) -> None:
        self.sink = sink
        self.children: list[Child] = []  # in order of first start
        self.on_give_up: Callable[[Child], None] | None = None

    # -- starting ---------------------------------------------------------------------------------

    def start(self, spec: ChildSpec) -> Child:
        """Start ``spec`` now and supervise it."""
        child = Child(spec, self.sink.open(spec.host, spec.name))
        self.children.append(child)
        self._spawn(child)
        return child

    def _spawn(self, child: Child) -> None:
        env = dict(os.environ)
        env.update(child.spec.env or {})
        env.setdefault("PYTHONUNBUFFERED", "1")
        child.process = subprocess.Popen(
            list(child.spec.argv),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            env=env,
            cwd=child.spec.cwd,
            start_new_session=True,
            preexec_fn=_PREEXEC,
        )
        assert child.process.stdout is not None
        child.log.follow(child.process.stdout)
        child.state = State.RUNNING
        child.started_at = time.monotonic()
        child.exit_status = None
        child.log.event(f"started, pid {child.process.pid}")

    # -- watching ---------------------------------------------------------------------------------

    def poll(self) -> None:
        """Reap exited children, schedule restarts per policy and perform the due ones."""
        now = time.monotonic()
        for child in self.children:
            if child.state is State.RUNNING and child.process is not None:
                status = child.process.poll()
                if status is not None:
                    self._exited(child, status, now)
            elif child.state is State.BACKOFF and now >= child.restart_at:
                child.restarts += 1
                self._spawn(child)

    def _exited(self, child: Child, status: int, now: float) -> None:
        child.exit_status = status
        policy = child.spec.restart
        uptime = now - child.started_at
        child.log.event(f"exited ({describe_status(status)}) after {uptime:.1f} s")
        wants = policy.policy == "always" or (policy.policy == "on-failure" and status != 0)
        if not wants:
            child.state = State.EXITED if status == 0 else State.FAILED
            if status != 0:
                self._give_up(child)
            return
        if uptime >= policy.stable_s:
            child.quick_restarts = 0
        if child.quick_restarts >= policy.max_restarts:
            child.state = State.CRASH_LOOP
            child.log.event(
                f"crash loop: {child.quick_restarts} restart(s) within {policy.stable_s:g} s each;"
                " giving up"
            )
            self._give_up(child)
            return
        delay = min(policy.backoff_s * 2**child.quick_restarts, policy.backoff_max_s)
        child.quick_restarts += 1
        child.state = State.BACKOFF
        child.restart_at = now + delay
        child.log.event(f"restarting in {delay:.2f} s (restart {child.quick_restarts})")

    def _give_up(self, child: Child) -> None:
        if self.on_give_up is not None:
            self.on_give_up(child)

    def failed(self) -> list[Child]:
        """Children left stopped by an error (policy never, or crash loop)."""
        return [c for c in self.children if c.state in (State.FAILED, State.CRASH_LOOP)]

    # -- stopping ---------------------------------------------------------------------------------

    def stop(self, child: Child, grace_s: float) -> bool:
        """Stop one child: SIGTERM to its process group, SIGKILL after ``grace_s``.

        Returns True when it exited by itself within the grace period (a clean stop).
        """
        if child.state is State.BACKOFF:
            child.state = State.STOPPED
            return True
        process = child.process
        if process is None or process.poll() is not None:
            if child.state is State.RUNNING:
                child.state = State.STOPPED
            return True
        _signal_group(process.pid, signal.SIGTERM)
        try:
            status = process.wait(timeout=grace_s)
            clean = True
        except subprocess.TimeoutExpired:
            _signal_group(process.pid, signal.SIGKILL)
            status = process.wait()
            child.killed, clean = True, False
        _signal_group(process.pid, signal.SIGKILL)  # any grandchild left in the group
        child.exit_status = status
        child.state = State.STOPPED
        child.log.event(
            f"stopped ({describe_status(status)})"
            + ("" if clean else f" after {grace_s:g} s grace")
        )
        return clean

    def stop_all(self, grace_s: float) -> bool:
        """Stop every child in the reverse order of first start; True when all stopped cleanly."""
        clean = True
        for child in reversed(self.children):
            clean = self.stop(child, grace_s) and clean
        for child in self.children:
            child.log.close()
        return clean


def _signal_group(pid: int, sig: signal.Signals) -> None:
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pid, sig)
