"""Camera calibration of the downward camera (thesis §6.3.1).

From several pattern images taken at known robot poses, the dots are detected (the same stages as
localization), each one is matched to the pattern dot that the known pose and the nominal camera
project nearest to it, and Levenberg–Marquardt fits the intrinsics of eq. 6.1–6.3 to minimise the
pixel distance between detected centres and the projections of their pattern dots.

Gauge: eq. 6.1–6.3 are unchanged when ``k_u, k_v`` are multiplied by ``s``, ``f`` divided by ``s``
and ``k1`` multiplied by ``s²``; only ``f·k_u``, ``f·k_v`` and ``k1/k_u²`` are observable. So
``k_u`` is held at its nominal (sensor data-sheet) value and ``u0, v0, k_v, f, k1`` are estimated.
With ``refine_poses`` the per-image poses are estimated too (they then need only be approximate).

Command line::

    python -m objects.sensors.localization.calibration DATA.npz --nominal CAM.json --out CAM.json

``DATA.npz`` holds ``frames`` (N, H, W) uint8 and ``poses`` (N, 6) robot poses η in {T}.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import least_squares

from objects.sensors.localization.dots import DotConfig, find_dots
from objects.sensors.localization.preprocessing import (
    BadFrame,
    PreprocessConfig,
    binarize,
    check_frame,
    correct_illumination,
)
from simulator.camera_model import CameraModel, Intrinsics
from simulator.frames import rotation_tank_from_robot
from simulator.pattern import pattern

__all__ = ["CalibrationResult", "Correspondences", "calibrate", "collect_correspondences", "main"]


@dataclass(frozen=True)
class Correspondences:
    """Detected dot centres and their pattern dots in one image at a known robot pose."""

    pose: NDArray[np.float64]  # robot η (6,) in {T}
    pixels: NDArray[np.float64]  # (m, 2) detected centres [px]
    points_t: NDArray[np.float64]  # (m, 3) pattern dot centres in {T} [m]


@dataclass(frozen=True)
class CalibrationResult:
    """The calibrated camera and the fit's statistics."""

    camera: CameraModel
    rms_px: float  # RMS reprojection error after the fit [px]
    initial_rms_px: float  # with the nominal intrinsics [px]
    images: int
    points: int
    poses: NDArray[np.float64]  # (N, 6) poses used (refined when asked)


def collect_correspondences(
    frame: NDArray[np.uint8],
    pose: NDArray[np.float64],
    nominal: CameraModel,
    gate_px: float | None = None,
) -> Correspondences | None:
    """Match the dots of ``frame`` to pattern dots projected with ``pose`` and ``nominal``.

    A detected dot is matched to the nearest projected pattern dot when it is within ``gate_px``
    (default: 0.3 of the local projected grid step) and the match is mutual.
    """
    i = nominal.intrinsics
    cfg = PreprocessConfig()
    try:
        img = check_frame(frame, (i.height_px, i.width_px), cfg.min_contrast)
    except BadFrame:
        return None
    corrected = correct_illumination(img, cfg)
    dots = find_dots(corrected, binarize(corrected, cfg), DotConfig())
    if len(dots) < 3:
        return None
    pat = pattern()
    near = np.linalg.norm(pat.dot_xyz_m[:, :2] - np.asarray(pose[:2]), axis=1) < 1.5
    candidates = pat.dot_xyz_m[near]
    proj, visible = nominal.project_tank_points(candidates, pose)
    proj, candidates = proj[visible], candidates[visible]
    if len(proj) < 3:
        return None
    d = np.linalg.norm(dots.centres_px[:, None, :] - proj[None, :, :], axis=2)
    best = np.argmin(d, axis=1)
    back = np.argmin(d, axis=0)
    if gate_px is None:
        pd = np.linalg.norm(proj[:, None, :] - proj[None, :, :], axis=2)
        np.fill_diagonal(pd, np.inf)
        gate_px = 0.3 * float(np.median(pd.min(axis=1)))
    rows = np.arange(len(dots))
    ok = (d[rows, best] <= gate_px) & (back[best] == rows) & ~dots.cut
    if np.count_nonzero(ok) < 3:
        return None
    return Correspondences(np.asarray(pose, float), dots.centres_px[ok], candidates[best[ok]])


