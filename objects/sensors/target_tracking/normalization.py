"""Normalized target position f_x, f_y, f_z (thesis §6.2.2, Fig. 6.5).

The camera frame has the orientation of the URIS frame (x forward, y starboard, z down) and sits at
the focal point. f_x is linear in the target *size*: ``-1`` at the maximum size (closest) and ``+1``
at the minimum size (farthest), clipped; it is therefore non-linear in the distance. f_y and f_z
are the horizontal and vertical angles from the image centre, normalized to −1…1 at the image
borders: positive when the target is to starboard (right) and below (down). As in the thesis, no
calibration correction is applied: distortion and the tangent non-linearity are left in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Normalizer", "size_limits_px"]


@dataclass(frozen=True)
class Normalizer:
    """Maps a target's image centre and size to ``(f_x, f_y, f_z)``."""

    image_width: int  # [px]
    image_height: int  # [px]
    size_min_px: float  # target size at the largest tracked distance [px] → f_x = +1
    size_max_px: float  # target size at the smallest tracked distance [px] → f_x = -1

    def __post_init__(self) -> None:
        if not 0 < self.size_min_px < self.size_max_px:
            raise ValueError(
                f"need 0 < size_min_px < size_max_px, got {self.size_min_px}, {self.size_max_px}"
            )

    def f_x(self, size_px: float) -> float:
        """Normalized X coordinate from the target size [px], clipped to -1…1."""
        return float(np.clip(self.f_x_unclipped(size_px), -1.0, 1.0))

    def f_x_unclipped(self, size_px: float) -> float:
        """The same linear map, not clipped: below -1 nearer than the tracked size range."""
        span = self.size_max_px - self.size_min_px
        return 1.0 - 2.0 * (size_px - self.size_min_px) / span

    def f_yz(self, centre_px: tuple[float, float]) -> tuple[float, float]:
        """Normalized horizontal and vertical angles from the target centre ``(x, y)`` [px]."""
        cx = (self.image_width - 1) / 2.0
        cy = (self.image_height - 1) / 2.0
        f_y = (centre_px[0] - cx) / (self.image_width / 2.0)
        f_z = (centre_px[1] - cy) / (self.image_height / 2.0)
        return float(np.clip(f_y, -1.0, 1.0)), float(np.clip(f_z, -1.0, 1.0))

    def normalize(self, centre_px: tuple[float, float], size_px: float) -> NDArray[np.float64]:
        """``[f_x, f_y, f_z]`` of a target of ``size_px`` centred at ``centre_px``."""
        f_y, f_z = self.f_yz(centre_px)
        return np.array([self.f_x(size_px), f_y, f_z])


def size_limits_px(
    target_diameter_m: float,
    distance_min_m: float,
    distance_max_m: float,
    image_width: int,
    horizontal_fov_deg: float,
) -> tuple[float, float]:
    """Nominal ``(size_min_px, size_max_px)`` of a sphere seen at the two distances (pinhole).

    A set-up helper, not calibration: the thesis fixes these two sizes by hand.
    """
    focal_px = (image_width / 2.0) / math.tan(math.radians(horizontal_fov_deg) / 2.0)

    def size_at(distance_m: float) -> float:
        half_angle = math.asin(min(1.0, (target_diameter_m / 2.0) / distance_m))
        return 2.0 * focal_px * math.tan(half_angle)

    return size_at(distance_max_m), size_at(distance_min_m)
