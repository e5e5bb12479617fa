"""Simulator benchmark: render cost of both cameras, physics cost, and the physics' step responses.

Prints three tables:

1. render CPU time per frame (mean and 95th percentile; thread CPU time, OpenCV on one
   thread, so the figure holds on one core and is not inflated by other load) of the
   forward colour camera, the downward B/W camera and the pair, at 384×288 and 640×480,
   in normal lighting and in sunlight-shadow mode, over random poses;
2. physics cost: one 10 ms RK4 step and the real-time factor of the headless loop;
3. open-loop step responses: final surge speed, yaw rate and pitch, 63 % rise time;
4. object mode (in-memory transport, real time): real-time factor, dropped steps, frames
   published per second and the age of a grabbed frame.

Run: ``python benchmarks/simulator.py [--quick]``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

# this file is named like the package it measures: keep its folder off the import path
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from simulator import Simulator, SimulatorParams  # noqa: E402
from simulator.params import CameraRenderParams  # noqa: E402


def random_poses(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        rho, ang = 1.7 * math.sqrt(rng.uniform()), rng.uniform(-math.pi, math.pi)
        out.append(
            np.array(
                [
                    rho * math.cos(ang),
                    rho * math.sin(ang),
                    rng.uniform(0.4, 0.7),
                    rng.normal(0, 0.03),
                    rng.normal(0, 0.05),
                    rng.uniform(-math.pi, math.pi),
                ]
            )
        )
    return out


def time_renders(width: int, height: int, sunlight: bool, n: int) -> dict[str, np.ndarray]:
    params = SimulatorParams(cameras=CameraRenderParams(width_px=width, height_px=height))
    sim = Simulator(params)
    sim.sunlight = sunlight
    sim.set_scenario("circle", radius=1.2, depth=0.6, speed=0.2)
    times: dict[str, list[float]] = {"forward": [], "downward": [], "pair": []}
    for k, eta in enumerate(random_poses(n + 3)):
        sim.set_pose(eta)
        sim.step(8)
        t0 = time.thread_time()
        sim.render_forward()
        t1 = time.thread_time()
        sim.render_downward()
        t2 = time.thread_time()
        if k >= 3:  # warm-up
            times["forward"].append(t1 - t0)
            times["downward"].append(t2 - t1)
            times["pair"].append(t2 - t0)
    return {k: np.array(v) * 1e3 for k, v in times.items()}


STEPS = {
    # name: (set-points [rpm], state index, initial pose, duration [s], unit)
    "surge, full": ({"x1": 1500, "x2": 1500}, 6, (-2.05, 0.0, 0.6, 0, 0, 0), 5.0, "m/s"),
    "surge, half rpm": ({"x1": 750, "x2": 750}, 6, (-2.05, 0.0, 0.6, 0, 0, 0), 8.0, "m/s"),
    "yaw, full": ({"x1": 1500, "x2": -1500}, 11, (0.0, 0.0, 0.6, 0, 0, 0), 6.0, "rad/s"),
    "pitch, full": ({"z1": -1500, "z2": 1500}, 4, (0.0, 0.0, 0.6, 0, 0, 0), 6.0, "rad"),
}


def step_response(kind: str) -> tuple[float, float]:
    """Final value and 63 % rise time of one open-loop step of :data:`STEPS`."""
    sim = Simulator()
    thrusts, index, pose, duration_s, _ = STEPS[kind]
    sim.set_pose(pose)
    sim.set_scenario("static", x=0.0, y=1.5, z=0.6)  # the target off the surge steps' path
    for name, rpm in thrusts.items():
        sim.set_thruster(name, rpm)
    values = []
    for _ in range(round(duration_s / sim.dt_s)):
        sim.step()
        values.append(sim.state[index])
    final = values[-1]
    rise = 0.01 * (1 + next(i for i, v in enumerate(values) if abs(v) >= 0.632 * abs(final)))
    return float(final), rise


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer frames")
    args = parser.parse_args()
    cv2.setNumThreads(1)
    n = 30 if args.quick else 150
    print(f"1. Render CPU time per frame [ms], one core, {n} random poses")
    print(f"{'size':>9} {'lighting':>9} | {'forward':>15} | {'downward':>15} | {'pair':>15}")
    stats = f"{'mean':>7} {'p95':>7}"
    print(f"{'':>9} {'':>9} | {stats} | {stats} | {stats}")
    for w, h in ((384, 288), (640, 480)):
        for sun in (False, True):
            t = time_renders(w, h, sun, n)
            cells = " | ".join(f"{t[k].mean():7.2f} {np.percentile(t[k], 95):7.2f}" for k in t)
            print(f"{f'{w}x{h}':>9} {'sunlight' if sun else 'normal':>9} | {cells}")
    print()
    sim = Simulator()
    for name in ("x1", "x2", "z1"):
        sim.set_thruster(name, 800)
    steps = 500 if args.quick else 3000
    t0 = time.thread_time()
    sim.step(steps)
    dt = (time.thread_time() - t0) / steps
    print("2. Physics (RK4, 10 ms step, thrusters + hull + contacts + target)")
    print(f"   {dt * 1e3:.3f} ms per step -> headless real-time factor {0.01 / dt:.0f}x")
    print()
    print("3. Open-loop step responses from rest (thruster servo τ = 0.1 s included)")
    print(f"{'step':>16} | {'final':>15} | {'63 % rise [s]':>13}")
    for kind, (*_, unit) in STEPS.items():
        final, rise = step_response(kind)
        extra = f" ({math.degrees(final):.1f} deg)" if unit == "rad" else ""
        print(f"{kind:>16} | {final:8.3f} {unit:>6} | {rise:13.2f}{extra}")
    print()
    object_mode(3.0 if args.quick else 10.0)


def object_mode(duration_s: float) -> None:
    """Serve the simulator objects in this process and watch them run in real time."""
    from idl.devices.camera import CameraStub
    from idl.devices.simulation import SimulationStub
    from o2ca2.testing import memory_system
    from simulator.objects import CameraDevice, SimulatorObject

    with memory_system() as h:
        sim = h.serve_and_connect(SimulatorObject(world_name="bench"), "simulator", SimulationStub)
        cams = {
            c: h.serve_and_connect(CameraDevice(c, "bench"), f"camera_{c}", CameraStub)
            for c in ("forward", "downward")
        }
        published: list[float] = []
        handle = h.system().watch(cams["downward"], "frame", lambda f: published.append(f.stamp_s))
        time.sleep(1.0)  # settle
        start, published[:] = sim.status(), []
        ages = []
        t_end = time.monotonic() + duration_s
        while time.monotonic() < t_end:
            frame = cams["forward"].grab()
            ages.append(h.system().clock.now() - frame.stamp_s)
            time.sleep(0.05)
        end = sim.status()
        handle.undeclare()
    print(
        f"4. Object mode, {duration_s:.0f} s real time (simulator + 2 cameras, in-memory transport)"
    )
    print(
        f"   real-time factor {end.real_time_factor:.3f}, dropped physics steps "
        f"{end.lagging_steps - start.lagging_steps}, downward frames published "
        f"{len(published) / duration_s:.2f}/s, grabbed frame age median "
        f"{np.median(ages) * 1e3:.0f} ms, max {np.max(ages) * 1e3:.0f} ms"
    )


if __name__ == "__main__":
    main()
