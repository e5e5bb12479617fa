"""The localization o2ca2 object (thesis §6.3, §6.4.2): vision computer, 12.5 frames/s.

Each downward frame the camera device publishes is processed as soon as it arrives (a
:class:`~objects.sensors.frame_worker.FrameWorker` thread, under the object lock) by
:class:`~objects.sensors.localization.Localizer`, in order, and ``state`` is published at once;
the periodic step takes any frame not taken yet (a device given as a client is grabbed from
there) and notices a camera that stopped. ``odometry()`` gives the last estimate — pose in {T},
velocity in {R}, validity and the frame's time stamp — which the controllers read from the
published ``state`` (with the diagnostics). Every ``report_every`` frames the log gets how old
the frames were when they arrived and when their estimate was ready.

When the camera does not answer, the estimate keeps its old time stamp and is marked invalid, so
its age tells clients it is stale. Constructed with the calibrated camera file (default
``objects/sensors/cameras/downward.json``, written by the calibration tool).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import o2ca2
from idl.common.types import Odometry, Pose, TimeStamp, Velocity
from idl.sensors.localization import LocalizationSkeleton, LocalizationState, PositionSource
from objects.controllers.latency import LatencyLog
from objects.sensors.camera_source import CAMERA_STUB, CameraSource
from objects.sensors.frame_worker import FrameWorker
from objects.sensors.localization.localizer import LocalizationEstimate, Localizer, LocalizerConfig
from simulator.camera_model import CameraModel

__all__ = ["DEFAULT_CAMERA_FILE", "LocalizationObject"]

DEFAULT_CAMERA_FILE = Path(__file__).resolve().parents[1] / "cameras" / "downward.json"
_SOURCES = {"mark": PositionSource.SOURCE_MARK, "tracking": PositionSource.SOURCE_TRACKING}


def _pose(eta: Any) -> Pose:
    x, y, z, roll, pitch, yaw = (float(v) if math.isfinite(float(v)) else 0.0 for v in eta)
    return Pose(x=x, y=y, z=z, roll=roll, pitch=pitch, yaw=yaw)


class LocalizationObject(LocalizationSkeleton):
    """Serves the localization of the downward camera ``camera`` (a device name or client)."""

    def __init__(
        self,
        camera: str | Any = "camera_downward",
        camera_file: str | Path = DEFAULT_CAMERA_FILE,
        camera_stub: str = CAMERA_STUB,
        camera_operation: str = "grab",
        config: LocalizerConfig | None = None,
        *,
        on_arrival: bool = True,
        report_every: int = 375,
    ) -> None:
        self._camera = CameraSource(camera, camera_stub, camera_operation, owner=self)
        self._worker = FrameWorker(self, self._camera, self._take_frames) if on_arrival else None
        self._latency = LatencyLog(report_every, "frames")
        self._localizer = Localizer(CameraModel.load(camera_file), config)
        self._frames = 0
        self._valid = 0
        self._state = LocalizationState(
            odometry=Odometry(
                stamp=TimeStamp(time_s=0.0),
                pose=_pose([0] * 6),
                velocity=Velocity(u=0.0, v=0.0, w=0.0, p=0.0, q=0.0, r=0.0),
                valid=False,
            ),
            raw_pose=_pose([0] * 6),
            dots_used=0,
            source=PositionSource.SOURCE_NONE,
            reason="no frame yet",
            reprojection_px=float("nan"),
            frames=0,
            valid_frames=0,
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
            self._invalidate(f"camera {self._camera.name}: {self._camera.last_error}")
            return True
        for grab in grabs:
            self._frames += 1
            estimate = self._localizer.process(grab.image, grab.stamp_s)
            self._valid += estimate.valid
            self._state = self._to_state(estimate)
            self._latency.log(grab.ages_s(self.clock.now()), self.log, self.object_name)
        return bool(grabs)

    def on_stop(self) -> None:
        if self._worker is not None:
            self._worker.stop()
        self._camera.close()

    def _to_state(self, e: LocalizationEstimate) -> LocalizationState:
        u, v, w, p, q, r = (float(x) for x in e.velocity)
        odometry = Odometry(
            stamp=TimeStamp(time_s=e.timestamp_s),
            pose=_pose(e.pose),
            velocity=Velocity(u=u, v=v, w=w, p=p, q=q, r=r),
            valid=e.valid,
        )
        raw = e.raw_pose if all(math.isfinite(float(x)) for x in e.raw_pose) else e.pose
        return LocalizationState(
            odometry=odometry,
            raw_pose=_pose(raw),
            dots_used=e.dots_used,
            source=_SOURCES.get(e.source, PositionSource.SOURCE_NONE),
            reason=e.reason,
            reprojection_px=float(e.reprojection_px),
            frames=self._frames,
            valid_frames=self._valid,
        )

    def _invalidate(self, reason: str) -> None:
        old = self._state
        zero = Velocity(u=0.0, v=0.0, w=0.0, p=0.0, q=0.0, r=0.0)
        odometry = old.odometry.model_copy(update={"valid": False, "velocity": zero})
        self._state = old.model_copy(update={"odometry": odometry, "reason": reason})

    def odometry(self) -> Odometry:
        return self._state.odometry

    def last_state(self) -> LocalizationState:
        return self._state

    def reset(self) -> None:
        self._localizer.reset()

    def state(self) -> LocalizationState:
        return self._state
