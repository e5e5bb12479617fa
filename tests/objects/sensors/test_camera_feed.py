"""Vision objects given a camera *by name* take its published frames: each frame once, in order.

A camera double publishes a numbered frame every 20 ms; target tracking, stepping every 50 ms
(never in phase with the camera), must process every published frame exactly once; with a
periodic step far longer than the run, each frame is processed as it arrives (its frame thread),
and only at the step when that thread is switched off.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

import o2ca2
from idl.devices.camera import CameraInfo, CameraSkeleton, Frame
from idl.sensors.target_tracking import TargetTrackingStub
from o2ca2.testing import memory_system
from objects.sensors.camera_source import Grab
from objects.sensors.target_tracking.service import TargetTrackingObject

WIDTH, HEIGHT = 384, 288


class PublishingCamera(CameraSkeleton):
    """Publishes a new numbered frame every step; counts the grabs it is asked for."""

    def __init__(self, frames: int) -> None:
        self.total = frames
        self.published = 0
        self.grabs = 0
        self._frame = Frame()
        self._image = np.zeros((HEIGHT, WIDTH, 3), np.uint8).tobytes()

    def step(self, tick: o2ca2.Tick) -> None:
        if self.published >= self.total:
            return
        self._frame = Frame(
            data=self._image,
            width_px=WIDTH,
            height_px=HEIGHT,
            channels=3,
            encoding="bgr8",
            stamp_s=self.clock.now(),
            number=self.published,
        )
        self.published += 1
        self.publish("frame")

    def grab(self) -> Frame:
        self.grabs += 1
        return self._frame

    def info(self) -> CameraInfo:
        return CameraInfo(name="forward", width_px=WIDTH, height_px=HEIGHT, channels=3)

    def frame(self) -> Frame:
        return self._frame


@pytest.mark.timeout(60)
def test_target_tracking_processes_every_published_frame_once() -> None:
    camera = PublishingCamera(frames=40)
    with memory_system() as h:
        onboard = h.system()
        tracking = TargetTrackingObject("camera_forward")
        stub = h.serve_and_connect(tracking, "target_tracking", TargetTrackingStub, period_s=0.05)
        time.sleep(0.2)  # subscribed before the first frame
        onboard.serve(camera, "camera_forward", period_s=0.02)
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and camera.published < camera.total:
            time.sleep(0.05)
        assert camera.published == camera.total
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline and stub.target().frames < camera.total:
            time.sleep(0.05)
        assert stub.target().frames == camera.total  # none skipped, none twice
        assert camera.grabs == 0  # watched, never grabbed


@pytest.mark.timeout(60)
@pytest.mark.parametrize("on_arrival", [True, False])
def test_vision_objects_process_frames_on_arrival(on_arrival: bool) -> None:
    from idl.sensors.localization import LocalizationStub
    from objects.sensors.localization.service import LocalizationObject

    forward, downward = PublishingCamera(frames=5), PublishingCamera(frames=5)
    with memory_system() as h:
        onboard = h.system()
        tracking = h.serve_and_connect(
            TargetTrackingObject("camera_forward", on_arrival=on_arrival),
            "target_tracking", TargetTrackingStub, period_s=30.0,
        )  # fmt: skip
        localization = h.serve_and_connect(
            LocalizationObject("camera_downward", on_arrival=on_arrival),
            "localization", LocalizationStub, period_s=30.0,
        )  # fmt: skip
        time.sleep(0.2)  # both ran their first step (no frame yet) and subscribed
        onboard.serve(forward, "camera_forward", period_s=0.02)
        onboard.serve(downward, "camera_downward", period_s=0.02)
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline and (
            tracking.target().frames < 5 or localization.last_state().frames < 5
        ):
            time.sleep(0.05)
        expected = 5 if on_arrival else 0  # without the frame thread: not before the next step
        assert tracking.target().frames == expected
        assert localization.last_state().frames == expected


def test_grabbed_camera_gives_each_frame_once() -> None:
    """A device that is called repeats its latest frame until the next; new_frames() drops it."""
    from objects.sensors.camera_source import CameraSource

    class Device:
        def __init__(self) -> None:
            self.number = 0

        def grab(self) -> dict:
            return {"data": bytes(4), "width_px": 2, "height_px": 2, "stamp_s": 0.08 * self.number,
                    "number": self.number}  # fmt: skip

    device = Device()
    source = CameraSource(device)
    assert [g.number for g in source.new_frames()] == [0]
    assert source.new_frames() == []  # the same frame again
    device.number = 1
    assert [g.number for g in source.new_frames()] == [1]


def test_grab_ages_are_arrival_and_result_minus_the_stamp() -> None:
    grab = Grab(np.zeros((2, 2), np.uint8), stamp_s=10.0, number=3, received_s=10.015)
    ages = grab.ages_s(10.040)
    assert ages["received"] == pytest.approx(0.015)
    assert ages["result"] == pytest.approx(0.040)
