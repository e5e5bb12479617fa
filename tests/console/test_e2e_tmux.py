"""End to end: the URIS deployment, the console in a real terminal (tmux), the robot driven by keys.

Starts ``o2ca2 launch deployments/uris.yaml`` (three simulated hosts, TLS + ACL), opens
``o2ca2 console deployments/uris.yaml`` in a detached tmux session, holds ``w`` on the
teleoperation panel and checks through the objects (high-level controller state, simulator ground
truth) that the robot moved, that the teleoperation behaviour deactivated by itself once the key
was released, and that ``x`` disabled every thruster. Needs tmux (``./dev`` installs it when run as
root); takes one to three minutes. ``O2CA2_E2E=0`` skips it.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import uuid
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from o2ca2.client.directory import raw_call
from o2ca2.console import control
from o2ca2.console.backend import Backend
from o2ca2.console.connection import config_from_deployment
from o2ca2.runtime.system import System
from o2ca2.testing import free_ports

ROOT = Path(__file__).resolve().parents[2]
DEPLOYMENT = ROOT / "deployments" / "uris.yaml"

pytestmark = [
    pytest.mark.zenoh,
    pytest.mark.slow,
    pytest.mark.skipif(os.environ.get("O2CA2_E2E") == "0", reason="O2CA2_E2E=0 skips it"),
    pytest.mark.skipif(shutil.which("tmux") is None, reason="needs tmux (apt-get install tmux)"),
]


def _wait(predicate: Callable[[], Any], timeout_s: float, what: str) -> Any:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with contextlib.suppress(Exception):
            value = predicate()
            if value:
                return value
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


class Tmux:
    """One detached tmux server (its own socket) running one command."""

    def __init__(self, command: str, width: int = 160, height: int = 50) -> None:
        self.socket = f"o2ca2-e2e-{uuid.uuid4().hex[:8]}"
        self._run(
            "new-session", "-d", "-s", "console", "-x", str(width), "-y", str(height), command
        )

    def _run(self, *args: str) -> str:
        out = subprocess.run(
            ["tmux", "-L", self.socket, *args], capture_output=True, text=True, timeout=10
        )
        return out.stdout

    def keys(self, *keys: str) -> None:
        self._run("send-keys", "-t", "console", *keys)

    def screen(self) -> str:
        return self._run("capture-pane", "-p", "-t", "console")

    def close(self) -> None:
        subprocess.run(["tmux", "-L", self.socket, "kill-server"], capture_output=True, timeout=10)


def _objects_shown(screen: str) -> int:
    """The object count on the console's status line (0 before the first refresh)."""
    import re

    found = re.search(r"objects: (\d+)\s+name server: ok", screen)
    return int(found.group(1)) if found else 0


def _state(system: System) -> dict[str, Any]:
    reply = raw_call(system, "high_level_controller", "_get_state", {}, 2.0)
    return reply.get("result", reply) if isinstance(reply, dict) else reply


def _truth(system: System) -> dict[str, Any]:
    reply = raw_call(system, "ground_truth", "state", {}, 2.0)
    return reply.get("result", reply) if isinstance(reply, dict) else reply


@pytest.mark.timeout(420)
def test_drive_the_robot_with_keys_in_a_real_terminal() -> None:
    base = free_ports(3)
    logs = tempfile.mkdtemp(prefix="o2ca2-e2e-")
    launch = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "o2ca2.cli",
            "launch",
            str(DEPLOYMENT),
            "--base-port",
            str(base),
            "--log-dir",
            logs,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        cwd=ROOT,
        start_new_session=True,
    )
    lines: list[str] = []
    up = threading.Event()

    def read() -> None:
        assert launch.stdout is not None
        for line in launch.stdout:
            lines.append(line)
            if "object process(es) up" in line:
                up.set()

    threading.Thread(target=read, daemon=True).start()
    tmux: Tmux | None = None
    try:
        assert up.wait(240), "the deployment did not come up:\n" + "".join(lines[-30:])
        config = config_from_deployment(str(DEPLOYMENT), "supervision", base_port=base)
        with System(config, configure_clock=False) as system:
            backend = Backend(system)
            backend.refresh_once()
            for behaviour in ("target_recovery", "target_following"):  # only the operator drives
                # just after start-up the controller's first steps may still hold it (peers warm
                # up): retry with a generous timeout until it answers
                _wait(
                    lambda b=behaviour: (
                        control.set_behaviour(
                            backend, "high_level_controller", b, False, timeout_s=3.0
                        ).ok
                    ),
                    60,
                    f"disabling {behaviour}",
                )
            command = (
                f"cd {ROOT} && {sys.executable} -m o2ca2.cli console {DEPLOYMENT} "
                f"--base-port {base}; sleep 60"
            )
            tmux = Tmux(command)
            try:
                _wait(lambda: _objects_shown(tmux.screen()) >= 15, 60, "the objects table")
            except AssertionError:
                raise AssertionError("console screen:\n" + tmux.screen()) from None
            tmux.keys("3")
            _wait(lambda: "Teleoperation" in tmux.screen(), 20, "the teleoperation panel")
            start = _truth(system)["pose"]
            active_seen = False
            t0 = time.monotonic()
            while time.monotonic() - t0 < 4.0:  # hold w (auto-repeat every 100 ms)
                tmux.keys("w")
                time.sleep(0.1)
                if not active_seen and time.monotonic() - t0 > 1.5:
                    active_seen = _state(system)["teleoperation"]["activation"] == 1.0
            assert active_seen, "the teleoperation behaviour never became active"
            assert "SENDING" in tmux.screen() or "released" in tmux.screen()
            moved = _truth(system)["pose"]
            distance = math.hypot(moved["x"] - start["x"], moved["y"] - start["y"])
            assert distance > 0.05, f"the robot moved only {distance:.3f} m"
            # released: no more commands, so the behaviour deactivates by itself (max age 1 s)
            _wait(lambda: _state(system)["teleoperation"]["activation"] == 0.0, 10, "release")
            _wait(lambda: "released: nothing is sent" in tmux.screen(), 10, "the released gauge")
            tmux.keys("x")  # emergency stop from the console
            _wait(
                lambda: all(
                    raw_call(system, n, "read", {}, 2.0)["result"]["enabled"] is False
                    for n in ("thruster_x1", "thruster_x2", "thruster_z1", "thruster_z2")
                ),
                20,
                "every thruster disabled",
            )
            backend.close()
    finally:
        if tmux is not None:
            tmux.close()
        if launch.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(launch.pid, signal.SIGTERM)
            try:
                launch.wait(30)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(launch.pid, signal.SIGKILL)
                launch.wait(10)
        shutil.rmtree(logs, ignore_errors=True)
