"""Localization benchmark (thesis §6.3.4): calibration, static accuracy, moving run, throughput.

Everything runs on frames rendered by the simulator's downward renderer with its default noise;
localization uses the camera file written by the calibration tool (from images at approximately
known poses), never the simulator's true camera.

1. Calibration (§6.3.1): 12 images at poses known to σ 5 mm / 0.3°, LM with pose refinement.
2. Static experiment like the thesis's: 5 locations × 2000 samples (``--quick``: 200), means
   removed, σ per DOF (raw and SG-filtered) and a histogram PNG like Fig. 6.17.
3. Moving run: a smooth teleoperation-like trajectory over the tank (3 min; ``--quick``: 30 s):
   RMS error per DOF against the truth, share of valid frames, velocity RMS error in {R}.
4. Throughput per core at 384×288 (OpenCV on one thread).

Run: ``python benchmarks/localization.py [--quick]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

# this folder holds benchmarks/simulator.py, which would shadow the simulator package
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import argparse  # noqa: E402
import math  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from numpy.typing import NDArray  # noqa: E402

from objects.sensors.localization import Localizer  # noqa: E402
from objects.sensors.localization.calibration import calibrate_frames  # noqa: E402
from simulator.camera_model import (  # noqa: E402
    CameraModel,
    default_downward_camera,
    intrinsics_for_fov,
)
from simulator.frames import rotation_tank_from_robot  # noqa: E402
from simulator.params import CameraRenderParams, TankParams, WaterParams  # noqa: E402
from simulator.render_floor import DownwardRenderer  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"
CAMERA_FILE = ROOT / "objects" / "sensors" / "cameras" / "downward.json"
DOF = ("x [mm]", "y [mm]", "z [mm]", "roll [°]", "pitch [°]", "yaw [°]")
SCALE = np.array([1000, 1000, 1000, 180 / math.pi, 180 / math.pi, 180 / math.pi])
THESIS_STD = np.array([6.0, 6.0, 3.0, 0.2, 0.5, 0.2])
PERIOD_S = 0.08


def renderer(seed: int) -> DownwardRenderer:
    return DownwardRenderer(
        default_downward_camera(),
        CameraRenderParams(),
        WaterParams(),
        TankParams(),
        np.random.default_rng(seed),
    )


def angle_diff(a: NDArray, b: NDArray) -> NDArray:
    d = np.asarray(a, float) - b
    d[..., 3:] = (d[..., 3:] + math.pi) % (2 * math.pi) - math.pi
    return d


def calibrate(rend: DownwardRenderer, rng: np.random.Generator) -> CameraModel:
    truth = default_downward_camera()
    nominal = truth.model_copy(update={"intrinsics": intrinsics_for_fov()})
    poses = np.array(
        [
            [
                *rng.uniform(-1.2, 1.2, 2),
                rng.uniform(0.3, 0.7),
                *np.radians(rng.normal(0, 4, 2)),
                rng.uniform(-math.pi, math.pi),
            ]
            for _ in range(12)
        ]
    )
    frames = [rend.render(p) for p in poses]
    known = poses + rng.normal(0, 1, poses.shape) * [0.005, 0.005, 0.005, *np.radians([0.3] * 3)]
    result = calibrate_frames(frames, known, nominal, refine_poses=True)
    cam = result.camera
    CAMERA_FILE.parent.mkdir(parents=True, exist_ok=True)
    cam.save(CAMERA_FILE)
    t, e = truth.intrinsics, cam.intrinsics
    print("## Calibration (12 images, poses known to 5 mm / 0.3°)\n")
    print(f"RMS reprojection {result.initial_rms_px:.2f} px (nominal) → {result.rms_px:.3f} px\n")
    print("| parameter | true | nominal | calibrated |\n|---|---|---|---|")
    n = nominal.intrinsics
    for name in ("u0_px", "v0_px", "ku_px_per_mm", "kv_px_per_mm", "f_mm", "k1_per_mm2"):
        print(
            f"| {name} | {getattr(t, name):.5g} | {getattr(n, name):.5g} | {getattr(e, name):.5g} |"
        )
    print(f"\nwrote {CAMERA_FILE.relative_to(ROOT)}\n")
    return cam


def static(rend: DownwardRenderer, cam: CameraModel, samples: int, out_dir: Path) -> None:
    # five static locations, each with a global mark somewhere in view (a static robot never
    # sees a new mark, and tracking needs an initial global position)
    mount = cam.mount.translation
    locations = []
    for (mx, my), (dx, dy), z, roll, pitch, yaw in (
        ((0.0, 0.0), (0.03, -0.02), 0.45, 0.0, 0.0, 0.0),
        ((0.6, 0.0), (-0.02, 0.03), 0.50, 0.02, -0.01, 1.2),
        ((-0.6, -0.6), (0.03, 0.02), 0.40, -0.01, 0.02, -2.0),
        ((1.2, 0.6), (-0.02, -0.03), 0.55, 0.01, 0.01, 2.8),
        ((0.0, -1.2), (0.01, 0.03), 0.48, 0.0, -0.02, -0.7),
    ):
        offset = rotation_tank_from_robot(roll, pitch, yaw) @ mount
        locations.append([mx + dx - offset[0], my + dy - offset[1], z, roll, pitch, yaw])
    raw_dev, filt_dev, bias = [], [], []
    valid = 0
    for eta in np.array(locations):
        loc = Localizer(cam)
        raw, filt = [], []
        for k in range(samples):
            est = loc.process(rend.render(eta), k * PERIOD_S)
            if est.valid:
                valid += 1
                raw.append(est.raw_pose)
                if k >= 5:
                    filt.append(est.pose)
        raw_a, filt_a = np.array(raw), np.array(filt)
        bias.append(angle_diff(raw_a.mean(axis=0), eta))
        raw_dev.append(angle_diff(raw_a, raw_a.mean(axis=0)))
        filt_dev.append(angle_diff(filt_a, filt_a.mean(axis=0)))
    raw_all, filt_all = np.vstack(raw_dev) * SCALE, np.vstack(filt_dev) * SCALE
    bias_a = np.array(bias) * SCALE
    print(f"## Static: 5 locations × {samples} samples, means removed\n")
    print(f"valid {valid} of {5 * samples}\n")
    print("| DOF | thesis σ | σ raw | σ SG-filtered | largest \\|bias\\| of a location |")
    print("|---|---|---|---|---|")
    for k, name in enumerate(DOF):
        print(
            f"| {name} | {THESIS_STD[k]:.1f} | {raw_all[:, k].std():.3f} | "
            f"{filt_all[:, k].std():.3f} | {np.abs(bias_a[:, k]).max():.3f} |"
        )
    print()
    histogram(raw_all, filt_all, out_dir)


def histogram(raw: NDArray, filt: NDArray, out_dir: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(11, 6))
    for k, ax in enumerate(axes.ravel()):
        ax.hist(raw[:, k], bins=50, alpha=0.6, label="raw")
        ax.hist(filt[:, k], bins=50, alpha=0.6, label="SG filtered")
        ax.set_title(f"{DOF[k]}  σ={raw[:, k].std():.3f} / {filt[:, k].std():.3f}")
    axes[0, 0].legend()
    fig.suptitle("Static localization error, 5 locations, means removed (cf. thesis Fig. 6.17)")
    fig.tight_layout()
    out = out_dir / "localization_static_histogram.png"
    fig.savefig(out, dpi=90)
    shown = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
    print(f"histogram: {shown}\n")


def trajectory(t: NDArray, speedup: float = 1.0) -> tuple[NDArray, NDArray]:
    """A smooth teleoperation-like run: poses η(t) and velocities ν(t) in {R}.

    It starts over the global mark at the tank centre (localization needs one global position
    to start from), stays within 1.5 m of the centre and, at ``speedup`` 1, moves at up to
    0.27 m/s and turns at up to 0.3 rad/s; ``speedup`` runs the horizontal motion faster.
    """

    def eta_at(t_s: NDArray) -> NDArray:
        tt = speedup * t_s
        x = 1.25 * np.sin(0.11 * tt) + 0.25 * np.sin(0.37 * tt)
        y = 1.05 * np.sin(0.083 * tt) + 0.2 * np.sin(0.29 * tt)
        z = 0.47 + 0.07 * np.sin(0.21 * t_s)
        roll = np.radians(1.5) * np.sin(1.9 * t_s)
        pitch = np.radians(2.5) * np.sin(1.4 * t_s + 0.3)
        yaw = 1.5 * np.sin(0.12 * tt) + 0.4 * np.sin(0.31 * tt)
        return np.column_stack([x, y, z, roll, pitch, yaw])

    eta = eta_at(t)
    h = 1e-3
    deta = angle_diff(eta_at(t + h), eta_at(t - h)) / (2 * h)
    nu = np.empty_like(eta)
    for k in range(len(t)):
        r, p, _ = eta[k, 3:]
        nu[k, :3] = rotation_tank_from_robot(*eta[k, 3:]).T @ deta[k, :3]
        dr, dp, dy = deta[k, 3:]
        nu[k, 3:] = [
            dr - math.sin(p) * dy,
            math.cos(r) * dp + math.sin(r) * math.cos(p) * dy,
            -math.sin(r) * dp + math.cos(r) * math.cos(p) * dy,
        ]
    return eta, nu


def moving(
    rend: DownwardRenderer, cam: CameraModel, duration_s: float, speedup: float = 1.0
) -> list[NDArray]:
    t = np.arange(0.0, duration_s, PERIOD_S)
    eta, nu = trajectory(t, speedup)
    loc = Localizer(cam)
    err, verr, valid, frames, sources = [], [], 0, [], {"mark": 0, "tracking": 0}
    reasons: dict[str, int] = {}
    for k, tk in enumerate(t):
        img = rend.render(eta[k])
        if len(frames) < 200:
            frames.append(img)
        est = loc.process(img, float(tk))
        if est.valid:
            valid += 1
            sources[est.source] = sources.get(est.source, 0) + 1
            err.append(angle_diff(est.raw_pose, eta[k]))
            if k > 10:
                verr.append(est.velocity - nu[k])
        else:
            key = est.reason.split(" (")[0]
            reasons[key] = reasons.get(key, 0) + 1
    e, ve = np.array(err) * SCALE, np.array(verr) * SCALE
    speed = np.linalg.norm(nu[:, :3], axis=1)
    title = "Moving run" if speedup == 1.0 else f"Fast moving run (×{speedup:g})"
    print(f"## {title}: {duration_s:.0f} s at 12.5 Hz, {len(t)} frames")
    print(
        f"(speed up to {speed.max():.2f} m/s, yaw rate up to {np.abs(nu[:, 5]).max():.2f} rad/s)\n"
    )
    print(
        f"valid {valid}/{len(t)} = {100 * valid / len(t):.2f} % "
        f"(mark {sources['mark']}, tracking {sources['tracking']})\n"
    )
    if reasons:
        print("invalid frames: " + ", ".join(f"{n} × {r}" for r, n in reasons.items()) + "\n")
    print("| DOF | RMS error (raw) | largest \\|error\\| | velocity RMS error (SG, {R}) |")
    print("|---|---|---|---|")
    vunits = ("u [mm/s]", "v [mm/s]", "w [mm/s]", "p [°/s]", "q [°/s]", "r [°/s]")
    for k, name in enumerate(DOF):
        print(
            f"| {name} | {np.sqrt(np.mean(e[:, k] ** 2)):.3f} | {np.abs(e[:, k]).max():.3f} | "
            f"{np.sqrt(np.mean(ve[:, k] ** 2)):.2f} {vunits[k]} |"
        )
    print("\nVelocity error includes the SG derivative's (N−1)·dt/2 = 0.16 s lag.\n")
    return frames


def throughput(cam: CameraModel, frames: list[NDArray]) -> None:
    """Frames/s on one core: OpenCV on one thread; CPU time of this process, best of 3 passes."""
    cv2.setNumThreads(1)
    best_cpu = best_wall = math.inf
    for _ in range(3):
        loc = Localizer(cam)
        c0, w0 = time.process_time(), time.perf_counter()
        for k, f in enumerate(frames):
            loc.process(f, k * PERIOD_S)
        best_cpu = min(best_cpu, (time.process_time() - c0) / len(frames))
        best_wall = min(best_wall, (time.perf_counter() - w0) / len(frames))
    print(f"## Throughput (one core, 384×288, {len(frames)} frames of the moving run)\n")
    print("| measure | ms/frame | frames/s | target |\n|---|---|---|---|")
    print(f"| CPU time | {1000 * best_cpu:.2f} | {1 / best_cpu:.0f} | ≥ 100 |")
    print(f"| wall time (shared machine) | {1000 * best_wall:.2f} | {1 / best_wall:.0f} | |\n")


def shadow(rend: DownwardRenderer, cam: CameraModel, phase_s: float) -> None:
    """Shadow mode (§6.3.4): direct sunlight for ``phase_s`` between two normal phases.

    The robot holds station (as the low-level controller stops it on an invalid estimate), away
    from any global mark, so recovery relies on tracking from the last estimate.
    """
    eta = np.array([0.31, -0.22, 0.5, 0.01, -0.01, 0.4])
    n = round(phase_s / PERIOD_S)
    loc = Localizer(cam)
    start = eta.copy()
    start[:2] = [-0.08 * math.cos(0.4), -0.08 * math.sin(0.4)]  # camera over the centre mark
    phases: list[list[tuple[bool, float]]] = [[], [], []]
    k = 0
    for step in range(40):  # glide from the centre mark to the station (0.1 m/s)
        a = min(1.0, step / 39)
        loc.process(rend.render(start + a * (eta - start)), k * PERIOD_S)
        k += 1
    for phase in range(3):
        for _ in range(n):
            img = rend.render(eta, k * PERIOD_S, sunlight=phase == 1)
            est = loc.process(img, k * PERIOD_S)
            err = float(np.max(np.abs(angle_diff(est.raw_pose, eta)[:3]))) if est.valid else 0.0
            phases[phase].append((est.valid, err))
            k += 1
    print(f"## Shadow mode: station keeping, {phase_s:.0f} s normal / sunlight / normal\n")
    print("| phase | valid frames | largest position error of a valid frame [mm] |")
    print("|---|---|---|")
    for name, rows in zip(("before", "sunlight", "after"), phases, strict=True):
        valid = sum(v for v, _ in rows)
        worst = max((e for v, e in rows if v), default=float("nan"))
        print(f"| {name} | {valid}/{len(rows)} | {1000 * worst:.2f} |")
    after = [v for v, _ in phases[2]]
    first = after.index(True) if True in after else None
    print(f"\nrecovered {'after ' + str(first) + ' frame(s)' if first is not None else 'never'}\n")


def main() -> None:
    ap = argparse.ArgumentParser(description="localization benchmark (thesis §6.3.4)")
    ap.add_argument("--quick", action="store_true", help="200 static samples, 30 s moving run")
    args = ap.parse_args()
    rng = np.random.default_rng(2003)
    rend = renderer(7)
    cam = calibrate(rend, rng)
    # --quick keeps docs/results as the full run left it
    out_dir = Path(tempfile.gettempdir()) if args.quick else RESULTS
    static(rend, cam, 200 if args.quick else 2000, out_dir)
    frames = moving(rend, cam, 30.0 if args.quick else 180.0)
    moving(rend, cam, 20.0 if args.quick else 60.0, speedup=2.5)
    shadow(rend, cam, 4.0 if args.quick else 10.0)
    throughput(cam, frames)


if __name__ == "__main__":
    main()
