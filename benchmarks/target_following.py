"""Target-following benchmark (thesis §7.1.2–7.1.3): learning, tests, task, coordination, load.

Two modes:

* ``--mode fast`` (default): the in-process closed loop (:mod:`objects.supervision.closed_loop`:
  simulator library, target projected through the true camera with the tracker's σ and the real
  SG velocity filter, thesis-σ pose, the real low-level law, behaviour layer and SONQL objects),
  as fast as the CPU allows. Experiments, per seed: yaw DOF learning (X action 0) and X DOF
  learning (yaw action 0), each from the thesis's start and each followed by a greedy test
  and the teleoperation test (drive away, release, count iterations until r = 1 again); then,
  with the learners of the seed whose worse greedy test was best: convergence curves (Fig.
  7.10), policy and V(s) maps (Fig. 7.5–7.9), the target on a circle (Fig. 7.11–7.12) and
  the target pushed towards the robot until wall avoidance stops it (Fig. 7.13).
  ``--task-every-seed``: the task with every seed's own learners (from the learning's start:
  the far end; the circle, from the learnt distance as deployed; the push), one table row
  per seed (as the deployed ``--plan main`` series does); the plots are then the task seed's.
  Wall contacts are counted over every run. Each seed's row also has its learnt X surge at
  the two ends of f_x: at the far end as the operator releases the robot (``FAR_END_STATE``:
  f_x = 0.7 at rest; > 0 comes back), where the X returns fail, with the returns counted on
  each side of 0, and at the near end (``NEAR_END_STATE``: f_x = −1, the target approaching;
  < 0 backs off), the corner the push's contacts come from — a quick judge of learning
  variants there (``--sonql``, ``--x-iterations 383 --latency deployed`` as deployed).
* ``--mode deployed``: the whole system as deployed (``o2ca2 launch deployments/uris.yaml
  --headless``: every object, three simulated hosts, Zenoh, the headless scenario of
  :mod:`objects.supervision.scenario`), at ``--time-scale`` (a copy of the deployment file with
  that ``system.time_scale``); it measures the CPU use of the whole process tree from /proc and
  the hypervisor's steal, counts the periodic threads' overruns in the logs, reads the far-end
  surge of the X learner saved as its teleoperation test released the robot and the near-end
  surge of the one saved before the task and of the push's, and copies the scenario's report.
  With
  ``--plan dof_tests`` the scenario is the thesis's learning experiments instead (X alone, then
  yaw alone, each with its greedy and teleoperation tests; ``objects.supervision.deployed.
  DOF_TESTS``), once per seed ``--first-seed``.. (``--seeds``, default 10), one launch after
  another, with a table per seed; ``--plan main --seeds N`` runs the main job's scenario so,
  with a second table for the task after learning (circle and push).

Fast mode ``--learnt DIR`` (repeatable): no learning; the task (the circle from the learnt
distance, the push) with the learners saved in each folder (``learnt_x.npz``, ``learnt_yaw.npz``:
a deployed run's ``report/``, :mod:`objects.supervision.scenario`), on ``--seeds`` circle seeds
(default 4), one table row per folder and seed: is it what the learners learnt, or how the
deployed system executed it (docs/results/target-following-deployed.md §17)? Each circle row
has the hull's outward slip and the radius about the tank axis a follower settles at for it
(:mod:`objects.supervision.pursuit`) beside the radius it reached at the end (the last fifth);
``--circle-s`` sets the circle's length (default 150 s).

Fast mode ``--latency deployed``: the fast loop with the deployed system's measurement ages and
set-point wait (:data:`~objects.supervision.closed_loop.DEPLOYED_LATENCY`); ``--latency JSON``:
any of its fields. ``--sonql JSON``: :class:`SonqlBehaviour` keyword overrides.

``--quick``: one seed, short phases, into a temporary directory (the test suite runs it).
Results: ``docs/results/target-following.md`` quotes the numbers this prints.

Run: ``python benchmarks/target_following.py [--quick] [--mode fast|deployed] [--seeds N]
[--plan main|dof_tests] [--task-every-seed]``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

# benchmarks/simulator.py would shadow the simulator package: keep this folder off the path
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import numpy as np  # noqa: E402

from objects.supervision.closed_loop import DEPLOYED_LATENCY, ClosedLoop, StepRecord  # noqa: E402
from objects.supervision.deployed import plan_over_seeds, run_deployed  # noqa: E402
from objects.supervision.experiments import (  # noqa: E402
    DofRun,
    approach_from_start,
    follow_circle,
    learn_dof,
    loaded_run,
    push_to_wall,
)
from objects.supervision.plots import plot_convergence, plot_policy_maps, plot_run  # noqa: E402
from objects.supervision.pursuit import circle_settling  # noqa: E402
from objects.supervision.report import Sample  # noqa: E402
from objects.supervision.thesis_setup import (  # noqa: E402
    CIRCLE_RADIUS_M,
    CIRCLE_SPEED_MPS,
    NEAR_END_STATE,
    TASK_WALL_BAND_M,
    THESIS_ITERATIONS,
    greedy_surge,
)


def _samples(records: list[StepRecord], phase: str) -> list[Sample]:
    return [
        Sample(
            t_s=r.t_s,
            phase=phase,
            detected=r.detected,
            f_x=r.f_x,
            f_y=r.f_y,
            reward_x=r.reward_x,
            reward_yaw=r.reward_yaw,
            responses=r.responses,
            coordinated=r.final,
            robot_x=r.robot[0],
            robot_y=r.robot[1],
            robot_yaw=r.robot[2],
            target_x=r.target[0],
            target_y=r.target[1],
            wall_contacts=r.contacts,
        )
        for r in records
    ]


def _task_lengths_s(args: argparse.Namespace) -> tuple[float, float]:
    """How long the target goes round its circle (``--circle-s``) and how long the push lasts
    [s]."""
    if args.quick:
        return 20.0, 10.0
    return (150.0 if args.circle_s is None else args.circle_s), 45.0


def _fmt(v: float | int | None) -> str:
    return "—" if v is None else (f"{v:.2f}" if isinstance(v, float) else str(v))


def fast(args: argparse.Namespace, out: Path) -> dict[str, object]:
    quick = args.quick
    n_yaw, n_x = (40, 60) if quick else (args.yaw_iterations, args.x_iterations)
    seeds = [0] if quick else list(range(10 if args.seeds is None else args.seeds))
    rows: list[dict[str, object]] = []
    runs: dict[int, tuple[DofRun, DofRun]] = {}
    contacts = 0
    t0 = time.perf_counter()
    sim_s = 0.0
    latency = args.latency
    print(
        "seed | yaw it | yaw greedy | yaw back | X it | X greedy | X back | X released far end"
        " | X near end | contacts",
        flush=True,
    )
    for seed in seeds:
        greedy = 20 if quick else 60
        kw = {"greedy_steps": greedy, "sonql": args.sonql, "latency": latency, "layer": args.layer}
        y = learn_dof("yaw", seed, iterations=n_yaw, **kw)  # type: ignore[arg-type]
        x = learn_dof("x", seed, iterations=n_x, **kw)  # type: ignore[arg-type]
        c = x.loop.records[-1].contacts + y.loop.records[-1].contacts
        contacts += c
        sim_s += x.loop.sim.time_s + y.loop.sim.time_s
        row = {
            "seed": seed,
            "yaw_iterations": y.iterations,
            "yaw_greedy": round(y.greedy_mean, 3),
            "yaw_back": y.teleop_return_steps,
            "yaw_last100": round(float(np.mean(y.rewards[-100:])), 3),
            "x_iterations": x.iterations,
            "x_greedy": round(x.greedy_mean, 3),
            "x_back": x.teleop_return_steps,
            "x_last100": round(float(np.mean(x.rewards[-100:])), 3),
            "x_released_far_end_surge": x.released_far_end_surge,
            "x_near_end_surge": greedy_surge(x.loop.learners["x"], NEAR_END_STATE),
            "contacts": c,
        }
        rows.append(row)
        runs[seed] = (y, x)
        print(
            " | ".join(
                _fmt(row[k])  # type: ignore[arg-type]
                for k in (
                    "seed",
                    "yaw_iterations",
                    "yaw_greedy",
                    "yaw_back",
                    "x_iterations",
                    "x_greedy",
                    "x_back",
                    "x_released_far_end_surge",
                    "x_near_end_surge",
                    "contacts",
                )
            ),
            flush=True,
        )
    ages = [
        (r.target_age_s, r.pose_age_s) for run in runs.values() for d in run for r in d.loop.records
    ]
    result: dict[str, object] = {
        "mode": "fast",
        "quick": quick,
        "sonql": args.sonql,
        "latency": latency,
        "layer": args.layer,
        "task_wall_band_m": list(args.task_wall_band_m),
        "circle_radius_m": args.circle_radius_m,
        "circle_speed_mps": args.circle_speed_mps,
        "target_age_mean_ms": round(1000 * float(np.mean([a[0] for a in ages])), 1),
        "pose_age_mean_ms": round(1000 * float(np.mean([a[1] for a in ages])), 1),
        "runs": rows,
    }
    for dof in ("yaw", "x"):
        its = [r[f"{dof}_iterations"] for r in rows]
        reached = [int(i) for i in its if i is not None]  # type: ignore[call-overload]
        result[f"{dof}_reached"] = f"{len(reached)}/{len(its)}"
        result[f"{dof}_median_iterations"] = float(np.median(reached)) if reached else None
        result[f"{dof}_max_iterations"] = max(reached) if reached else None
        result[f"{dof}_at_or_below_thesis"] = sum(i <= THESIS_ITERATIONS[dof] for i in reached)
        greedy = [float(r[f"{dof}_greedy"]) for r in rows]  # type: ignore[arg-type]
        result[f"{dof}_greedy_at_least_0.9"] = f"{sum(g >= 0.9 for g in greedy)}/{len(greedy)}"
        result[f"{dof}_greedy_median"] = round(float(np.median(greedy)), 3)
        back = [r[f"{dof}_back"] for r in rows]
        result[f"{dof}_back"] = f"{sum(b is not None for b in back)}/{len(back)}"
        last = [float(r[f"{dof}_last100"]) for r in rows]  # type: ignore[arg-type]
        result[f"{dof}_last100_mean"] = round(float(np.mean(last)), 3)
    backs = sum(float(r["x_near_end_surge"]) < 0.0 for r in rows)  # type: ignore[arg-type]
    result["x_backs_off_at_near_end"] = f"{backs}/{len(rows)}"
    # does the policy at the far end as the operator releases the robot tell the X return?
    released = [float(r["x_released_far_end_surge"] or 0.0) for r in rows]  # type: ignore[arg-type]
    for side, forward in (("forward", True), ("not_forward", False)):
        group = [r for r, surge in zip(rows, released, strict=True) if (surge > 0.0) == forward]
        back = sum(r["x_back"] is not None for r in group)
        result[f"x_back_when_released_{side}"] = f"{back}/{len(group)}"
    # the task and coordination runs use the learners of the seed whose worse greedy test was best
    best = max(seeds, key=lambda k: min(runs[k][0].greedy_mean, runs[k][1].greedy_mean))
    result["task_seed"] = best
    y0, x0 = runs[best]
    attempts = [runs[s][0].rewards for s in seeds[:6]]
    plot_convergence(attempts, out / "target-following-convergence-yaw.png", "yaw DOF attempts")
    attempts = [runs[s][1].rewards for s in seeds[:6]]
    plot_convergence(attempts, out / "target-following-convergence-x.png", "X DOF attempts")
    maps = {
        "x": x0.loop.learners["x"].policy_map(-1, 1, 41, -1, 1, 41),
        "yaw": y0.loop.learners["yaw"].policy_map(-1, 1, 41, -1, 1, 41),
    }
    plot_policy_maps(maps, out / "target-following-policy.png")
    task = {"latency": latency, "layer": args.layer}
    circle_s, push_s = _task_lengths_s(args)
    radius = {"radius_m": args.circle_radius_m, "speed_m_s": args.circle_speed_mps}
    band = {"wall_band_m": tuple(args.task_wall_band_m)}  # the circle's and the push's
    if args.task_every_seed:  # each seed's learners, in the deployed order (from the start first)
        tasks = []
        for seed in seeds:
            y, x = runs[seed]
            start = approach_from_start(x, y, seed=300 + seed, **task)
            circle = follow_circle(
                x, y, seed=100 + seed, duration_s=circle_s, **radius, **task, **band
            )
            push = push_to_wall(x, y, seed=200 + seed, duration_s=push_s, **task, **band)
            if seed == best:
                best_runs = (circle, push)
            for loop in (start, circle, push):
                sim_s += loop.sim.time_s
                contacts += loop.records[-1].contacts
            numbers = {
                "start": _start_numbers(start),
                "circle": _task_numbers(circle, args.circle_radius_m),
            }
            tasks.append({"seed": seed, **numbers, "push": _push_numbers(push)})
        result["tasks"] = tasks
        result.update(_task_counts(tasks))
        print(_task_table(tasks), flush=True)
        circle, push = best_runs
    else:
        circle = follow_circle(x0, y0, seed=100, duration_s=circle_s, **radius, **task, **band)
        push = push_to_wall(x0, y0, seed=101, duration_s=push_s, **task, **band)
        sim_s += circle.sim.time_s + push.sim.time_s
        contacts += circle.records[-1].contacts + push.records[-1].contacts
    for name, loop in (("circle", circle), ("push", push)):
        plot_run(_samples(loop.records, name), {}, out / f"target-following-{name}.png")
    result["circle"] = _task_numbers(circle, args.circle_radius_m)
    result["push"] = _push_numbers(push)
    result["wall_contacts"] = contacts
    cpu = time.perf_counter() - t0
    result["simulated_s"] = round(sim_s, 1)
    result["wall_s"] = round(cpu, 1)
    result["speed_x_real_time"] = round(sim_s / cpu, 1)
    return result


def learnt(args: argparse.Namespace) -> dict[str, object]:
    """The task with the learners saved in each ``--learnt`` folder, on ``--seeds`` circle seeds:
    the circle from the learnt distance (learning goes on), then the push (learning as
    ``PUSH_LEARNING``) from the saved learners again. Counts: followed (detected ≥ 0.95 of the
    circle and mean r_x ≥ +0.5), the push without touching the target, wall contacts."""
    n = 1 if args.quick else (4 if args.seeds is None else args.seeds)
    circle_s, push_s = _task_lengths_s(args)
    task = {
        "latency": args.latency,
        "layer": args.layer,
        "wall_band_m": tuple(args.task_wall_band_m),
    }
    circle_kw = {
        "radius_m": args.circle_radius_m,
        "speed_m_s": args.circle_speed_mps,
        "vision": args.vision,
    }

    def runs(folder: Path, seed: int) -> tuple[DofRun, DofRun]:
        return (
            loaded_run("x", folder / "learnt_x.npz", seed),
            loaded_run("yaw", folder / "learnt_yaw.npz", seed),
        )

    rows: list[dict[str, Any]] = []
    print(LEARNT_HEAD, flush=True)
    for folder in args.learnt:
        for k in range(n):
            circle = follow_circle(*runs(folder, 100 + k), 100 + k, circle_s, **circle_kw, **task)
            push = push_to_wall(*runs(folder, 200 + k), 200 + k, push_s, **task)
            rows.append(
                {
                    "learnt": str(folder),
                    "seed": 100 + k,
                    "circle": _task_numbers(circle, args.circle_radius_m),
                    "push": _push_numbers(push),
                    "wall_contacts": circle.records[-1].contacts + push.records[-1].contacts,
                }
            )
            print(_learnt_row(rows[-1]), flush=True)
    followed = sum(
        r["circle"]["detected"] >= 0.95 and r["circle"]["mean_reward_x"] >= 0.5 for r in rows
    )
    clean = sum(r["push"]["target_contacts"] == 0 for r in rows)
    return {
        "mode": "fast",
        "learnt": [str(f) for f in args.learnt],
        "latency": args.latency,
        "layer": args.layer,
        "task_wall_band_m": list(args.task_wall_band_m),
        "circle_radius_m": args.circle_radius_m,
        "circle_speed_mps": args.circle_speed_mps,
        "vision": args.vision,
        "circle_followed": f"{followed}/{len(rows)}",
        "push_without_target_contact": f"{clean}/{len(rows)}",
        "wall_contacts": sum(r["wall_contacts"] for r in rows),
        "tasks": rows,
    }


LEARNT_HEAD = (
    "learnt | circle seed | detected | r_x | r_yaw | distance [m] | robot from the axis max [m]"
    " | slip [°] | settled radius: predicted / reached [m] | push: wall avoidance max"
    " | hull from the axis max [m] | target contacts | wall contacts"
)


def _learnt_row(row: dict[str, Any]) -> str:
    c, p = row["circle"], row["push"]
    return (
        f"{row['learnt']} | {row['seed']} | {c['detected']:.2f} | {c['mean_reward_x']:+.2f}"
        f" | {c['mean_reward_yaw']:+.2f} | {c['distance_mean_m']:.2f} ± {c['distance_std_m']:.2f}"
        f" | {c['robot_from_axis_max_m']:.2f} | {_fmt(c['outward_slip_deg'])}"
        f" | {_fmt(c['settled_radius_m'])} / {c['reached_radius_m']:.2f}"
        f" | {p['max_wall_activation']:.2f}"
        f" | {p['max_robot_radius_m']:.2f} | {p['target_contacts']} | {row['wall_contacts']}"
    )


def _task_numbers(loop: ClosedLoop, circle_radius_m: float) -> dict[str, float | None]:
    """The circle's numbers after its first fifth (acquisition), with where the follower went
    (:func:`~objects.supervision.pursuit.circle_settling`: slip, settled and reached radius)."""
    recs = loop.records[len(loop.records) // 5 :]
    d = [r.target_distance for r in recs]
    return {
        "detected": round(float(np.mean([r.detected for r in recs])), 3),
        "mean_reward_x": round(float(np.mean([r.reward_x for r in recs])), 3),
        "mean_reward_yaw": round(float(np.mean([r.reward_yaw for r in recs])), 3),
        "distance_mean_m": round(float(np.mean(d)), 3),
        "distance_std_m": round(float(np.std(d)), 3),
        "recovery_active": round(
            float(np.mean([r.responses["target_recovery"][0] > 0 for r in recs])), 3
        ),
        "target_contacts": loop.records[-1].target_contacts,
        "robot_from_axis_max_m": round(max(math.hypot(*r.robot[:2]) for r in recs), 3),
        **circle_settling(
            [r.robot[:2] for r in recs], [r.robot[2] for r in recs], d, circle_radius_m
        ),
    }


def _start_numbers(loop: ClosedLoop) -> dict[str, float]:
    """From the learning's start: where the robot ended, and its last-10-s X reward."""
    return {
        "final_distance_m": round(loop.records[-1].target_distance, 3),
        "mean_reward_x_last_10s": round(
            float(np.mean([r.reward_x for r in loop.records[-round(10.0 / 0.3) :]])), 3
        ),
    }


