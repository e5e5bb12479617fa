"""The target-tracking o2ca2 object (thesis §6.2, §6.4.2): vision computer, 12.5 frames/s.

Each forward colour frame the camera device publishes is processed as soon as it arrives (a
:class:`~objects.sensors.frame_worker.FrameWorker` thread, under the object lock) by
:class:`~objects.sensors.target_tracking.TargetTracker`, in order, and ``state`` is published
at once. The periodic step takes any frame not taken yet (a device given as a client is grabbed
from there) and notices a camera that stopped: it gives "not detected". ``target()`` gives the
last normalized position f, its velocity df/dt, the detected flag and the frame's time stamp;
``state`` is the same. Every ``report_every`` frames the log gets how old the frames were when
they arrived and when their result was ready (docs/results/target-following-deployed.md).
"""

from __future__ import annotations

from typing import Any

import o2ca2
from idl.common.types import TimeStamp
from idl.sensors.target_tracking import TargetState, TargetTrackingSkeleton, TargetVector
from objects.controllers.latency import LatencyLog
from objects.sensors.camera_source import CAMERA_STUB, CameraSource
from objects.sensors.frame_worker import FrameWorker
from objects.sensors.target_tracking.tracker import (
    TargetMeasurement,
    TargetTracker,
    TrackerConfig,
)

__all__ = ["TargetTrackingObject"]


def _vector(f: Any) -> TargetVector:
    return TargetVector(f_x=float(f[0]), f_y=float(f[1]), f_z=float(f[2]))


class TargetTrackingObject(TargetTrackingSkeleton):
    """Serves the target tracking of the forward camera ``camera`` (a device name or client)."""

    def __init__(
        self,
        camera: str | Any = "camera_forward",
        width_px: int = 384,
        height_px: int = 288,
        camera_stub: str = CAMERA_STUB,
        camera_operation: str = "grab",
        config: TrackerConfig | None = None,
        *,
        on_arrival: bool = True,
        report_every: int = 375,
    ) -> None:
        self._camera = CameraSource(camera, camera_stub, camera_operation, owner=self)
        self._worker = FrameWorker(self, self._camera, self._take_frames) if on_arrival else None
        self._latency = LatencyLog(report_every, "frames")
        self._tracker = TargetTracker(width_px, height_px, config)
        self._frames = 0
        self._detections = 0
        self._state = self._to_state(
            TargetMeasurement(0.0, False, [0.0] * 3, [0.0] * 3)  # type: ignore[arg-type]
        )

    def on_start(self) -> None:
        if self._worker is not None:
            self._worker.start()

    def step(self, tick: o2ca2.Tick) -> None:
        self._take_frames()

    def _take_frames(self) -> bool:
        """Process every frame not taken yet, oldest first; True if the state changed."""
        grabs = self._camera.new_frames()
        if grabs is None:
            self._tracker.reset()
            self._state = self._state.model_copy(
                update={
                    "detected": False,
                    "position": _vector([0.0] * 3),
                    "velocity": _vector([0.0] * 3),
                }
            )
            return True
        for grab in grabs:
            self._frames += 1
            m = self._tracker.process(grab.image, grab.stamp_s)
            self._detections += m.detected
            self._state = self._to_state(m)
            self._latency.log(grab.ages_s(self.clock.now()), self.log, self.object_name)
        return bool(grabs)

    def on_stop(self) -> None:
        if self._worker is not None:
            self._worker.stop()
        self._camera.close()

    def _to_state(self, m: TargetMeasurement) -> TargetState:
        return TargetState(
            stamp=TimeStamp(time_s=m.timestamp_s),
            detected=m.detected,
            position=_vector(m.f),
            velocity=_vector(m.df),
            size_px=float(m.size_px),
            u_px=float(m.centre_px[0]),
            v_px=float(m.centre_px[1]),
            frames=self._frames,
            detections=self._detections,
        )

    def target(self) -> TargetState:
        return self._state

    def state(self) -> TargetState:
        return self._state
