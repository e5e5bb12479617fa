"""A simulator shared by the device objects of one process, paced by the o2ca2 clock.

The simulator object calls :meth:`LiveWorld.advance_to` from its periodic thread (10 ms by the
IDL, 20 ms in ``uris.yaml``) with the o2ca2 clock time of the step's release; the world runs as
many 10 ms physics steps as are due (so simulated time follows the clock, including a
deployment's time scale) and, at every camera tick (80 ms), takes a *snapshot* of what the
cameras see. Frames are rendered from the latest snapshot by whoever asks first
(:meth:`LiveWorld.frame`: the camera objects, in their own threads), so the physics thread never
waits for rendering and a camera nobody serves costs nothing; a camera waits for the next
snapshot with :meth:`LiveWorld.wait_snapshot` (a frame grabber's "frame complete") and renders it
at once.

When the host is too slow, at most :data:`MAX_CATCH_UP_STEPS` steps run per call and the rest
are dropped (counted in ``lagging_steps``): simulated time then runs slower than the clock, which
the real-time factor shows.

Time stamps handed to device clients are on the o2ca2 clock: ``stamp = origin + sim_time``,
where ``origin`` is the clock time of simulated time 0 (shifted forward by pauses and dropped
steps, so a stamp is always the clock time at which the state was current).

Every access to the simulator goes through :attr:`LiveWorld.lock` (the device objects are
separate o2ca2 objects, each with its own object lock, sharing this one simulator).
"""

from __future__ import annotations

import copy
import threading
from collections import deque
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simulator.params import SimulatorParams
from simulator.world import Simulator

__all__ = ["CAMERAS", "DUE_SLACK_S", "MAX_CATCH_UP_STEPS", "LiveFrame", "LiveWorld", "world"]

MAX_CATCH_UP_STEPS = 10
"""Largest number of 10 ms physics steps run in one call (100 ms of simulated time)."""
DUE_SLACK_S = 1e-6
"""A physics step due within this long after ``clock_s`` runs [s]. A periodic thread's release
times are sums of periods whose rounding errors add up (1e-10 s within minutes); a tighter
margin left the world one step behind its grid from then on, every camera snapshot a period
late."""
RTF_WINDOW_S = 2.0
"""Window of the real-time factor [clock s]."""
CAMERAS: tuple[str, ...] = ("forward", "downward")


@dataclass(frozen=True)
class LiveFrame:
    """A rendered frame with its o2ca2-clock time stamp [s] and frame number."""

    image: NDArray[np.uint8]
    stamp_s: float
    number: int


@dataclass(frozen=True)
class _Snapshot:
    """What the cameras see at one camera tick."""

    serial: int
    generation: int
    eta: NDArray
    target_m: NDArray
    time_s: float
    stamp_s: float


