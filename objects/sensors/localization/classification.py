"""Dot colour classification: grey, black or unknown (thesis §6.3.3, Fig. 6.11c).

The corrected grey levels of the dots form two clusters (black ≈ 0.1, grey ≈ 0.5 of white). The
two cluster centres are found by a 1-D two-means on the dots of the image itself, which adapts to
the contrast loss of turbid water; a dot is *unknown* when it lies in a band around the midpoint
(``unknown_band`` of the gap each side) or outside the plausible range. If the clusters are not
separated by ``min_gap`` grey levels, the image cannot be classified and every dot is unknown.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simulator.pattern import Colour

__all__ = ["ClassifyConfig", "classify"]


@dataclass(frozen=True)
class ClassifyConfig:
    """Parameters of the classification (grey levels 0..255 of the corrected image)."""

    min_gap: float = 35.0  # smallest black–grey separation [grey levels]
    unknown_band: float = 0.2  # half-width of the unknown band, as a fraction of the gap
    max_grey_level: float = 200.0  # brighter "dots" are unknown [grey levels]
    nominal_split: float = 100.0  # split used to start the two-means [grey levels]


def classify(levels: NDArray[np.float64], config: ClassifyConfig) -> NDArray[np.int8]:
    """:class:`~simulator.pattern.Colour` (GREY, BLACK or UNKNOWN) of each dot level."""
    out = np.full(len(levels), Colour.UNKNOWN, dtype=np.int8)
    if len(levels) == 0:
        return out
    split = config.nominal_split
    black_c = grey_c = split
    for _ in range(10):
        low, high = levels[levels < split], levels[levels >= split]
        if len(low) == 0 or len(high) == 0:
            break
        black_c, grey_c = float(low.mean()), float(high.mean())
        new_split = (black_c + grey_c) / 2.0
        if abs(new_split - split) < 0.5:
            split = new_split
            break
        split = new_split
    gap = grey_c - black_c
    if gap < config.min_gap:
        return out
    band = config.unknown_band * gap
    out[levels < split - band] = Colour.BLACK
    out[(levels > split + band) & (levels <= config.max_grey_level)] = Colour.GREY
    return out
