"""Target tracking of the forward colour camera (thesis §6.2).

Two-phase HSL segmentation (:mod:`.segmentation`), region growing (:mod:`.region`), normalized
position f_x f_y f_z (:mod:`.normalization`) and Savitzky–Golay velocity (:mod:`.filter`), put
together with the search window in :class:`TargetTracker`.
"""

from objects.sensors.target_tracking.filter import VelocityFilter
from objects.sensors.target_tracking.normalization import Normalizer, size_limits_px
from objects.sensors.target_tracking.region import Region, grow
from objects.sensors.target_tracking.segmentation import ColourRange, hls, segment, starting_point
from objects.sensors.target_tracking.tracker import TargetMeasurement, TargetTracker, TrackerConfig

__all__ = [
    "ColourRange",
    "Normalizer",
    "Region",
    "TargetMeasurement",
    "TargetTracker",
    "TrackerConfig",
    "VelocityFilter",
    "grow",
    "hls",
    "segment",
    "size_limits_px",
    "starting_point",
]
