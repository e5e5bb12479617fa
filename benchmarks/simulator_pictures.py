"""Pictures of the simulator for docs/simulator/: one frame of each camera, the floor pattern,
and the open-loop surge and yaw step responses.

Writes ``forward.png`` (colour camera, the red sphere ahead as in thesis Fig. 6.3),
``downward.png`` and ``downward_sunlight.png`` (the coded pattern, Fig. 6.11a; and the
direct-sunlight failure case), ``pattern.png`` (the whole floor, Fig. 6.9) and
``step_responses.png`` (open loop, full and half thrust).

Run: ``python benchmarks/simulator_pictures.py [--out docs/simulator]``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import cv2  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from simulator import Simulator  # noqa: E402
from simulator.pattern import pattern  # noqa: E402
from simulator.render_floor import floor_texture  # noqa: E402


def camera_frames(out: Path) -> None:
    sim = Simulator()
    sim.set_pose((-0.6, 0.25, 0.55, 0.0, 0.02, -0.12))
    sim.set_scenario("static", x=0.75, y=0.05, z=0.6)
    cv2.imwrite(str(out / "forward.png"), sim.render_forward().image)
    sim.set_pose((0.55, 0.62, 0.45, 0.02, -0.03, 0.35))  # a global mark in view
    cv2.imwrite(str(out / "downward.png"), sim.render_downward().image)
    sim.sunlight = True
    sim.run_for(0.4)
    cv2.imwrite(str(out / "downward_sunlight.png"), sim.render_downward().image)


def floor_picture(out: Path) -> None:
    tex = floor_texture()
    small = cv2.resize(tex, (900, 900), interpolation=cv2.INTER_AREA)
    img = cv2.cvtColor(small, cv2.COLOR_GRAY2BGR)
    scale = 900 / tex.shape[0]
    for mark in pattern().marks:  # ring each global mark's missing dot
        col = (mark.xy_m[0] + 2.25) * 1000 * scale
        row = (mark.xy_m[1] + 2.25) * 1000 * scale
        cv2.circle(img, (round(col), round(row)), 14, (40, 40, 220), 1, cv2.LINE_AA)
        cv2.putText(
            img, str(mark.code), (round(col) + 12, round(row) - 10),
            cv2.FONT_HERSHEY_SIMPLEX, 0.35, (40, 40, 220), 1, cv2.LINE_AA,
        )  # fmt: skip
    cv2.putText(img, "+x_T ->", (800, 890), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
    cv2.putText(img, "+y_T (down)", (8, 890), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (0, 0, 0), 1)
    cv2.imwrite(str(out / "pattern.png"), img)


def step_plot(out: Path) -> None:
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    runs = {
        "surge": [("full: X1 = X2 = 1500 rpm", 1500, 1500), ("half: 750 rpm", 750, 750)],
        "yaw": [("full: X1 = +1500, X2 = −1500 rpm", 1500, -1500), ("half: ±750 rpm", 750, -750)],
    }
    for col, (dof, cases) in enumerate(runs.items()):
        for label, x1, x2 in cases:
            sim = Simulator()
            sim.set_pose((-2.05, 0.0, 0.6, 0, 0, 0) if dof == "surge" else (0, 0, 0.6, 0, 0, 0))
            t, vel, thrust = [], [], []
            for k in range(500):
                if k == 50:
                    sim.set_thruster("x1", x1)
                    sim.set_thruster("x2", x2)
                sim.step()
                g = sim.ground_truth()
                t.append(g.time_s)
                vel.append(g.nu[0] if dof == "surge" else g.nu[5])
                thrust.append(g.thrust_n[0])
            axes[0, col].plot(t, vel, label=label)
            axes[1, col].plot(t, thrust, label=label)
        axes[0, col].set_ylabel("surge u [m/s]" if dof == "surge" else "yaw rate r [rad/s]")
        axes[0, col].set_title(f"open-loop {dof} step at t = 0.5 s")
        axes[1, col].set_ylabel("thrust X1 [N]")
        axes[1, col].set_xlabel("time [s]")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "step_responses.png", dpi=110)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("docs/simulator"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    camera_frames(args.out)
    floor_picture(args.out)
    step_plot(args.out)
    print(f"wrote {sorted(p.name for p in args.out.glob('*.png'))} to {args.out}")


if __name__ == "__main__":
    main()