def _push_numbers(loop: ClosedLoop) -> dict[str, float]:
    recs = loop.records
    radius = [float(np.hypot(r.robot[0], r.robot[1])) for r in recs]
    return {
        "max_robot_radius_m": round(max(radius), 3),
        "min_wall_distance_m": round(2.25 - max(radius), 3),
        "max_wall_activation": round(max(r.responses["wall_avoidance"][0] for r in recs), 3),
        "final_robot_target_m": round(recs[-1].target_distance, 3),
        "contacts": recs[-1].contacts,
        "target_contacts": recs[-1].target_contacts,
    }


def _task_counts(tasks: list[dict[str, Any]]) -> dict[str, str]:
    """How many seeds did the task: from the learning's start, within 1.2 m of the target at the
    end (it starts 2.1 m away; the learnt distance is about 0.95 m); the target detected ≥ 95 %
    of the circle; the circle followed within the r_x = 1 band's distances (0.85–1.03 m centre
    to centre, docs/controllers.md); the push without touching the target."""
    n = len(tasks)
    approached = sum(t["start"]["final_distance_m"] <= 1.2 for t in tasks)
    detected = sum(t["circle"]["detected"] >= 0.95 for t in tasks)
    near = sum(0.85 <= t["circle"]["distance_mean_m"] <= 1.03 for t in tasks)
    clean = sum(t["push"]["target_contacts"] == 0 for t in tasks)
    return {
        "task_start_approached": f"{approached}/{n}",
        "task_circle_detected_0.95": f"{detected}/{n}",
        "task_circle_at_learnt_distance": f"{near}/{n}",
        "task_push_without_target_contact": f"{clean}/{n}",
    }


