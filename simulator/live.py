"""A simulator shared by the device objects of one process, paced by the o2ca2 clock.

The simulator object calls :meth:`LiveWorld.advance_to` from its 10 ms periodic thread with the
o2ca2 clock time; the world runs as many physics steps as are due (so simulated time follows the
clock, including a deployment's time scale), renders both cameras at every camera tick, and
keeps the latest frames for the camera device objects. When the host is too slow, at most
:data:`MAX_CATCH_UP_STEPS` steps run per call and the rest are dropped (counted in
``lagging_steps``): simulated time then runs slower than the clock, which the real-time factor
shows.

Time stamps handed to device clients are on the o2ca2 clock: ``stamp = origin + sim_time``,
where ``origin`` is the clock time of simulated time 0 (shifted forward by pauses and dropped
steps, so a stamp is always the clock time at which the state was current).

Every access goes through :attr:`LiveWorld.lock` (the device objects are separate o2ca2
objects, each with its own object lock, sharing this one simulator).
"""

from __future__ import annotations

import threading
from collections import deque
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simulator.params import SimulatorParams
from simulator.world import Simulator

__all__ = ["MAX_CATCH_UP_STEPS", "LiveFrame", "LiveWorld", "world"]

MAX_CATCH_UP_STEPS = 10
"""Largest number of 10 ms physics steps run in one call (100 ms of simulated time)."""
RTF_WINDOW_S = 2.0
"""Window of the real-time factor [clock s]."""


@dataclass(frozen=True)
class LiveFrame:
    """A rendered frame with its o2ca2-clock time stamp [s] and frame number."""

    image: NDArray[np.uint8]
    stamp_s: float
    number: int


class LiveWorld:
    """One simulator, its pacing against the clock, and its latest camera frames."""

    def __init__(self, params: SimulatorParams | None = None) -> None:
        self.lock = threading.RLock()
        self._numbers = {"forward": 0, "downward": 0}  # never reset: clients see new frames
        self.configure(params)

    def configure(self, params: SimulatorParams | None) -> None:
        """Replace the simulator with a fresh one built from ``params``."""
        with self.lock:
            self.sim = Simulator(params)
            self.sim.render_forward()  # warm-up: floor texture, compiled kernels (~1 s, once)
            self.sim.render_downward()
            self._restart()

    def _restart(self) -> None:
        self._generation = getattr(self, "_generation", 0) + 1
        self.origin_s: float | None = None
        self.paused = False
        self.lagging_steps = 0
        self.physics_steps = 0
        self.frame_pairs = 0
        self.frames: dict[str, LiveFrame | None] = {"forward": None, "downward": None}
        self._history: deque[tuple[float, float]] = deque()

    def reset(self, seed: int | None = None, eta: NDArray | None = None) -> None:
        """Reset the simulator (validated first: a bad pose leaves everything unchanged)."""
        with self.lock:
            if eta is not None:
                self.sim.check_pose(eta)
            self.sim.reset(seed=seed, eta=eta)
            self._restart()

    def stamp(self) -> float:
        """The o2ca2-clock time [s] of the current simulated state (0 before the first step)."""
        with self.lock:
            return (self.origin_s or 0.0) + self.sim.time_s

    def advance_to(self, clock_s: float) -> int:
        """Run the physics steps due at clock time ``clock_s`` [s]; returns how many ran.

        Only the physics holds :attr:`lock`; the frames of a camera tick are rendered from a
        snapshot of the state after the lock is released, so device calls never wait for
        rendering. Call it from one thread only (the simulator object's periodic thread).
        """
        shots: list[tuple[NDArray, NDArray, float, float]] = []
        with self.lock:
            sim, generation = self.sim, self._generation
            if self.origin_s is None:
                self.origin_s = clock_s - sim.time_s
                shots.append(self._snapshot())
            if self.paused:
                self.origin_s = clock_s - sim.time_s
                run = 0
            else:
                due = int((clock_s - self.origin_s - sim.time_s) / sim.dt_s + 1e-9)
                run = min(max(due, 0), MAX_CATCH_UP_STEPS)
                if due > run:
                    self.lagging_steps += due - run
                    self.origin_s += (due - run) * sim.dt_s
                for _ in range(run):
                    sim.step()
                    self.physics_steps += 1
                    if sim.camera_due():
                        shots.append(self._snapshot())
                self._history.append((clock_s, sim.time_s))
                while self._history and self._history[0][0] < clock_s - RTF_WINDOW_S:
                    self._history.popleft()
        for shot in shots[-1:]:  # a late call renders only the newest instant
            self._render(sim, generation, *shot)
        return run

    def _snapshot(self) -> tuple[NDArray, NDArray, float, float]:
        sim = self.sim
        stamp = (self.origin_s or 0.0) + sim.time_s
        return sim.state[:6].copy(), sim.target.position_m.copy(), sim.time_s, stamp

    def _render(
        self, sim: Simulator, generation: int, eta: NDArray, target: NDArray, t: float, stamp: float
    ) -> None:
        forward = sim.render_forward(eta, target).image
        downward = sim.render_downward(eta, t).image
        with self.lock:
            if generation != self._generation:  # reset meanwhile: drop the stale frames
                return
            for name, image in (("forward", forward), ("downward", downward)):
                self.frames[name] = LiveFrame(image, stamp, self._numbers[name])
                self._numbers[name] += 1
            self.frame_pairs += 1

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
