"""Objects of the multi-host test: a camera on onboard, a viewer of its frames on vision.

``Camera`` publishes a ``frame`` (sequence number, UNIX time stamp, ``width*height*3`` bytes of
pixels) every period (0.08 s: the 12.5 Hz of the URIS cameras). ``Viewer`` watches those frames
and answers the rate it receives them at; ``camera_frames`` calls the camera across hosts.
Interfaces are written in the generated shape with :mod:`o2ca2.testing.spec`.
"""

from __future__ import annotations

import abc
import collections
import time
from typing import Any, ClassVar

from pydantic import BaseModel

from o2ca2.interface import InterfaceSpec, Skeleton, Stub, Tick
from o2ca2.testing.spec import attribute, interface, op

__all__ = ["Camera", "CameraStub", "Frame", "Viewer", "ViewerStub"]


class Frame(BaseModel):
    """One camera frame."""

    seq: int
    stamp: float  # UNIX time [s] at capture
    pixels: bytes


CAMERA = interface(
    "nettest::Camera",
    [*attribute("frame", Frame), op("frames", (), int)],
    period_s=0.08,
    published=("frame",),
)
VIEWER = interface(
    "nettest::Viewer",
    [
        op("rate", (("window_s", "in", float),), float),
        op("received", (), int),
        op("camera_frames", (), int),
    ],
)


class CameraSkeleton(Skeleton):
    interface: ClassVar[InterfaceSpec] = CAMERA

    @abc.abstractmethod
    def frame(self) -> Frame: ...

    @abc.abstractmethod
    def frames(self) -> int: ...

    @abc.abstractmethod
    def step(self, tick: Tick) -> None: ...


class CameraStub(Stub):
    interface: ClassVar[InterfaceSpec] = CAMERA

    def frames(self, *, timeout: float | None = None) -> int:
        return self._invoke("frames", timeout)


class ViewerSkeleton(Skeleton):
    interface: ClassVar[InterfaceSpec] = VIEWER

    @abc.abstractmethod
    def rate(self, window_s: float) -> float: ...

    @abc.abstractmethod
    def received(self) -> int: ...

    @abc.abstractmethod
    def camera_frames(self) -> int: ...


class ViewerStub(Stub):
    interface: ClassVar[InterfaceSpec] = VIEWER

    def rate(self, window_s: float, *, timeout: float | None = None) -> float:
        return self._invoke("rate", timeout, window_s=window_s)

    def received(self, *, timeout: float | None = None) -> int:
        return self._invoke("received", timeout)

    def camera_frames(self, *, timeout: float | None = None) -> int:
        return self._invoke("camera_frames", timeout)


class Camera(CameraSkeleton):
    """Publishes a frame of ``width`` x ``height`` RGB pixels every period."""

    def __init__(self, width: int = 320, height: int = 240) -> None:
        self._pixels = bytes(width * height * 3)
        self._frame = Frame(seq=0, stamp=time.time(), pixels=b"")
        self._seq = 0

    def step(self, tick: Tick) -> None:
        self._seq += 1
        self._frame = Frame(seq=self._seq, stamp=time.time(), pixels=self._pixels)

    def frame(self) -> Frame:
        return self._frame

    def frames(self) -> int:
        return self._seq


class Viewer(ViewerSkeleton):
    """Counts the frames of ``camera`` it receives (a watch on its ``frame`` attribute)."""

    def __init__(self, camera: str = "camera") -> None:
        self._camera = camera
        self._arrivals: collections.deque[float] = collections.deque(maxlen=1000)
        self._received = 0
        self._watch: Any = None
        self._stub: CameraStub | None = None

    def on_start(self) -> None:
        system = self._o2ca2_servant.system
        self._watch = system.watch(self._camera, "frame", self._on_frame, CAMERA)

    def on_stop(self) -> None:
        if self._watch is not None:
            self._watch.undeclare()

    def _on_frame(self, frame: Frame) -> None:
        self._arrivals.append(time.monotonic())  # deque.append is atomic: no lock needed
        self._received += 1

    def rate(self, window_s: float) -> float:
        since = time.monotonic() - window_s
        return sum(1 for t in list(self._arrivals) if t >= since) / window_s

    def received(self) -> int:
        return self._received

    def camera_frames(self) -> int:
        if self._stub is None:
            self._stub = self._o2ca2_servant.system.connect(self._camera, CameraStub, 2.0)
        return self._stub.frames(timeout=1.0)
