"""Frames from a camera device object, as numpy images (vision computer side).

The simulator's camera device (or a real frame grabber) is an o2ca2 object; this adapter reaches it
through a :class:`~objects.controllers.link.Link` (lazy, self-healing), calls its frame operation
and turns the reply into a :class:`Grab`: the image as a ``uint8`` array, its time stamp on the
o2ca2 clock [s] and its frame number. Any object or test double with the same operation works.

The reply is read by field name, so the adapter does not depend on one device IDL: the pixel bytes
from ``data`` (or ``image``/``pixels``), the size from ``width_px``/``height_px`` (or
``width``/``height``), ``channels`` (1 if absent), the time from ``stamp_s`` (or ``stamp.time_s``,
``time_s``) and the number from ``number`` (or ``frame``/``seq``). A reply that already carries a
numpy ``image`` is used as is.

A camera given by *name* is watched instead: the device publishes every new frame on its
``frame`` attribute and :meth:`CameraSource.frames` returns every frame received since the last
call, oldest first (each with the time it arrived), so a vision object processes each frame once
(its Savitzky–Golay filters assume one sample per frame period) whenever it looks, and no step
waits for an image to cross the network; :meth:`CameraSource.wait` blocks until a frame arrives
(:class:`~objects.sensors.frame_worker.FrameWorker`: processing on arrival). A ready client
(stub or test double) is called.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from objects.controllers.link import Feed, Link, LinkDown

__all__ = ["CAMERA_STUB", "CameraSource", "FrameGaps", "Grab", "decode_frame"]

CAMERA_STUB = "idl.devices.camera:CameraStub"
"""Where the simulator's generated camera-device stub is expected (resolved on first use)."""


@dataclass(frozen=True)
class Grab:
    """One frame: image (H, W) or (H, W, 3) uint8, time stamp [s], frame number, and when it
    reached the vision object [s, o2ca2 clock; NaN when not known]."""

    image: NDArray[np.uint8]
    stamp_s: float
    number: int
    received_s: float = math.nan

    def ages_s(self, now_s: float) -> dict[str, float]:
        """How old the frame was when it arrived and is at ``now_s`` (its result) [s]: the
        vision objects' latency line."""
        return {"received": self.received_s - self.stamp_s, "result": now_s - self.stamp_s}


def _field(reply: Any, *names: str, default: Any = None) -> Any:
    for name in names:
        value = getattr(reply, name, None)
        if value is None and isinstance(reply, dict):
            value = reply.get(name)
        if value is not None:
            return value
    return default


def decode_frame(reply: Any) -> Grab:
    """A :class:`Grab` from a camera reply; raises ``ValueError`` when it cannot be read."""
    stamp = _field(reply, "stamp_s", "time_s", "stamp", default=0.0)
    stamp_s = float(_field(stamp, "time_s", default=stamp) if not np.isscalar(stamp) else stamp)
    number = int(_field(reply, "number", "frame", "seq", "frame_number", default=-1))
    image = _field(reply, "image", "data", "pixels")
    if isinstance(image, np.ndarray):
        return Grab(image, stamp_s, number)
    if not isinstance(image, bytes | bytearray | memoryview):
        raise ValueError(f"camera reply has no image bytes ({type(image).__name__})")
    width = int(_field(reply, "width_px", "width", default=0))
    height = int(_field(reply, "height_px", "height", default=0))
    channels = int(_field(reply, "channels", default=1))
    if width * height * channels != len(image):
        raise ValueError(f"camera reply: {len(image)} bytes for {width}×{height}×{channels} pixels")
    arr = np.frombuffer(bytes(image), dtype=np.uint8)
    shape = (height, width) if channels == 1 else (height, width, channels)
    return Grab(arr.reshape(shape), stamp_s, number)


