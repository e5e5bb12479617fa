"""Finding the dots: objects of the binary image with size and aspect-ratio checks (§6.3.3).

The thesis scans the binary image and grows a region from each object pixel; connected-component
labelling does the same in one pass. An object is kept as a dot when its area, its bounding-box
aspect ratio and its fill ratio are those of a (perspective-distorted) disc. An object touching
the image border is kept as a *cut* dot when it is at least ``cut_min_fraction`` of the median
whole dot: its centre is biased, so it only helps to build the neighbourhood network and to
identify the dots (a low camera sees few whole dots), never the pose. Each dot's centre is the
darkness-weighted centroid of its pixels in the corrected image; its grey level (for
classification) is the mean corrected level of a 3×3 patch at the centre.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["DotConfig", "Dots", "find_dots"]


@dataclass(frozen=True)
class DotConfig:
    """Acceptance limits of an object as a dot."""

    min_area_px: int = 20  # [px]
    max_area_px: int = 4000  # [px]
    max_aspect: float = 2.2  # longer / shorter side of the bounding box
    min_fill: float = 0.55  # area / bounding-box area (a disc: π/4 ≈ 0.785)
    max_fill: float = 0.95
    cut_min_fraction: float = 0.35  # smallest cut dot, as a fraction of the median whole dot


@dataclass(frozen=True)
class Dots:
    """The dots of one image, all arrays of length n."""

    centres_px: NDArray[np.float64]  # (n, 2) distorted pixel centres (u, v) [px]
    levels: NDArray[np.float64]  # (n,) corrected grey level at the centre [0..255]
    areas_px: NDArray[np.int32]  # (n,) [px]
    boxes: NDArray[np.int32]  # (n, 4) x, y, width, height [px]
    cut: NDArray[np.bool_]  # (n,) touches the image border: centre biased, not for the pose

    def __len__(self) -> int:
        return len(self.areas_px)


def find_dots(corrected: NDArray[np.uint8], binary: NDArray[np.uint8], config: DotConfig) -> Dots:
    """Label ``binary`` (255 = dot pixel) and return the objects that pass the checks."""
    _, labels, stats, _ = cv2.connectedComponentsWithStatsWithAlgorithm(
        binary, 8, cv2.CV_16U, cv2.CCL_DEFAULT
    )
    rows, cols = binary.shape
    x, y, w, h, area = (stats[1:, k] for k in range(5))
    aspect = np.maximum(w, h) / np.maximum(np.minimum(w, h), 1)
    fill = area / np.maximum(w * h, 1)
    inside = (x > 0) & (y > 0) & (x + w < cols) & (y + h < rows)
    sized = (area >= config.min_area_px) & (area <= config.max_area_px)
    whole = (
        sized
        & inside
        & (aspect <= config.max_aspect)
        & (fill >= config.min_fill)
        & (fill <= config.max_fill)
    )
    cut = sized & ~inside
    if np.any(whole):
        cut &= area >= config.cut_min_fraction * float(np.median(area[whole]))
    else:
        cut[:] = False
    kept = np.nonzero(whole | cut)[0] + 1  # component labels
    if len(kept) == 0:
        empty = np.zeros((0, 2))
        return Dots(
            empty,
            np.zeros(0),
            np.zeros(0, np.int32),
            np.zeros((0, 4), np.int32),
            np.zeros(0, bool),
        )
    darkness = cv2.subtract(255, corrected)
    centres = np.empty((len(kept), 2))
    for n, label in enumerate(kept):
        bx, by, bw, bh = (int(v) for v in stats[label, :4])
        roi = darkness[by : by + bh, bx : bx + bw]
        mask = labels[by : by + bh, bx : bx + bw] == label
        m = cv2.moments(np.where(mask, roi, 0).astype(np.float32))
        centres[n] = bx + m["m10"] / m["m00"], by + m["m01"] / m["m00"]
    blurred = cv2.blur(corrected, (3, 3))
    ci = np.clip(np.rint(centres).astype(np.intp), 0, [cols - 1, rows - 1])
    levels = blurred[ci[:, 1], ci[:, 0]].astype(np.float64)
    boxes = np.column_stack([x, y, w, h])[kept - 1].astype(np.int32)
    return Dots(centres, levels, area[kept - 1].astype(np.int32), boxes, cut[kept - 1])
