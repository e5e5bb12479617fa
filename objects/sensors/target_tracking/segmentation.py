"""Two-phase HSL colour segmentation of the target (thesis §6.2.1).

Phase one applies a *restrictive* hue/saturation range, so that only the most saturated part of the
target survives, and takes the maxima of the horizontal and vertical histograms of those pixels as
the *starting point*. Phase two applies a *looser* range (see :mod:`.region`), from which the region
growing recovers the parts of the target that shadows made less saturated.

Colour conventions are OpenCV's 8-bit HLS: hue 0…180 (red ≈ 0, wraps), lightness and saturation
0…255.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["ColourRange", "hls", "segment", "starting_point"]


@dataclass(frozen=True)
class ColourRange:
    """A hue/saturation/lightness box; hue is circular (OpenCV units 0…180)."""

    hue_centre: float = 0.0  # [OpenCV hue units, 0..180]
    hue_half_width: float = 10.0  # [hue units]
    sat_min: int = 100  # [0..255]
    light_min: int = 15  # [0..255] darker pixels have meaningless hue
    light_max: int = 250  # [0..255] saturated highlights

    def __post_init__(self) -> None:
        if not 0.0 <= self.hue_half_width <= 90.0:
            raise ValueError(f"hue_half_width must be in [0, 90], got {self.hue_half_width}")


def hls(bgr: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """The HLS image (H, L, S channels, OpenCV 8-bit units) of a BGR frame."""
    return cv2.cvtColor(bgr, cv2.COLOR_BGR2HLS)


def _hue_lut(rng: ColourRange) -> NDArray[np.uint8]:
    hues = np.arange(256, dtype=np.float64)
    diff = np.abs(((hues - rng.hue_centre + 90.0) % 180.0) - 90.0)
    return np.where((diff <= rng.hue_half_width) & (hues < 180), 255, 0).astype(np.uint8)


def segment(hls_img: NDArray[np.uint8], rng: ColourRange) -> NDArray[np.uint8]:
    """Binary mask (0/255, uint8) of the pixels inside ``rng``."""
    hue_ok = cv2.LUT(hls_img[:, :, 0], _hue_lut(rng))
    sl_ok = cv2.inRange(hls_img, (0, rng.light_min, rng.sat_min), (255, rng.light_max, 255))  # type: ignore[call-overload]
    return cv2.bitwise_and(hue_ok, sl_ok)


def starting_point(mask: NDArray[np.uint8], min_pixels: int) -> tuple[int, int] | None:
    """``(x, y)`` [px] of the maxima of the column and row histograms of ``mask``.

    Returns ``None`` when fewer than ``min_pixels`` pixels are segmented (noise or no target). If
    the histogram maxima fall on an unsegmented pixel (a non-convex blob), the nearest segmented
    pixel is returned instead, so the point always belongs to the segmentation.
    """
    binary = mask > 0
    count = int(np.count_nonzero(binary))
    if count < min_pixels:
        return None
    cols = binary.sum(axis=0)
    rows = binary.sum(axis=1)
    x, y = int(np.argmax(cols)), int(np.argmax(rows))
    if binary[y, x]:
        return x, y
    ys, xs = np.nonzero(binary)
    k = int(np.argmin((xs - x) ** 2 + (ys - y) ** 2))
    return int(xs[k]), int(ys[k])
