"""The two vision-computer objects through their generated stubs (in-memory transport)."""

from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np
import pytest

from idl.sensors.localization import LocalizationStub, PositionSource
from idl.sensors.target_tracking import TargetTrackingStub
from o2ca2.errors import ConfigError
from o2ca2.runtime.parameters import validated_parameters
from o2ca2.testing import check_object, memory_system
from objects.sensors.camera_source import decode_frame
from objects.sensors.localization.service import LocalizationObject
from objects.sensors.target_tracking.service import TargetTrackingObject
from simulator.pattern import pattern


class FakeCamera:
    """A camera device double: cycles through pre-rendered frames of a scene, numbered."""

    def __init__(self, render, colour: bool, frames: int = 4) -> None:
        self._frames = [render() for _ in range(frames)]
        self._colour, self.number = colour, 0
        self.fail = False

    def grab(self):
        if self.fail:
            raise RuntimeError("camera broken")
        img = self._frames[self.number % len(self._frames)]
        self.number += 1
        h, w = img.shape[:2]
        return SimpleNamespace(
            number=self.number,
            stamp_s=0.08 * self.number,
            width_px=w,
            height_px=h,
            channels=3 if self._colour else 1,
            data=img.tobytes(),
        )


def wait_for(predicate, timeout_s: float = 3.0) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.02)
    return False


def test_decode_frame_from_bytes_and_bad_sizes() -> None:
    reply = SimpleNamespace(
        number=3, stamp_s=1.5, width_px=4, height_px=2, channels=3, data=bytes(range(24))
    )
    grab = decode_frame(reply)
    assert grab.image.shape == (2, 4, 3) and grab.number == 3 and grab.stamp_s == 1.5
    bad = SimpleNamespace(number=3, stamp_s=1.5, width_px=5, height_px=2, channels=1, data=b"x")
    try:
        decode_frame(bad)
    except ValueError as exc:
        assert "bytes" in str(exc)
    else:
        raise AssertionError("a wrong-size frame must be refused")


def test_localization_object_through_its_stub(floor_renderer, downward_camera) -> None:
    mark = pattern().marks[0]
    eta = np.array([mark.xy_m[0] - 0.1, mark.xy_m[1] + 0.02, 0.5, 0.0, 0.0, 0.1])
    camera = FakeCamera(lambda: floor_renderer.render(eta), colour=False)
    obj = LocalizationObject(camera=camera)
    check_object(obj, step=False)
    with memory_system() as system:
        stub = system.serve_and_connect(obj, "localization", LocalizationStub)
        assert wait_for(lambda: stub.last_state().valid_frames >= 3)
        odo = stub.odometry()
        assert odo.valid
        got = np.array([odo.pose.x, odo.pose.y, odo.pose.z])
        assert np.max(np.abs(got - eta[:3])) < 0.01
        assert odo.stamp.time_s > 0
        state = stub.last_state()
        assert state.source == PositionSource.SOURCE_MARK and state.dots_used >= 6
        camera.fail = True  # the device goes away: invalid, stale time stamp
        assert wait_for(lambda: not stub.odometry().valid)
        assert "camera" in stub.last_state().reason


def test_target_tracking_object_through_its_stub(forward_renderer) -> None:
    eta = np.array([-0.5, 0.0, 0.6, 0.0, 0.0, 0.0])
    target = eta[:3] + np.array([1.4, 0.2, 0.1])
    camera = FakeCamera(lambda: forward_renderer.render(eta, target), colour=True)
    obj = TargetTrackingObject(camera=camera)
    check_object(obj, step=False)
    with memory_system() as system:
        stub = system.serve_and_connect(obj, "target_tracking", TargetTrackingStub)
        assert wait_for(lambda: stub.target().detections >= 3)
        state = stub.target()
        assert state.detected and state.position.f_y > 0 and state.position.f_z > 0
        assert abs(state.velocity.f_y) < 0.2  # static target
        camera.fail = True
        assert wait_for(lambda: not stub.target().detected)


def test_target_tracking_takes_its_tracker_config_from_a_deployment_mapping() -> None:
    """A deployment file gives ``config`` as a mapping of TrackerConfig fields: the host
    constructs the object with a TrackerConfig; an unknown or misspelt field is refused by name."""
    given = validated_parameters(TargetTrackingObject, {"config": {"uncut_size": True}}, "tt")
    obj = TargetTrackingObject(camera=FakeCamera(lambda: None, colour=True, frames=1), **given)
    assert obj._tracker.config.uncut_size and obj._tracker.config.velocity_unclipped
    with pytest.raises(ConfigError, match=r"tt: parameter config\.uncut: unexpected keyword"):
        validated_parameters(TargetTrackingObject, {"config": {"uncut": True}}, "tt")
