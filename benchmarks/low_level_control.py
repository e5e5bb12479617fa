"""Low-level control benchmark (thesis §6.4.2, Fig. 6.20): velocity step responses of URIS.

The control law of the low-level controller object (:class:`~objects.controllers.low_level_law.
LowLevelLaw`: four velocity PIDs, superposition, thrust allocation) runs every 0.1 s on the
simulator (:class:`simulator.world.Simulator`, 10 ms RK4 physics, servo-driven thrusters). The
velocity it feeds back is never ground truth:

* ``--feedback vision`` (default): every 80 ms the downward camera frame is rendered and the real
  localization pipeline (:class:`~objects.sensors.localization.localizer.Localizer`: dots, coded
  pattern, pose, causal Savitzky–Golay filter) estimates the body velocity, as on URIS;
* ``--feedback fast``: true pose + Gaussian noise at the thesis σ (X, Y 6 mm, Z 3 mm, roll 0.2°,
  pitch 0.5°, yaw 0.2°), then the same causal SG filter (5 samples): 20× cheaper, for tuning.

Ground truth is used only to evaluate. Experiments (set-point 0 for 1 s, then the step):

1. surge step to 0.3 m/s for 10 s (robot starts at x = -1.3 m facing +x: it ends near +1.6 m,
   clear of the wall; a global mark must be in view at the start for localization);
2. yaw-rate step to 0.3 rad/s at the tank centre;
3. heave: set-point 0 for 60 s (depth drift).

For each: 90 % rise time after the step, overshoot, steady-state error (mean of the last 3 s) and
the issue's targets (rise <= 2 s, overshoot < 10 %, error < 3 %; drift within ±2 cm over 60 s).
A PNG like Fig. 6.20 is written (set-point, estimated and true velocity).

How the gains (``DEFAULT_GAINS`` in low_level_law.py) were found: the set-point feed-forward
K_ff is close to the linearized drag at the nominal speed (surge: 3 + 30·0.3 ≈ 12 N/(m/s); yaw:
0.5 + 1.0·0.3 ≈ 0.8 N·m/(rad/s)), then slightly lowered so that the feed-forward alone never
overshoots; K_p and K_i come from a grid search (``--tune``) with fast feedback over two noise
seeds, picking the fastest pair whose worst overshoot stays below 10 % and whose steady-state
error is below 3 %. K_d is 0: the fed-back velocity is already a differentiated, filtered signal,
and its noise (about 0.02 m/s) would be amplified. Heave uses a larger K_i: with a velocity loop
the integral acts as a depth stiffness (K_i N/m), which bounds the drift caused by the
0.3 N buoyancy excess and by the velocity-noise random walk.

Run: ``python benchmarks/low_level_control.py [--feedback fast] [--tune] [--out PNG]``.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

# benchmarks/simulator.py would shadow the simulator package: keep this folder off the path
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import numpy as np  # noqa: E402

from objects.controllers.allocation import THRUSTERS  # noqa: E402
from objects.controllers.low_level_law import DEFAULT_GAINS, BodyVelocity, LowLevelLaw  # noqa: E402
from objects.controllers.pid import PidGains  # noqa: E402
from simulator.world import Simulator  # noqa: E402

CONTROL_TICKS = 10  # physics steps of 10 ms per control period (0.1 s)
CAMERA_STEPS = 8  # physics steps per camera frame (80 ms)
STEP_AT_S = 1.0
SIGMA = np.array([0.006, 0.006, 0.003, math.radians(0.2), math.radians(0.5), math.radians(0.2)])
SG_DERIVATIVE = np.array([-2.5, -1.25, 0.0, 1.25, 2.5])  # causal, N = 5, dt = 0.08 s [1/s]


@dataclass(frozen=True)
class Run:
    """Time series of one experiment [s, m/s or rad/s, m]."""

    t: np.ndarray
    setpoint: np.ndarray
    estimated: np.ndarray
    true: np.ndarray
    depth: np.ndarray


class FastFeedback:
    """Noisy true pose → causal SG velocity in the body frame (the thesis-σ stand-in)."""

    def __init__(self, seed: int) -> None:
        self._rng = np.random.default_rng(seed)
        self._history: list[np.ndarray] = []

    def __call__(self, sim: Simulator) -> np.ndarray | None:
        eta = np.array(sim.ground_truth().eta) + self._rng.normal(0.0, SIGMA)
        self._history = [*self._history[-4:], eta]
        if len(self._history) < 5:
            return None
        h = np.array(self._history)
        h[:, 3:] = np.unwrap(h[:, 3:], axis=0)
        d = SG_DERIVATIVE @ h
        c, s = math.cos(h[-1, 5]), math.sin(h[-1, 5])
        return np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2], d[3], d[4], d[5]])


class VisionFeedback:
    """Rendered downward frame → the localization object's pipeline."""

    def __init__(self, sim: Simulator) -> None:
        from objects.sensors.localization.localizer import Localizer

        self._localizer = Localizer(sim.downward_camera)

    def __call__(self, sim: Simulator) -> np.ndarray | None:
        frame = sim.render_downward()
        estimate = self._localizer.process(frame.image, sim.time_s)
        return np.asarray(estimate.velocity) if estimate.valid else None


