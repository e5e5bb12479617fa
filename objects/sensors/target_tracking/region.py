"""Region growing from the starting point on the loose segmentation (thesis §6.2.1).

The region expands over 8-connected segmented pixels until none is left; the target is the
bounding rectangle of the region: its centre is the position and the mean of its two sides the size.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["Region", "grow"]


@dataclass(frozen=True)
class Region:
    """A grown region in the coordinates of the image it was grown in [px]."""

    x: int  # left column of the bounding rectangle [px]
    y: int  # top row [px]
    width: int  # [px]
    height: int  # [px]
    area: int  # number of pixels of the region

    @property
    def centre(self) -> tuple[float, float]:
        """Centre of the bounding rectangle ``(x, y)`` [px, pixel centres at integers]."""
        return self.x + (self.width - 1) / 2.0, self.y + (self.height - 1) / 2.0

    @property
    def size(self) -> float:
        """Mean of the two sides of the bounding rectangle [px]."""
        return (self.width + self.height) / 2.0

    def uncut_circle(self, shape: tuple[int, int]) -> tuple[tuple[float, float], float]:
        """Centre ``(x, y)`` and diameter [px] of the disc this region is, when the border of an
        image of ``shape`` (rows, cols) cuts it on one side only; otherwise :attr:`centre` and
        :attr:`size`.

        The side along the cut keeps the disc's extent: its diameter while the disc's centre is
        inside the image (cut side ≥ half the other), else a chord, from which the diameter is
        ``cut + along² / (4 · cut)``. The centre is half a diameter from the uncut edge.
        """
        rows, cols = shape
        left, right = self.x <= 0, self.x + self.width >= cols
        top, bottom = self.y <= 0, self.y + self.height >= rows
        cut_x, cut_y = left != right, top != bottom  # cut on exactly one side of that axis
        one_side = (cut_x and not (top or bottom)) or (cut_y and not (left or right))
        if not one_side:  # whole, or cut on two sides: the bounding rectangle (§6.2.1)
            return self.centre, self.size
        cut, along = (self.width, self.height) if cut_x else (self.height, self.width)
        diameter = float(along) if 2 * cut >= along else cut + along * along / (4.0 * cut)
        cx, cy = self.centre
        radius = (diameter - 1) / 2.0
        if cut_x:
            cx = self.x + self.width - 1 - radius if left else self.x + radius
        else:
            cy = self.y + self.height - 1 - radius if top else self.y + radius
        return (cx, cy), diameter

    def touches_border(self, shape: tuple[int, int]) -> bool:
        """Whether the rectangle touches the border of an image of ``shape`` (rows, cols)."""
        rows, cols = shape
        return (
            self.x <= 0
            or self.y <= 0
            or self.x + self.width >= cols
            or self.y + self.height >= rows
        )


def grow(mask: NDArray[np.uint8], seed: tuple[int, int]) -> Region | None:
    """Grow the 8-connected region of ``mask`` (0/255) that contains ``seed`` ``(x, y)``.

    ``mask`` is not modified. Returns ``None`` if the seed is not a segmented pixel.
    """
    x, y = seed
    if mask[y, x] == 0:
        return None
    work = mask.copy()
    area, _, _, rect = cv2.floodFill(work, None, (x, y), 128, 0, 0, 8)
    rx, ry, rw, rh = rect
    return Region(int(rx), int(ry), int(rw), int(rh), int(area))