class CameraSource:
    """Frames of the camera device ``camera``: watched when it is a name, else grabbed with
    ``operation``. No frame for ``stale_s`` [s] of wall time counts as a camera failure."""

    def __init__(
        self,
        camera: str | Any,
        stub: str = CAMERA_STUB,
        operation: str = "grab",
        owner: Any = None,
        *,
        keep: int = 4,
        stale_s: float = 0.5,
    ) -> None:
        self._link: Link[Any] = Link(camera, stub, owner=owner)
        self._feed: Feed[Any] = Feed(camera, "frame", stub, owner=owner, keep=keep)
        self._owner = owner
        self._operation = operation
        self._last_key: tuple[int, float] | None = None  # (number, stamp) of the last new frame
        self._gaps = FrameGaps()
        self._stale_s = stale_s
        self._last_frame_at: float | None = None
        self._started_at: float | None = None
        self.last_error = ""

    def new_frames(self) -> list[Grab] | None:
        """:meth:`frames` without any frame already returned (a grabbed device repeats its latest
        frame until the next) or older than the last one returned; each new frame is counted by
        the owner's frame-gap log."""
        grabs = self.frames()
        if grabs is None:
            return None
        fresh: list[Grab] = []
        for grab in grabs:
            key = (grab.number, grab.stamp_s)
            older = self._last_key is not None and grab.stamp_s < self._last_key[1]
            if key != self._last_key and not older:
                self._last_key = key
                self._gaps.add(grab.stamp_s, self._owner, grab.number, self._feed.received)
                fresh.append(grab)
        return fresh

    def frames(self) -> list[Grab] | None:
        """The frames received since the last call, oldest first ([] if none is new yet); None
        when the camera fails (reason in :attr:`last_error`)."""
        if not self._feed.watching:
            grab = self.grab()
            return None if grab is None else [grab]
        now = time.monotonic()
        if self._started_at is None:
            self._started_at = now
        out: list[Grab] = []
        for sample, arrived_s in self._feed.drain_timed():
            try:
                out.append(replace(decode_frame(sample), received_s=arrived_s))
            except ValueError as exc:
                self.last_error = f"{self.name}: {exc}"
        if out:
            self._last_frame_at = now
            self.last_error = ""
            return out
        since = self._last_frame_at if self._last_frame_at is not None else self._started_at
        if now - since > self._stale_s:
            self.last_error = self._feed.last_error or (
                f"{self.name}: no frame for {now - since:.1f} s"
            )
            return None
        return []

    @property
    def watched(self) -> bool:
        """True when the camera is a name: its frames come by subscription (:meth:`wait`)."""
        return self._feed.watching

    def wait(self, timeout_s: float) -> bool:
        """Block until a frame not yet taken has arrived, at most ``timeout_s`` [s, wall]; True
        if one has (a watched camera only: a called one returns False at once)."""
        return self._feed.watching and self._feed.wait(timeout_s)

    def close(self) -> None:
        self._feed.close()

    @property
    def name(self) -> str:
        return self._link.name

    def grab(self) -> Grab | None:
        """The device's latest frame, or ``None`` (reason in :attr:`last_error`)."""
        try:
            grab = decode_frame(self._link.call(self._operation))
        except (LinkDown, ValueError) as exc:
            self.last_error = str(exc)
            return None
        except Exception as exc:  # a faulty device must not stop the periodic thread
            self.last_error = f"{type(exc).__name__}: {exc}"
            return None
        self.last_error = ""
        return grab


class FrameGaps:
    """Counts frames whose stamp follows the previous one by more than ``1.5 × period_s`` (a
    frame the vision object never processed); logs a line every ``every`` frames (how late the
    frames were is the vision object's latency line).

    The line also says where a missed frame was lost: ``unsent`` (the camera published no frame
    for that exposure: the frame numbers are consecutive across the gap) or ``published and not
    taken`` (the camera's frame numbers skip); of the latter, ``arrived`` counts the frames that
    did reach the object but were replaced in the feed's queue before it took them (samples
    received minus frames taken, when the feed's ``received`` count is given): the rest never
    arrived (lost in transit).
    """

    def __init__(self, period_s: float = 0.08, every: int = 375) -> None:
        self._period_s = period_s
        self._every = every
        self._last_s: float | None = None
        self._last_number: int | None = None
        self._last_received: int | None = None
        self._start_received: int | None = None
        self._frames = 0
        self._gaps = 0
        self._unsent = 0
        self._lost = 0
        self._largest_s = 0.0

    def add(
        self, stamp_s: float, owner: Any, number: int = -1, received: int | None = None
    ) -> None:
        if self._last_s is not None:
            step = stamp_s - self._last_s
            self._gaps += step > 1.5 * self._period_s
            self._largest_s = max(self._largest_s, step)
            if self._last_number is not None and number >= 0:
                skipped = number - self._last_number - 1
                if skipped > 0:
                    self._lost += skipped
                elif skipped == 0 and step > 1.5 * self._period_s:
                    self._unsent += round(step / self._period_s) - 1
        self._last_s = stamp_s
        self._last_number = number if number >= 0 else None
        if received is not None and self._start_received is None:
            self._start_received = received - 1  # this frame is the first one counted
        self._last_received = received
        self._frames += 1
        if self._every and self._frames >= self._every:
            log = getattr(owner, "log", None)
            if log is not None:
                log.info(
                    "%s: last %d frames: %d gaps (a frame missed), largest step %.0f ms;"
                    " frames missed: %d unsent by the camera, %d published and not taken"
                    " (%s of them arrived, overwritten in the feed's queue)",
                    getattr(owner, "object_name", "?"),
                    self._frames,
                    self._gaps,
                    1e3 * self._largest_s,
                    self._unsent,
                    self._lost,
                    self._overwritten(),
                )
            self._frames = self._gaps = self._unsent = self._lost = 0
            self._largest_s = 0.0
            self._start_received = self._last_received

    def _overwritten(self) -> str:
        if self._start_received is None or self._last_received is None:
            return "?"
        return str(self._last_received - self._start_received - self._frames)