def run(
    dof: str,
    setpoint: float,
    duration_s: float,
    feedback: str,
    gains: Mapping[str, PidGains] | None = None,
    seed: int = 0,
) -> Run:
    """One step-response experiment on a fresh simulator."""
    sim = Simulator()
    start = (-1.3, 0.0, 0.6, 0.0, 0.0, 0.0) if dof == "surge" else (0.0, 0.0, 0.6, 0.0, 0.0, 0.0)
    sim.reset(seed=seed, eta=np.array(start))
    sim.set_scenario("static", x=0.0, y=1.5, z=0.6)  # the target off the surge step's path
    law = LowLevelLaw(gains=gains)
    source = VisionFeedback(sim) if feedback == "vision" else FastFeedback(seed)
    index = {"surge": 0, "heave": 2, "yaw": 5}[dof]
    nu_est: np.ndarray | None = None
    rows = []
    steps = round(duration_s / sim.dt_s)
    for k in range(steps + 1):
        if k % CAMERA_STEPS == 0:
            nu_est = source(sim)
        if k % CONTROL_TICKS == 0:
            t = sim.time_s
            sp = setpoint if t >= STEP_AT_S else 0.0
            law.set_setpoints(
                *{"surge": (sp, 0, 0), "heave": (0, sp, 0), "yaw": (0, 0, sp)}[dof], t
            )
            velocity = (
                BodyVelocity(nu_est[0], nu_est[2], nu_est[4], nu_est[5])
                if nu_est is not None
                else None
            )
            out = law.step(t, velocity, leak=False)
            for name in THRUSTERS:
                sim.set_thruster(name, out.rpm[name])
            truth = sim.ground_truth()
            est = nu_est[index] if nu_est is not None else math.nan
            rows.append((t, sp, est, truth.nu[index], truth.eta[2]))
        sim.step()
    a = np.array(rows)
    return Run(a[:, 0], a[:, 1], a[:, 2], a[:, 3], a[:, 4])


def metrics(r: Run, target: float) -> tuple[float, float, float]:
    """(90 % rise time after the step [s], overshoot [%], steady-state error [%])."""
    after = r.t >= STEP_AT_S
    t, y = r.t[after] - STEP_AT_S, r.true[after]
    reached = np.nonzero(y >= 0.9 * target)[0]
    rise = float(t[reached[0]]) if reached.size else math.inf
    overshoot = max(0.0, (float(y.max()) - target) / target * 100.0)
    tail = r.t >= r.t[-1] - 3.0
    error = (float(np.mean(r.true[tail])) - target) / target * 100.0
    return rise, overshoot, error


