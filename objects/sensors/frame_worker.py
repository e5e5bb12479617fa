"""A vision object's frame-driven thread: process each camera frame as soon as it arrives.

A frame grabber wakes the image-processing thread when a frame is complete; a periodic step that
polls for frames adds up to one period of waiting to every result (40 ms mean for a 0.08 s step,
measured: docs/results/target-following-deployed.md). :class:`FrameWorker` is that wake-up for a
served vision object whose camera is watched (:class:`~objects.sensors.camera_source
.CameraSource` by name): a thread, at the object's priority, waits for the camera's next
published frame, runs ``take`` under the object lock (the same lock as its periodic step and its
requests, so they never interleave) and publishes ``attribute`` when ``take`` says the state
changed. The object's periodic step stays as it was: it takes any frame the worker has not taken
yet (none, normally) and notices a camera that stopped sending.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from o2ca2.runtime.priority import apply_thread_priority
from objects.sensors.camera_source import CameraSource

__all__ = ["FrameWorker"]

WAIT_S = 0.1
"""Longest wait for a frame before the thread looks at its stop flag again [s, wall]."""


class FrameWorker:
    """Runs ``take()`` (under ``owner``'s object lock) whenever ``camera`` has a new frame."""

    def __init__(
        self, owner: Any, camera: CameraSource, take: Callable[[], bool], attribute: str = "state"
    ) -> None:
        self._owner = owner
        self._camera = camera
        self._take = take
        self._attribute = attribute
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def start(self) -> bool:
        """Start the thread (the owner's ``on_start``); False (nothing started) when the camera
        is a ready client (nothing to wait for) or the owner is not served."""
        servant = getattr(self._owner, "_o2ca2_servant", None)
        if servant is None or not self._camera.watched or self.running:
            return False
        self._stop.clear()
        self._thread = threading.Thread(
            target=self._run, args=(servant,), name=f"{servant.name}:frames", daemon=True
        )
        self._thread.start()
        return True

    def stop(self) -> None:
        """Ask the thread to end (the owner's ``on_stop``, which runs under the object lock: the
        thread ends by itself within :data:`WAIT_S` once the lock is free; :meth:`join` waits)."""
        self._stop.set()

    def join(self, timeout_s: float) -> bool:
        """Wait for the thread to end (never call it holding the object lock); True if it did."""
        thread = self._thread
        if thread is not None:
            thread.join(timeout_s)
        return not self.running

    def _run(self, servant: Any) -> None:
        apply_thread_priority(servant.priority, servant.name, servant.system.config.priorities)
        while not self._stop.is_set():
            if not self._camera.wait(WAIT_S):
                continue
            try:
                with servant.lock:
                    if self._stop.is_set():
                        return
                    changed = self._take()
                if changed and not self._stop.is_set():
                    servant.publish(self._attribute)
            except Exception:  # a bad frame must not end the thread; the step still runs
                servant.log.exception("%s: processing a frame failed", servant.name)