def _intrinsics(base: Intrinsics, p: NDArray) -> Intrinsics:
    names = ("u0_px", "v0_px", "kv_px_per_mm", "f_mm", "k1_per_mm2")
    return base.model_copy(update={k: float(v) for k, v in zip(names, p, strict=True)})


def calibrate(
    data: list[Correspondences], nominal: CameraModel, refine_poses: bool = False
) -> CalibrationResult:
    """Levenberg–Marquardt fit of ``u0, v0, k_v, f, k1`` (``k_u`` fixed, see the module doc)."""
    if len(data) == 0:
        raise ValueError("calibration needs at least one image with matched dots")
    base = nominal.intrinsics
    p0 = np.array([base.u0_px, base.v0_px, base.kv_px_per_mm, base.f_mm, base.k1_per_mm2])
    poses0 = np.array([c.pose for c in data])
    mount_r, mount_t = nominal.mount.rotation, nominal.mount.translation

    def residuals(x: NDArray) -> NDArray:
        intr = _intrinsics(base, x[:5])
        poses = x[5:].reshape(-1, 6) if refine_poses else poses0
        out = []
        for c, eta in zip(data, poses, strict=True):
            r_tr = rotation_tank_from_robot(*eta[3:6])
            r_tc, t_tc = r_tr @ mount_r, eta[:3] + r_tr @ mount_t
            pc = (c.points_t - t_tc) @ r_tc
            u, v = intr.rays_to_pixels(pc[:, 0] / pc[:, 2], pc[:, 1] / pc[:, 2])
            out.append(np.concatenate([u - c.pixels[:, 0], v - c.pixels[:, 1]]))
        return np.concatenate(out)

    x0 = np.concatenate([p0, poses0.ravel()]) if refine_poses else p0
    initial = residuals(x0)
    scale = np.concatenate(
        [[1.0, 1.0, 1.0, 0.1, 1e-3], np.full(6 * len(data) * refine_poses, 0.01)]
    )
    fit = least_squares(residuals, x0, method="lm", x_scale=scale)
    intr = _intrinsics(base, fit.x[:5])
    poses = fit.x[5:].reshape(-1, 6) if refine_poses else poses0
    camera = nominal.model_copy(update={"intrinsics": intr})
    n = len(initial) // 2
    return CalibrationResult(
        camera,
        float(np.sqrt(np.mean(fit.fun**2) * 2)),
        float(np.sqrt(np.mean(initial**2) * 2)),
        len(data),
        n,
        poses,
    )


def calibrate_frames(
    frames: list[NDArray[np.uint8]] | NDArray,
    poses: NDArray[np.float64],
    nominal: CameraModel,
    refine_poses: bool = False,
) -> CalibrationResult:
    """Detect, match and fit in one call."""
    data = [
        c
        for f, p in zip(frames, poses, strict=True)
        if (c := collect_correspondences(f, p, nominal)) is not None
    ]
    return calibrate(data, nominal, refine_poses)


def main(argv: list[str] | None = None) -> int:
    """Command-line entry: calibrate from an ``.npz`` of frames and poses, write the camera file."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data", type=Path, help=".npz with frames (N,H,W) uint8 and poses (N,6)")
    ap.add_argument("--nominal", type=Path, required=True, help="nominal camera JSON file")
    ap.add_argument("--out", type=Path, required=True, help="calibrated camera JSON to write")
    ap.add_argument("--refine-poses", action="store_true", help="also estimate the poses")
    args = ap.parse_args(argv)
    with np.load(args.data) as npz:
        frames, poses = npz["frames"], npz["poses"]
    nominal = CameraModel.load(args.nominal)
    result = calibrate_frames(list(frames), poses, nominal, args.refine_poses)
    result.camera.save(args.out)
    i = result.camera.intrinsics
    print(
        f"{result.images} images, {result.points} dots: RMS {result.initial_rms_px:.3f} px → "
        f"{result.rms_px:.3f} px\nu0 {i.u0_px:.2f} v0 {i.v0_px:.2f} ku {i.ku_px_per_mm:.3f} "
        f"kv {i.kv_px_per_mm:.3f} f {i.f_mm:.4f} k1 {i.k1_per_mm2:.5f}\nwrote {args.out}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
