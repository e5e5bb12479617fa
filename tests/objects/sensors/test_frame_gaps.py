"""A watched camera: one subscription however many threads look for frames; a missed frame is
told apart by where it was lost (camera, transit, feed queue)."""

from __future__ import annotations

import logging
import threading
from typing import Any

import pytest

from objects.sensors.camera_source import CameraSource, FrameGaps

PERIOD_S = 0.08


class _Owner:
    object_name = "localization"
    log = logging.getLogger("test.frame_gaps")


def _line(caplog: pytest.LogCaptureFixture, frames: list[tuple[int, int, int]]) -> str:
    """The log line after ``frames``: (exposure index, frame number, feed's received count)."""
    gaps = FrameGaps(PERIOD_S, every=len(frames))
    with caplog.at_level(logging.INFO, logger="test.frame_gaps"):
        for tick, number, received in frames:
            gaps.add(tick * PERIOD_S, _Owner(), number, received)
    (record,) = caplog.records
    return record.getMessage()


def test_no_frame_missed(caplog: pytest.LogCaptureFixture) -> None:
    line = _line(caplog, [(i, i, i + 1) for i in range(5)])
    assert "0 gaps" in line
    assert "0 unsent by the camera, 0 published and not taken (0 of them arrived" in line


def test_a_frame_the_camera_never_published(caplog: pytest.LogCaptureFixture) -> None:
    # exposure 2 has no frame, and the camera's numbers do not skip
    line = _line(caplog, [(0, 0, 1), (1, 1, 2), (3, 2, 3), (4, 3, 4)])
    assert "1 gaps" in line
    assert "1 unsent by the camera, 0 published and not taken (0 of them arrived" in line


def test_a_frame_lost_on_the_way(caplog: pytest.LogCaptureFixture) -> None:
    # frame 2 was published and never received
    line = _line(caplog, [(0, 0, 1), (1, 1, 2), (3, 3, 3), (4, 4, 4)])
    assert "1 gaps" in line
    assert "0 unsent by the camera, 1 published and not taken (0 of them arrived" in line


def test_a_frame_replaced_in_the_queue(caplog: pytest.LogCaptureFixture) -> None:
    # frame 2 arrived (received counts it) but the object never took it
    line = _line(caplog, [(0, 0, 1), (1, 1, 2), (3, 3, 4), (4, 4, 5)])
    assert "1 gaps" in line
    assert "0 unsent by the camera, 1 published and not taken (1 of them arrived" in line


class _Interface:
    interface = None


class _Servant:
    def __init__(self, system: Any) -> None:
        self.system = system


class _Served:
    def __init__(self, system: Any) -> None:
        self._o2ca2_servant = _Servant(system)
        self.log = logging.getLogger("test.frame_gaps")


def test_the_frame_thread_and_the_step_subscribe_once(slow_system: Any) -> None:
    system = slow_system
    camera = CameraSource("camera_downward", _Interface, owner=_Served(system))
    waiting = threading.Thread(target=camera.wait, args=(0.1,))
    waiting.start()  # the frame worker's first wait ...
    assert camera.frames() == []  # ... and the periodic step's first look, at the same time
    waiting.join()
    assert system.watches == 1