def plot(surge: Run, yaw: Run, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for ax, r, label, unit in ((axes[0], surge, "surge", "m/s"), (axes[1], yaw, "yaw", "rad/s")):
        ax.plot(r.t, r.setpoint, "k--", label="set-point")
        ax.plot(r.t, r.estimated, color="tab:orange", alpha=0.8, label="localization estimate")
        ax.plot(r.t, r.true, color="tab:blue", label="true (evaluation only)")
        ax.set_ylabel(f"{label} [{unit}]")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right")
    axes[1].set_xlabel("time [s]")
    fig.suptitle("URIS low-level velocity control (cf. thesis Fig. 6.20)")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def tune(dof: str) -> None:
    """Grid search of K_p, K_i (fast feedback, two seeds): prints every pair's worst metrics."""
    grid = {
        "surge": itertools.product((40.0, 60.0, 80.0), (3.0, 6.0, 10.0), (8.0, 10.0)),
        "yaw": itertools.product((0.4, 0.6, 0.8), (0.3, 0.6), (0.4, 0.55, 0.7)),
    }[dof]
    base = DEFAULT_GAINS[dof]
    print(f"{dof}: kp ki kff | worst rise [s] overshoot [%] |error| [%]")
    for kp, ki, kff in grid:
        gains = dict(DEFAULT_GAINS)
        gains[dof] = PidGains(kp=kp, ki=ki, kff=kff, u_max=base.u_max, i_max=base.i_max)
        ms = [metrics(run(dof, 0.3, 12.0, "fast", gains, seed), 0.3) for seed in (0, 1)]
        worst = (max(m[0] for m in ms), max(m[1] for m in ms), max(abs(m[2]) for m in ms))
        print(f"  {kp:5.2f} {ki:5.2f} {kff:5.2f} | {worst[0]:5.2f} {worst[1]:6.1f} {worst[2]:6.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--feedback", choices=("vision", "fast"), default="vision")
    parser.add_argument("--out", type=Path, default=Path("docs/results/low_level_control.png"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--tune", action="store_true", help="grid-search surge and yaw gains")
    args = parser.parse_args()
    if args.tune:
        tune("surge")
        tune("yaw")
        return
    started = time.perf_counter()
    surge = run("surge", 0.3, 11.0, args.feedback, seed=args.seed)
    yaw = run("yaw", 0.3, 12.0, args.feedback, seed=args.seed)
    heave = run("heave", 0.0, 60.0, args.feedback, seed=args.seed)
    elapsed = time.perf_counter() - started
    print(f"low-level control on the simulator, feedback = {args.feedback}, seed {args.seed}")
    print("| DOF | step | 90 % rise [s] | overshoot [%] | steady-state error [%] | target met |")
    print("|---|---|---|---|---|---|")
    for name, r, unit in (("surge", surge, "m/s"), ("yaw", yaw, "rad/s")):
        rise, over, err = metrics(r, 0.3)
        ok = rise <= 2.0 and over < 10.0 and abs(err) < 3.0
        verdict = "yes" if ok else "NO"
        print(f"| {name} | 0.3 {unit} | {rise:.2f} | {over:.1f} | {err:+.2f} | {verdict} |")
    z0 = heave.depth[0]
    drift = heave.depth - z0
    worst = float(np.max(np.abs(drift)))
    print(
        f"| heave | 0 m/s, 60 s | depth drift max |Δz| = {100 * worst:.1f} cm, range "
        f"{100 * float(np.ptp(heave.depth)):.1f} cm | | | {'yes' if worst <= 0.02 else 'NO'} |"
    )
    g = DEFAULT_GAINS
    print("gains: " + "; ".join(f"{d} kp={g[d].kp} ki={g[d].ki} kff={g[d].kff}" for d in g))
    plot(surge, yaw, args.out)
    print(f"plot: {args.out}   ({elapsed:.1f} s)")


if __name__ == "__main__":
    main()
