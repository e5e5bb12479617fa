"""Vision-based localization on the coded floor pattern (thesis §6.3).

Stages, one module each: :mod:`.preprocessing` (grey-level correction, binarization),
:mod:`.dots` (objects with size/aspect checks), :mod:`.classification` (grey/black/unknown),
:mod:`.main_lines`, :mod:`.neighbourhood`, :mod:`.global_marks`, :mod:`.tracking`,
:mod:`.pose` (LM + linear least squares, eq. 6.6–6.16), :mod:`.filtering` (Savitzky–Golay),
:mod:`.validity`; :class:`Localizer` runs them frame by frame. :mod:`.calibration` estimates the
camera intrinsics (§6.3.1).
"""

from objects.sensors.localization.localizer import (
    FrameAnalysis,
    LocalizationEstimate,
    Localizer,
    LocalizerConfig,
)
from objects.sensors.localization.pose import CameraPose, estimate_pose

__all__ = [
    "CameraPose",
    "FrameAnalysis",
    "LocalizationEstimate",
    "Localizer",
    "LocalizerConfig",
    "estimate_pose",
]