class LiveWorld:
    """One simulator, its pacing against the clock, and its latest camera frames."""

    def __init__(self, params: SimulatorParams | None = None) -> None:
        self.lock = threading.RLock()
        self._snapshot_taken = threading.Condition(self.lock)
        self._render_locks = {c: threading.Lock() for c in CAMERAS}
        self._numbers = dict.fromkeys(CAMERAS, 0)  # never reset: clients always see new frames
        self._serial = 0
        self._generation = 0
        self.configure(params)

    def configure(self, params: SimulatorParams | None) -> None:
        """Replace the simulator with a fresh one built from ``params`` (built and warmed up
        outside :attr:`lock`, then swapped in)."""
        sim = Simulator(params)
        sim.render_forward()  # warm-up: floor texture, compiled kernels (~1 s, once)
        sim.render_downward()
        sim.step()  # warm-up of the physics kernels (the first step loads them: ~20 ms)
        sim.reset()  # back to the initial state (same seed, same random streams)
        with self.lock:
            self.sim = sim
            self._restart()

    def _restart(self) -> None:
        self._generation += 1
        self.origin_s: float | None = None
        self.paused = False
        self.lagging_steps = 0
        self.physics_steps = 0
        self.frames_rendered = 0
        self._snapshot: _Snapshot | None = None
        self._frames: dict[str, tuple[int, LiveFrame] | None] = dict.fromkeys(CAMERAS)
        self._history: deque[tuple[float, float]] = deque()

    def reset(self, seed: int | None = None, eta: NDArray | None = None) -> None:
        """Reset the simulator (validated first: a bad pose leaves everything unchanged).

        The reset state (new renderers, random streams: ~30 ms) is built on a copy *outside*
        :attr:`lock` and swapped in, so the physics thread and the cameras never wait for
        it; the old simulator keeps running until the swap.
        """
        with self.lock:
            old = self.sim
        fresh = copy.copy(old)  # shares only the immutable parts; reset() replaces all state
        fresh.reset(seed=seed, eta=eta)  # raises ValueError on a bad pose: nothing changed
        with self.lock:
            self.sim = fresh
            self._restart()

    def stamp(self) -> float:
        """The o2ca2-clock time [s] of the current simulated state (0 before the first step)."""
        with self.lock:
            return (self.origin_s or 0.0) + self.sim.time_s

    def advance_to(self, clock_s: float) -> int:
        """Run the physics steps due at clock time ``clock_s`` [s]; returns how many ran."""
        with self.lock:
            sim = self.sim
            if self.origin_s is None:
                self.origin_s = clock_s - sim.time_s
                self._take_snapshot()
            if self.paused:
                self.origin_s = clock_s - sim.time_s
                return 0
            due = int((clock_s - self.origin_s - sim.time_s + DUE_SLACK_S) / sim.dt_s)
            run = min(max(due, 0), MAX_CATCH_UP_STEPS)
            if due > run:
                self.lagging_steps += due - run
                self.origin_s += (due - run) * sim.dt_s
            for _ in range(run):
                sim.step()
                self.physics_steps += 1
                if sim.camera_due():
                    self._take_snapshot()
            self._history.append((clock_s, sim.time_s))
            while self._history and self._history[0][0] < clock_s - RTF_WINDOW_S:
                self._history.popleft()
            return run

    def _take_snapshot(self) -> None:
        sim = self.sim
        self._serial += 1
        self._snapshot = _Snapshot(
            self._serial,
            self._generation,
            sim.state[:6].copy(),
            sim.target.position_m.copy(),
            sim.time_s,
            (self.origin_s or 0.0) + sim.time_s,
        )
        self._snapshot_taken.notify_all()

    def wait_snapshot(self, after: int, timeout_s: float) -> int:
        """Wait until a camera snapshot newer than serial ``after`` exists, at most
        ``timeout_s`` [s, wall]; returns the latest snapshot's serial (``after`` if none came)."""
        with self.lock:
            self._snapshot_taken.wait_for(
                lambda: self._snapshot is not None and self._snapshot.serial != after, timeout_s
            )
            return self._snapshot.serial if self._snapshot is not None else after

    def frame(self, camera: str) -> LiveFrame | None:
        """The latest frame of ``camera`` (rendered now if the latest camera tick is newer).

        ``None`` before the first camera tick. Rendering happens outside :attr:`lock`.
        """
        with self._render_locks[camera]:
            with self.lock:
                shot, done, sim = self._snapshot, self._frames[camera], self.sim
            if shot is None:
                return None
            if done is not None and done[0] == shot.serial:
                return done[1]
            if camera == "forward":
                image = sim.render_forward(shot.eta, shot.target_m).image
            else:
                image = sim.render_downward(shot.eta, shot.time_s).image
            with self.lock:
                if shot.generation != self._generation:  # reset meanwhile: stale
                    return None
                live = LiveFrame(image, shot.stamp_s, self._numbers[camera])
                self._numbers[camera] += 1
                self._frames[camera] = (shot.serial, live)
                self.frames_rendered += 1
                return live

    def real_time_factor(self) -> float:
        """Simulated seconds per clock second over the last ``RTF_WINDOW_S`` (NaN if unknown)."""
        with self.lock:
            if len(self._history) < 2:
                return float("nan")
            (c0, s0), (c1, s1) = self._history[0], self._history[-1]
            return (s1 - s0) / (c1 - c0) if c1 > c0 else float("nan")


_WORLDS: dict[str, LiveWorld] = {}
_WORLDS_LOCK = threading.Lock()


def world(name: str = "uris") -> LiveWorld:
    """The process's live world called ``name`` (created with default parameters on first use)."""
    with _WORLDS_LOCK:
        if name not in _WORLDS:
            _WORLDS[name] = LiveWorld()
        return _WORLDS[name]