def _task_table(tasks: list[dict[str, Any]]) -> str:
    """The task with every seed's own learners, one row per seed (``--task-every-seed``)."""
    head = (
        "seed | from the start: final distance [m] | r_x last 10 s | circle: detected | r_x"
        " | r_yaw | distance [m] | target contacts"
        " | push: wall avoidance max | hull from the axis max [m] | final distance [m]"
        " | target contacts"
    )
    rows = [head]
    for t in tasks:
        a, c, p = t["start"], t["circle"], t["push"]
        rows.append(
            f"{t['seed']} | {a['final_distance_m']:.2f} | {a['mean_reward_x_last_10s']:+.2f}"
            f" | {c['detected']:.2f} | {c['mean_reward_x']:+.2f}"
            f" | {c['mean_reward_yaw']:+.2f}"
            f" | {c['distance_mean_m']:.2f} ± {c['distance_std_m']:.2f}"
            f" | {c['target_contacts']} | {p['max_wall_activation']:.2f}"
            f" | {p['max_robot_radius_m']:.2f} | {p['final_robot_target_m']:.2f}"
            f" | {p['target_contacts']}"
        )
    return "\n".join(rows)


def _latency(text: str) -> dict[str, float]:
    if text == "deployed":
        return dict(DEPLOYED_LATENCY)
    if text == "off":
        return {}
    value = json.loads(text)
    if not isinstance(value, dict) or set(value) - set(DEPLOYED_LATENCY):
        raise argparse.ArgumentTypeError(
            f"--latency: 'deployed', 'off' or JSON of {DEPLOYED_LATENCY}"
        )
    return {k: float(v) for k, v in value.items()}


