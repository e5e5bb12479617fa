"""Target-tracking benchmark (thesis §6.2) on frames of the simulator's forward camera.

1. f_x, f_y, f_z against their true values over many random target positions (0.5–3 m, inside the
   field of view). True f_x is the same linear size map applied to the ideal pinhole size of the
   sphere; true f_y, f_z are the true horizontal/vertical angles over the half fields of view
   (28.5°, 21.5°). The measured values are uncorrected image positions, as in the thesis, so the
   errors include lens distortion and the tangent non-linearity on purpose.
2. Detection rate by distance, 0.5–3 m.
3. False detections on frames without the target (target: none).
4. Throughput per core at 384×288 (CPU time, OpenCV on one thread): tracking in the search window
   and whole-image search.

Run: ``python benchmarks/tracking.py [--quick]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

# this folder holds benchmarks/simulator.py, which would shadow the simulator package
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from numpy.typing import NDArray  # noqa: E402

from objects.sensors.target_tracking import TargetTracker  # noqa: E402
from simulator.camera_model import default_forward_camera  # noqa: E402
from simulator.frames import rotation_tank_from_robot  # noqa: E402
from simulator.params import CameraRenderParams, TankParams, TargetParams, WaterParams  # noqa: E402
from simulator.render_forward import ForwardRenderer  # noqa: E402

W, H = 384, 288
HFOV, VFOV = math.radians(57.0), math.radians(43.0)
TARGET = TargetParams()
CAMERA = default_forward_camera()


def renderer(seed: int) -> ForwardRenderer:
    return ForwardRenderer(
        CAMERA,
        CameraRenderParams(),
        WaterParams(),
        TankParams(),
        TARGET,
        np.random.default_rng(seed),
    )


def random_scene(
    rng: np.random.Generator, distance_m: float | None = None
) -> tuple[NDArray, NDArray, float]:
    """A robot pose η, a target centre in {T} in the field of view, and the distance [m]."""
    tank = TankParams()
    while True:
        r = rng.uniform(0, 1.6)
        a = rng.uniform(-math.pi, math.pi)
        eta = np.array(
            [
                r * math.cos(a),
                r * math.sin(a),
                rng.uniform(0.35, 0.8),
                *np.radians(rng.normal(0, 2, 2)),
                rng.uniform(-math.pi, math.pi),
            ]
        )
        d = distance_m if distance_m is not None else rng.uniform(0.5, 3.0)
        h = rng.uniform(-0.8, 0.8) * HFOV / 2
        v = rng.uniform(-0.8, 0.8) * VFOV / 2
        ray_c = np.array([math.tan(h), math.tan(v), 1.0])
        ray_c /= np.linalg.norm(ray_c)
        r_tc, c = CAMERA.pose_in_tank(eta)
        target = c + d * (r_tc @ ray_c)
        inside = math.hypot(target[0], target[1]) < tank.radius_m - 0.15
        if inside and 0.15 < target[2] < tank.depth_m - 0.15:
            return eta, target, d


def true_f(tracker: TargetTracker, eta: NDArray, target: NDArray) -> NDArray:
    r_tc, c = CAMERA.pose_in_tank(eta)
    pc = r_tc.T @ (target - c)
    d = float(np.linalg.norm(pc))
    focal_px = (W / 2) / math.tan(HFOV / 2)
    size = 2 * focal_px * math.tan(math.asin(min(1.0, TARGET.diameter_m / 2 / d)))
    f_y = math.atan2(pc[0], pc[2]) / (HFOV / 2)
    f_z = math.atan2(pc[1], pc[2]) / (VFOV / 2)
    return np.array([tracker.normalizer.f_x(size), f_y, f_z])


def accuracy(rend: ForwardRenderer, rng: np.random.Generator, n: int) -> list[NDArray]:
    tracker = TargetTracker(W, H)
    errors, detected, frames = [], 0, []
    for _ in range(n):
        eta, target, _ = random_scene(rng)
        img = rend.render(eta, target)
        if len(frames) < 150:
            frames.append(img)
        tracker.reset()
        m = tracker.process(img, 0.0)
        if m.detected:
            detected += 1
            errors.append(m.f - true_f(tracker, eta, target))
    e = np.array(errors)
    print(f"## Normalized position: {n} random target positions, 0.5–3 m\n")
    print(f"detected {detected}/{n}\n")
    print("| value | mean error | RMS error | largest \\|error\\| |\n|---|---|---|---|")
    for k, name in enumerate(("f_x", "f_y", "f_z")):
        print(
            f"| {name} | {e[:, k].mean():+.4f} | {np.sqrt(np.mean(e[:, k] ** 2)):.4f} | "
            f"{np.abs(e[:, k]).max():.4f} |"
        )
    print("\n(f_y, f_z errors are the uncorrected lens distortion and tangent non-linearity.)\n")
    return frames


def detection_by_distance(rend: ForwardRenderer, rng: np.random.Generator, n: int) -> None:
    print(f"## Detection rate by distance ({n} frames per distance)\n")
    print("| distance [m] | detected | size error RMS [px] |\n|---|---|---|")
    tracker = TargetTracker(W, H)
    for d in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0):
        hits, size_err = 0, []
        for _ in range(n):
            eta, target, _ = random_scene(rng, d)
            tracker.reset()
            m = tracker.process(rend.render(eta, target), 0.0)
            if m.detected:
                hits += 1
                focal_px = (W / 2) / math.tan(HFOV / 2)
                true_size = 2 * focal_px * math.tan(math.asin(TARGET.diameter_m / 2 / d))
                size_err.append(m.size_px - true_size)
        rms = np.sqrt(np.mean(np.square(size_err))) if size_err else float("nan")
        print(f"| {d:.1f} | {100 * hits / n:.1f} % | {rms:.1f} |")
    print()


def false_detections(rend: ForwardRenderer, rng: np.random.Generator, n: int) -> None:
    tracker = TargetTracker(W, H)
    false = 0
    for k in range(n):
        eta, _, _ = random_scene(rng)
        m = tracker.process(rend.render(eta, None), 0.08 * k)  # sequence: window + fallback
        false += m.detected
    print(f"## False detections without the target: {false}/{n} frames (target: 0)\n")


def moving_velocity(rend: ForwardRenderer, n: int) -> list[NDArray]:
    """Target crossing the view: df_y/dt against the true rate (SG lag included)."""
    tracker = TargetTracker(W, H)
    eta = np.array([-0.8, -0.6, 0.6, 0.0, 0.0, 0.5])
    r_tr = rotation_tank_from_robot(*eta[3:])
    frames, meas, truth = [], [], []
    for k in range(n):
        t = 0.08 * k
        lateral = 0.5 * math.sin(0.6 * t)
        target = eta[:3] + r_tr @ np.array([1.6, lateral, 0.05 * math.sin(0.9 * t)])
        img = rend.render(eta, target)
        frames.append(img)
        m = tracker.process(img, t)
        if m.detected and k > 5:
            meas.append(m.df[1])
            f_now = true_f(tracker, eta, target)[1]
            target2 = eta[:3] + r_tr @ np.array(
                [1.6, 0.5 * math.sin(0.6 * (t + 1e-3)), 0.05 * math.sin(0.9 * (t + 1e-3))]
            )
            truth.append((true_f(tracker, eta, target2)[1] - f_now) / 1e-3)
    err = np.array(meas) - np.array(truth)
    print(f"## Velocity: target swinging across the view, {n} frames\n")
    print(
        f"df_y/dt RMS error {np.sqrt(np.mean(err**2)):.3f} 1/s "
        f"(true rate up to {np.abs(truth).max():.3f} 1/s; SG lag 0.16 s included)\n"
    )
    return frames


def throughput(sequence: list[NDArray], single: list[NDArray]) -> None:
    cv2.setNumThreads(1)

    def best(frames: list[NDArray], reset: bool) -> float:
        out = math.inf
        for _ in range(3):
            tracker = TargetTracker(W, H)
            c0 = time.process_time()
            for k, f in enumerate(frames):
                if reset:
                    tracker.reset()
                tracker.process(f, 0.08 * k)
            out = min(out, (time.process_time() - c0) / len(frames))
        return out

    win, full = best(sequence, False), best(single, True)
    print("## Throughput (one core, CPU time, 384×288)\n")
    print("| mode | ms/frame | frames/s | target |\n|---|---|---|---|")
    print(f"| tracking (search window) | {1000 * win:.2f} | {1 / win:.0f} | ≥ 200 |")
    print(f"| whole-image search | {1000 * full:.2f} | {1 / full:.0f} | ≥ 200 |\n")


def main() -> None:
    ap = argparse.ArgumentParser(description="target-tracking benchmark (thesis §6.2)")
    ap.add_argument("--quick", action="store_true", help="fewer frames")
    args = ap.parse_args()
    rng = np.random.default_rng(62)
    rend = renderer(11)
    single = accuracy(rend, rng, 200 if args.quick else 2000)
    detection_by_distance(rend, rng, 30 if args.quick else 300)
    false_detections(rend, rng, 100 if args.quick else 1000)
    sequence = moving_velocity(rend, 150 if args.quick else 500)
    throughput(sequence, single)


if __name__ == "__main__":
    main()
