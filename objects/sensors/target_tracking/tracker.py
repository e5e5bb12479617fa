"""The target tracker: search window, two-phase segmentation, normalization, velocity (§6.2)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from objects.sensors.target_tracking.filter import VelocityFilter
from objects.sensors.target_tracking.normalization import Normalizer
from objects.sensors.target_tracking.region import Region, grow
from objects.sensors.target_tracking.segmentation import (
    ColourRange,
    hls,
    segment,
    starting_point,
)

__all__ = ["TargetMeasurement", "TargetTracker", "TrackerConfig"]


@dataclass(frozen=True)
class TrackerConfig:
    """Parameters of the tracker (colour ranges in OpenCV HLS units)."""

    restrictive: ColourRange = field(
        default_factory=lambda: ColourRange(hue_half_width=8.0, sat_min=70, light_min=20)
    )
    loose: ColourRange = field(
        default_factory=lambda: ColourRange(hue_half_width=18.0, sat_min=35, light_min=8)
    )
    min_seed_pixels: int = 6  # restrictive pixels needed to accept a starting point
    min_region_pixels: int = 12  # grown region pixels needed to accept a detection
    window_scale: float = 3.0  # search-window half side = window_scale · previous size [px]
    window_min_half_px: int = 24  # smallest search-window half side [px]
    # f_x = +1 / -1 sizes: a 0.2 m sphere at 3 m / 0.5 m through a 57° pinhole, 384 px wide
    # (normalization.size_limits_px); scale both with the image width
    size_min_px: float = 23.6  # target size mapped to f_x = +1 [px]
    size_max_px: float = 144.4  # target size mapped to f_x = -1 [px]
    sg_window: int = 5  # samples in the Savitzky–Golay velocity filter
    period_s: float = 0.08  # sample period of the velocity filter [s]
    # differentiate f_x before it is clipped to -1…1: nearer than the size range (f_x = -1),
    # fv_x still measures the approach instead of being 0
    # (docs/results/target-following-deployed.md §11)
    velocity_unclipped: bool = True
    # a target cut by one side of the image border is measured as the whole disc it is
    # (Region.uncut_circle) instead of by its bounding rectangle (§6.2.1), whose size is too small
    uncut_size: bool = False


@dataclass(frozen=True)
class TargetMeasurement:
    """One frame's result. ``f`` and ``df`` are zeros when the target is not detected."""

    timestamp_s: float
    detected: bool
    f: NDArray[np.float64]  # (f_x, f_y, f_z), each in -1..1
    df: NDArray[np.float64]  # d(f_x, f_y, f_z)/dt [1/s]
    centre_px: tuple[float, float] = (0.0, 0.0)  # bounding-rectangle centre (x, y) [px]
    size_px: float = 0.0  # mean side of the bounding rectangle [px]
    used_window: bool = False  # found inside the search window (else whole image or not found)


class TargetTracker:
    """Detects and tracks the red target in BGR frames of the forward camera.

    Call :meth:`process` once per frame. A frame that is not an ``(H, W, 3)`` uint8 array of the
    configured size yields a not-detected measurement, never an exception.
    """

    def __init__(self, image_width: int, image_height: int, config: TrackerConfig | None = None):
        self.config = config or TrackerConfig()
        self.shape = (image_height, image_width)
        self.normalizer = Normalizer(
            image_width, image_height, self.config.size_min_px, self.config.size_max_px
        )
        self._velocity = VelocityFilter(self.config.sg_window, self.config.period_s)
        self._previous: Region | None = None

    def reset(self) -> None:
        """Forget the previous position and the velocity history."""
        self._previous = None
        self._velocity.reset()

    def _search(self, frame: NDArray[np.uint8], x0: int, y0: int) -> Region | None:
        hls_img = hls(frame)
        seed = starting_point(
            segment(hls_img, self.config.restrictive), self.config.min_seed_pixels
        )
        if seed is None:
            return None
        region = grow(segment(hls_img, self.config.loose), seed)
        if region is None or region.area < self.config.min_region_pixels:
            return None
        return Region(region.x + x0, region.y + y0, region.width, region.height, region.area)

    def _window(self) -> tuple[int, int, int, int] | None:
        if self._previous is None:
            return None
        cx, cy = self._previous.centre
        half = max(
            self.config.window_min_half_px, int(self.config.window_scale * self._previous.size)
        )
        rows, cols = self.shape
        x0, x1 = max(0, int(cx) - half), min(cols, int(cx) + half + 1)
        y0, y1 = max(0, int(cy) - half), min(rows, int(cy) + half + 1)
        if x0 == 0 and y0 == 0 and x1 == cols and y1 == rows:
            return None
        return x0, y0, x1, y1

    def locate(self, frame: NDArray[np.uint8]) -> tuple[Region | None, bool]:
        """Find the target: first in the search window, then in the whole image.

        Returns ``(region in full-image pixels or None, found_in_window)``. A region found in the
        window that touches the window's inner border is searched again in the whole image (the
        target may extend past the window).
        """
        window = self._window()
        if window is not None:
            x0, y0, x1, y1 = window
            region = self._search(frame[y0:y1, x0:x1], x0, y0)
            if region is not None:
                local = Region(region.x - x0, region.y - y0, region.width, region.height, 0)
                inner = (y1 - y0, x1 - x0)
                clipped = local.touches_border(inner) and not region.touches_border(self.shape)
                if not clipped:
                    return region, True
        return self._search(frame, 0, 0), False

    def process(self, frame: object, timestamp_s: float) -> TargetMeasurement:
        """Measure the target in one BGR frame taken at ``timestamp_s`` [s]."""
        zeros = np.zeros(3)
        if not self._frame_ok(frame):
            self.reset()
            return TargetMeasurement(timestamp_s, False, zeros, zeros.copy())
        assert isinstance(frame, np.ndarray)
        region, in_window = self.locate(frame)
        self._previous = region
        if region is None:
            self._velocity.reset()
            return TargetMeasurement(timestamp_s, False, zeros, zeros.copy())
        centre, size = region.centre, region.size
        if self.config.uncut_size:
            centre, size = region.uncut_circle(self.shape)
        f = self.normalizer.normalize(centre, size)
        df = self._velocity.update(timestamp_s, self.velocity_input(f, size))
        return TargetMeasurement(timestamp_s, True, f, df, centre, size, in_window)

    def velocity_input(self, f: NDArray[np.float64], size_px: float) -> NDArray[np.float64]:
        """What the velocity filter differentiates: ``f`` of a target of ``size_px``, or with
        ``velocity_unclipped`` the same with f_x not clipped."""
        if not self.config.velocity_unclipped:
            return f
        return np.array([self.normalizer.f_x_unclipped(size_px), f[1], f[2]])

    def _frame_ok(self, frame: object) -> bool:
        return (
            isinstance(frame, np.ndarray)
            and frame.dtype == np.uint8
            and frame.ndim == 3
            and frame.shape[2] == 3
            and frame.shape[:2] == self.shape
        )