def _learnt_folder(text: str) -> Path:
    folder = Path(text)
    missing = [n for n in ("learnt_x.npz", "learnt_yaw.npz") if not (folder / n).is_file()]
    if missing:
        raise argparse.ArgumentTypeError(f"--learnt {text}: no {' or '.join(missing)} in it")
    return folder


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mode", choices=("fast", "deployed"), default="fast")
    parser.add_argument("--quick", action="store_true", help="one short seed (smoke test)")
    parser.add_argument(
        "--seeds",
        type=int,
        default=None,
        help="fast mode: seeds 0..N-1 (default 10); deployed: one launch per seed"
        " --first-seed..+N-1 (default: dof_tests 10, main one launch at the deployment's seed)",
    )
    parser.add_argument("--first-seed", type=int, default=1, help="deployed mode: first seed")
    parser.add_argument("--yaw-iterations", type=int, default=300)
    parser.add_argument("--x-iterations", type=int, default=500)
    parser.add_argument(
        "--sonql",
        type=json.loads,
        default={},
        help="fast mode: SonqlBehaviour keyword overrides as JSON (docs/controllers.md variants)",
    )
    parser.add_argument(
        "--layer", type=json.loads, default={}, help="fast mode: LayerConfig overrides as JSON"
    )
    parser.add_argument(
        "--latency",
        type=_latency,
        default={},
        help="fast mode: 'deployed' (the deployed system's latencies) or LoopConfig fields as JSON",
    )
    parser.add_argument(
        "--circle-radius-m",
        type=float,
        default=CIRCLE_RADIUS_M,
        help="fast mode: radius of the target's circle about the tank axis (default: the"
        " deployed scenario's)",
    )
    parser.add_argument(
        "--circle-speed-mps",
        type=float,
        default=CIRCLE_SPEED_MPS,
        help="fast mode: the target's speed on its circle (default: the deployed scenario's)",
    )
    parser.add_argument(
        "--task-wall-band-m",
        type=float,
        nargs=2,
        metavar=("T_MIN", "T_MAX"),
        default=TASK_WALL_BAND_M,
        help="fast mode: wall avoidance's band [m from the wall] in the circle and the push"
        " (default: the deployed scenario's; --layer's wall_t_min_m / wall_t_max_m are the"
        " learning's)",
    )
    parser.add_argument(
        "--circle-s",
        type=float,
        default=None,
        help="fast mode: how long the target goes round its circle [s] (default 150)",
    )
    parser.add_argument(
        "--vision",
        action="store_true",
        help="fast mode, --learnt: render the forward camera for the real tracker in the circle",
    )
    parser.add_argument(
        "--learnt",
        type=_learnt_folder,
        action="append",
        default=[],
        help="fast mode: no learning; the task with the learners saved in this folder"
        " (learnt_x.npz, learnt_yaw.npz: a deployed run's report); repeatable",
    )
    parser.add_argument(
        "--task-every-seed",
        action="store_true",
        help="fast mode: the task with every seed's own learners (from the learning's start,"
        " the circle, the push), one table row per seed",
    )
    parser.add_argument("--time-scale", type=float, default=1.0, help="deployed mode")
    parser.add_argument(
        "--plan",
        choices=("main", "dof_tests"),
        default="main",
        help="deployed mode: the main job's scenario, or the thesis's learning experiments alone"
        " (each DOF alone, greedy and teleoperation tests)",
    )
    parser.add_argument("--deployment", type=Path, default=Path("deployments/uris.yaml"))
    parser.add_argument(
        "--out", type=Path, default=None, help="default docs/results (deployed: docs/results/runs)"
    )
    args = parser.parse_args(argv)
    results = Path("docs/results/runs" if args.mode == "deployed" else "docs/results")
    out = args.out or (Path(tempfile.mkdtemp(prefix="tf-")) if args.quick else results)
    out.mkdir(parents=True, exist_ok=True)
    if args.learnt and args.mode != "fast":
        parser.error("--learnt: fast mode only")
    if args.vision and not args.learnt:
        parser.error("--vision: with --learnt only")
    if args.learnt:
        result = learnt(args)
    elif args.mode == "fast":
        result = fast(args, out)
    elif args.plan == "main" and args.seeds is None:
        result = run_deployed(args.deployment, args.time_scale, out, quick=args.quick)
    else:
        first, n = args.first_seed, 10 if args.seeds is None else args.seeds
        seeds = [first] if args.quick else list(range(first, first + n))
        result = plan_over_seeds(
            args.deployment, args.time_scale, out, seeds, plan=args.plan, quick=args.quick
        )
    series = args.mode == "deployed" and "runs" in result
    plan = f"_{args.plan}" if series else ""
    kind = f"{args.mode}{plan}{'_learnt' if args.learnt else ''}"
    name = f"target-following_{kind}{'_quick' if args.quick else ''}.json"
    (out / name).write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k not in ("runs", "tasks")}, indent=2))
    print(f"results in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
