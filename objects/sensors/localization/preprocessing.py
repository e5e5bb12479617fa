"""Grey-level correction and binarization of the downward image (thesis §6.3.3, Fig. 6.11a–b).

Illumination–reflectance model: image = illumination × reflectance. The illumination is
estimated as a smooth upper envelope of the image (the white background dominates the floor): a
grey-level dilation larger than a dot at quarter scale, blurred and upsampled. Dividing by it
leaves the reflectance relative to white, 0…255 (white ≈ 255), so that one fixed threshold
binarizes the pattern under vignetting and non-uniform light.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

__all__ = ["BadFrame", "PreprocessConfig", "binarize", "check_frame", "correct_illumination"]


class BadFrame(ValueError):
    """The frame cannot be processed (wrong type, size or dtype, or no contrast)."""


@dataclass(frozen=True)
class PreprocessConfig:
    """Parameters of the correction and binarization."""

    background_kernel_px: int = 61  # dilation side at full scale [px]; > the largest dot
    background_blur_px: int = 31  # blur of the envelope at full scale [px]
    threshold: int = 180  # corrected grey level below which a pixel is "dot" [0..255]
    min_contrast: int = 25  # max − min grey level needed to accept a frame [DN]


def check_frame(frame: object, shape: tuple[int, int], min_contrast: int) -> NDArray[np.uint8]:
    """Return ``frame`` as an (H, W) uint8 array or raise :class:`BadFrame` saying why."""
    if not isinstance(frame, np.ndarray):
        raise BadFrame(f"frame is {type(frame).__name__}, not a numpy array")
    if frame.dtype != np.uint8:
        raise BadFrame(f"frame dtype is {frame.dtype}, expected uint8")
    img = frame[:, :, 0] if frame.ndim == 3 and frame.shape[2] == 1 else frame
    if img.shape != shape:
        raise BadFrame(f"frame shape is {frame.shape}, expected {shape}")
    lo, hi = int(img.min()), int(img.max())
    if hi - lo < min_contrast:
        raise BadFrame(f"frame has no contrast (grey levels {lo}..{hi})")
    return np.ascontiguousarray(img)


def correct_illumination(img: NDArray[np.uint8], config: PreprocessConfig) -> NDArray[np.uint8]:
    """Reflectance image relative to the white background (white ≈ 255), uint8."""
    rows, cols = img.shape
    small = cv2.resize(img, (cols // 4, rows // 4), interpolation=cv2.INTER_AREA)
    k = max(3, config.background_kernel_px // 4) | 1
    envelope = cv2.dilate(small, cv2.getStructuringElement(cv2.MORPH_RECT, (k, k)))
    b = max(3, config.background_blur_px // 4) | 1
    envelope = cv2.blur(envelope, (b, b))
    background = cv2.resize(envelope, (cols, rows), interpolation=cv2.INTER_LINEAR)
    background = np.maximum(background, 1)
    return cv2.divide(img, background, scale=255.0)


def binarize(corrected: NDArray[np.uint8], config: PreprocessConfig) -> NDArray[np.uint8]:
    """Binary image, 255 where the corrected grey level is below the threshold (dot pixels)."""
    _, binary = cv2.threshold(corrected, config.threshold, 255, cv2.THRESH_BINARY_INV)
    return binary
