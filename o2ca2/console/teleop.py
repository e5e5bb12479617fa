"""Teleoperation: key presses → stepped surge/yaw levels → commands at the controller's rate.

Terminals report key presses, not releases: a held key auto-repeats. A key counts as *held* while
its presses keep coming (the last one less than ``hold_s`` ago, longer than the terminal's
auto-repeat delay). While held, :class:`TeleopSender` sends the current levels to the high-level
controller's teleoperation operation once per controller period; when released it sends nothing
(levels fall back to 0), so the teleoperation behaviour's commands go stale and it deactivates by
itself. ``space`` stops at once: levels to 0 and, when the controller has one, its "joystick
released" operation (``release_teleoperation``). Levels are normalized to [-1, 1]: surge +
forward, yaw + to starboard (turn right).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from o2ca2 import errors
from o2ca2.console.backend import Backend
from o2ca2.console.roles import release_call, teleop_call

__all__ = ["KEYS", "TeleopSender", "TeleopState", "TeleopTarget"]

_log = logging.getLogger("o2ca2.console.teleop")

# key name → (surge step sign, yaw step sign)
KEYS: dict[str, tuple[int, int]] = {
    "w": (1, 0),
    "up": (1, 0),
    "s": (-1, 0),
    "down": (-1, 0),
    "a": (0, -1),
    "left": (0, -1),
    "d": (0, 1),
    "right": (0, 1),
}


def _clip(value: float) -> float:
    return max(-1.0, min(1.0, round(value, 6)))


class TeleopState:
    """Surge and yaw levels in [-1, 1], stepped by key presses; zero once the keys are released.

    Each axis steps at most once per ``step_interval_s`` [s]: a tap steps once, a held key
    (auto-repeat, ~30 presses/s) ramps by ``step`` every ``step_interval_s`` instead of jumping
    to full scale at once.
    """

    def __init__(
        self,
        step: float = 0.1,
        hold_s: float = 0.6,
        clock: Callable[[], float] = time.monotonic,
        step_interval_s: float = 0.15,
    ) -> None:
        self.step, self.hold_s, self._clock = step, hold_s, clock
        self.step_interval_s = step_interval_s
        self._last_step: dict[str, float] = {}  # axis → time of its last step
        self.surge = 0.0
        self.yaw = 0.0
        self._last_press: float | None = None
        self._release = False
        self._lock = threading.Lock()

    def press(self, key: str) -> bool:
        """Apply one key press (``w a s d``, arrows, ``space`` = stop); False for other keys."""
        with self._lock:
            if key in ("space", "0"):
                self.surge = self.yaw = 0.0
                self._last_press = None
                self._release = True
                return True
            if key not in KEYS:
                return False
            ds, dy = KEYS[key]
            now = self._clock()
            axis = "surge" if ds else "yaw"
            last = self._last_step.get(axis)
            if last is None or now - last >= self.step_interval_s or not self._held_locked():
                self.surge = _clip(self.surge + ds * self.step)
                self.yaw = _clip(self.yaw + dy * self.step)
                self._last_step[axis] = now
            self._last_press = now
            return True

    def take_release(self) -> bool:
        """True once after ``space``: the operator asked to release the joystick at once."""
        with self._lock:
            release, self._release = self._release, False
            return release

    @property
    def held(self) -> bool:
        """True while key presses keep coming."""
        with self._lock:
            return self._held_locked()

    def _held_locked(self) -> bool:
        return self._last_press is not None and self._clock() - self._last_press <= self.hold_s

    def command(self) -> tuple[float, float] | None:
        """``(surge, yaw)`` to send now, or None when released (levels are reset to 0)."""
        with self._lock:
            if self._held_locked():
                return self.surge, self.yaw
            self.surge = self.yaw = 0.0
            self._last_press = None
            return None


@dataclass
class TeleopTarget:
    """The high-level controller to drive: its name and period [s]."""

    name: str
    period_s: float


def find_target(backend: Backend) -> TeleopTarget | None:
    """The first high-level controller with a teleoperation operation."""
    for row in backend.by_role("high_level"):
        if teleop_call(row.operations, row.idl_text, 0.0, 0.0) is not None:
            period = (row.status or {}).get("period_s") or 0.3
            return TeleopTarget(row.name, float(period))
    return None


class TeleopSender:
    """A thread that sends ``state``'s command to the controller once per period while held."""

    def __init__(
        self,
        backend: Backend,
        state: TeleopState,
        target: Callable[[], TeleopTarget | None] | None = None,
    ) -> None:
        self.backend, self.state = backend, state
        self._target = target or (lambda: find_target(backend))
        self.sent = 0
        self.last_error = ""
        self.last_command: tuple[float, float] | None = None
        self.target: TeleopTarget | None = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="console-teleop", daemon=True)

    def start(self) -> TeleopSender:
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread.ident is not None:
            self._thread.join(2.0)

    @property
    def sending(self) -> bool:
        return self.state.held and self.target is not None

    def _run(self) -> None:
        while not self._stop.is_set():
            period = self.target.period_s if self.target else 0.3
            started = time.monotonic()
            if self.state.take_release():
                self._release()
            command = self.state.command()
            self.last_command = command
            if command is not None:
                self._send(*command)
            self._stop.wait(max(0.02, period - (time.monotonic() - started)))

    def _release(self) -> None:
        target = self.target or self._target()
        row = self.backend.row(target.name) if target else None
        call = release_call(row.operations) if row else None
        if target is None or call is None:
            return
        try:
            self.backend.call_sync(target.name, call, timeout_s=max(0.1, target.period_s))
        except errors.O2ca2Error as exc:
            self.last_error = str(exc)

    def _send(self, surge: float, yaw: float) -> None:
        target = self.target = self._target()
        if target is None:
            self.last_error = "no high-level controller with a teleoperation operation"
            return
        row = self.backend.row(target.name)
        call = teleop_call(row.operations if row else [], row.idl_text if row else "", surge, yaw)
        if call is None:
            self.last_error = f"{target.name} has no teleoperation operation"
            return
        try:
            self.backend.call_sync(target.name, call, timeout_s=max(0.1, target.period_s))
            self.sent += 1
            self.last_error = ""
        except errors.O2ca2Error as exc:
            self.last_error = str(exc)
            _log.debug("teleop send failed: %s", exc)
