"""The target-following scenario on the whole system as deployed, measured from outside.

:func:`run_deployed` writes a copy of the deployment file with the requested
``system.time_scale`` (and, for ``quick``, short scenario phases), runs ``o2ca2 launch COPY
--headless`` (every object, three simulated hosts on this machine), and meanwhile samples the CPU
time of the whole process tree from ``/proc`` once a second (and the hypervisor's steal over the
run, :func:`stolen_cpu_ms`). Afterwards it counts each object's
periodic-thread overruns from the launch output (the runtime logs every late step, with
"(+N more)" when it groups them), reads the scenario's ``summary.json`` and puts together the
latency of the path from a camera frame to the thrusters (:func:`latency_breakdown`) from the
objects' latency lines (:mod:`objects.controllers.latency`).

``python -m objects.supervision.deployed run --time-scale S --out DIR [--seed N] [--baseline]
[--plan dof_tests]`` runs it from the command line (``--seed``: the simulator's and the learners'
seeds; ``--baseline``: the system as it was before frames and set-points were handled on
arrival, :data:`BASELINE`; ``--plan dof_tests``: the thesis's learning experiments,
:data:`DOF_TESTS`).
:func:`plan_over_seeds` runs a plan once per seed (``benchmarks/target_following.py
--mode deployed --plan dof_tests|main --seeds N``).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path
from typing import Any

import yaml

import o2ca2
from o2ca2.runtime.system import sigterm_raises
from objects.controllers.latency import parse_line
from objects.supervision.thesis_setup import (
    FAR_END_STATE,
    LEARNER_SEED_BASE,
    NEAR_END_STATE,
    greedy_surge,
)

__all__ = [
    "BASELINE",
    "DOF_TESTS",
    "count_overruns",
    "dof_tests_table",
    "latency_breakdown",
    "plan_over_seeds",
    "run_deployed",
    "saved_surge",
    "seed_object",
    "stolen_cpu_ms",
    "task_table",
    "tree_cpu_s",
]

_LATE = re.compile(
    r"o2ca2\.object\.(?P<name>[\w.-]+): \S+: step \d+ ended [\d.]+ ms after its deadline"
    r"(?: \(\+(?P<more>\d+) more\))?"
)
BASELINE: dict[str, dict[str, Any]] = {
    "camera_forward": {"parameters": {"on_snapshot": False}},
    "camera_downward": {"parameters": {"on_snapshot": False}},
    "target_tracking": {"parameters": {"on_arrival": False}, "period": 0.04},
    "localization": {"parameters": {"on_arrival": False}, "period": 0.04},
    "low_level_controller": {
        "parameters": {"step_on_setpoint": False, "parallel_thrusters": False}
    },
}
"""Overrides that give the system as it was before on-arrival handling (commit 7f6ed10): the
cameras render in their 20 ms step, the vision objects look for frames every 0.04 s, the
low-level controller applies a set-point at its next 0.1 s step."""
_QUICK_PHASES = {
    "settle_s": 4.0,
    "learning_yaw_s": 15.0,
    "learning_x_s": 15.0,
    "return_s": 6.0,
    "following_s": 15.0,
    "greedy_s": 3.0,
    "approach_s": 4.0,
    "push_s": 6.0,
}
DOF_TESTS: dict[str, Any] = {"plan": "dof_tests"}
"""Scenario parameters of the thesis's learning experiments alone (``--plan dof_tests``): the
main job's first phases (X learns for 383 iterations and yaw for 220 — the thesis: ≈ 370 and
≈ 200 —, each then with a 60-iteration greedy test and a 60-iteration return after its
teleoperation command), without the moving target and the push."""


def _children(pid: int) -> list[int]:
    """Children of every thread of ``pid`` (the launcher starts processes from threads)."""
    out: list[int] = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out += [int(p) for p in (task / "children").read_text().split()]
        except OSError:
            continue
    return out


def _descendants(pid: int) -> list[int]:
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        out.append(p)
        todo.extend(_children(p))
    return out


def tree_cpu_s(pid: int, seen: dict[int, float], labels: dict[int, str] | None = None) -> float:
    """CPU time [s] (user + system) of ``pid`` and its descendants; ``seen`` keeps each
    process's last value so that processes that have ended still count; ``labels`` gets each
    new process's label (:func:`process_label`)."""
    tick = os.sysconf("SC_CLK_TCK")
    for p in _descendants(pid):
        try:
            fields = Path(f"/proc/{p}/stat").read_text().rpartition(")")[2].split()
        except OSError:
            continue
        seen[p] = (int(fields[11]) + int(fields[12])) / tick
        if labels is not None and p not in labels:
            labels[p] = process_label(p)
    return sum(seen.values())


def stolen_cpu_ms() -> float:
    """CPU time the hypervisor gave to something else since boot, all CPUs [ms] (``/proc/stat``
    "steal"; 0 where not reported): while it steals, no thread of this machine runs, whatever
    its priority."""
    with open("/proc/stat", encoding="ascii") as fh:
        fields = fh.readline().split()  # cpu user nice system idle iowait irq softirq steal ...
    ticks = int(fields[8]) if len(fields) > 8 else 0
    return ticks * 1e3 / os.sysconf("SC_CLK_TCK")


def saved_surge(saved_x: Path, state: tuple[float, float]) -> float:
    """:func:`~.thesis_setup.greedy_surge` at ``state`` of an X learner the scenario saved
    (``released_x.npz`` as its teleoperation test releases it, ``learnt_x.npz`` before the task,
    ``push_x.npz`` as the push begins; loaded into a learner as deployed); raises
    ``PersistenceError`` when the file cannot be read."""
    from objects.controllers.sonql_behaviour import SonqlBehaviour

    learner = SonqlBehaviour(dof="x")
    learner.load(str(saved_x))
    return greedy_surge(learner, state)


def process_label(pid: int) -> str:
    """``host/group`` of an object process, ``host/router`` of a router, else the program."""
    try:
        argv = Path(f"/proc/{pid}/cmdline").read_bytes().decode(errors="replace").split("\0")
    except OSError:
        return str(pid)
    for arg in argv:
        path = Path(arg)
        if path.suffix in (".json", ".json5") and path.parent.name:
            name = "router" if path.suffix == ".json5" else path.stem
            return f"{path.parent.name}/{name}"
    if "o2ca2.cli" in argv:
        return "launcher"
    return Path(argv[0]).name if argv and argv[0] else str(pid)


def count_overruns(log_text: str) -> dict[str, int]:
    """Late or missed periodic steps per object, from the launch output."""
    counts: Counter[str] = Counter()
    for m in _LATE.finditer(log_text):
        counts[m.group("name")] += 1 + int(m.group("more") or 0)
    return dict(counts)


def seed_object(obj: dict[str, Any], seed: int) -> None:
    """Seed one object entry of a deployment file for run ``seed``: the scenario's simulator
    seed, and each SONQL learner's (network initialisation and exploration) as in the fast mode,
    ``LEARNER_SEED_BASE`` + seed (1000 + seed for X, 2000 + seed for yaw), so that a seed means
    the same learners in every series (the threads' timing still varies from run to run)."""
    if obj.get("scenario"):
        obj.setdefault("parameters", {})["seed"] = int(seed)
    elif str(obj.get("class", "")).endswith(":SonqlBehaviour"):
        params = obj.setdefault("parameters", {})
        dof = params.get("dof", "x")
        if dof not in LEARNER_SEED_BASE:
            raise ValueError(f"seed_object: {obj.get('name')}: unknown SONQL dof {dof!r}")
        params["seed"] = LEARNER_SEED_BASE[dof] + int(seed)


def run_deployed(
    deployment: Path,
    time_scale: float,
    out: Path,
    *,
    quick: bool = False,
    base_port: int = 17700,
    seed: int | None = None,
    overrides: dict[str, dict[str, Any]] | None = None,
    scenario: dict[str, Any] | None = None,
    work_dir: Path | None = None,
) -> dict[str, Any]:
    """Run the headless scenario at ``time_scale``; CPU, overruns, latency and the scenario
    summary. ``seed``: the scenario's simulator seed and the learners' (:func:`seed_object`;
    the deployment file's when None); ``overrides``: per object name, ``parameters`` merged into
    its parameters and any other field (``period``) set on its entry (e.g. :data:`BASELINE`);
    ``scenario``: the scenario's parameters (e.g. :data:`DOF_TESTS`; ``quick`` shortens its
    phases after them); ``work_dir``: where the deployment copy, the launch log and the report
    go, kept (the result names the log; a new temporary directory when None)."""
    spec = yaml.safe_load(deployment.read_text())
    work = work_dir or Path(tempfile.mkdtemp(prefix="tf-deployed-"))
    work.mkdir(parents=True, exist_ok=True)
    spec["system"]["time_scale"] = float(time_scale)
    security = spec.get("security", {})
    if security.get("certs_dir"):
        security["certs_dir"] = str((deployment.parent / security["certs_dir"]).resolve())
    report = work / "report"
    for host in spec["hosts"].values():
        for obj in host.get("objects", []):
            for key, value in (overrides or {}).get(obj["name"], {}).items():
                if key == "parameters":
                    obj.setdefault("parameters", {}).update(value)
                else:
                    obj[key] = value
            if seed is not None:
                seed_object(obj, seed)
            if obj.get("scenario"):
                params = obj.setdefault("parameters", {})
                params["report_dir"] = str(report)
                params.update(scenario or {})
                if quick:
                    params.update(_QUICK_PHASES)
    copy = work / "deployment.yaml"
    copy.write_text(yaml.safe_dump(spec, sort_keys=False))
    log = work / "launch.log"
    cmd = [
        sys.executable,
        "-m",
        "o2ca2.cli",
        "launch",
        str(copy),
        "--headless",
        "--base-port",
        str(base_port),
        "--log-dir",
        str(work / "logs"),
    ]
    seen: dict[int, float] = {}
    labels: dict[int, str] = {}
    samples: list[tuple[float, float]] = []
    per_process: list[dict[int, float]] = []
    t0 = time.monotonic()
    stolen_at_start_ms = stolen_cpu_ms()
    with log.open("w") as sink, sigterm_raises():  # a SIGTERM stops the launcher too
        proc = subprocess.Popen(cmd, stdout=sink, stderr=subprocess.STDOUT)
        try:
            while proc.poll() is None:
                samples.append((time.monotonic() - t0, tree_cpu_s(proc.pid, seen, labels)))
                per_process.append(dict(seen))
                time.sleep(1.0)
        finally:
            if proc.poll() is None:
                proc.terminate()
                proc.wait(30)
    wall = time.monotonic() - t0
    stolen_ms = stolen_cpu_ms() - stolen_at_start_ms
    text = log.read_text()
    up = next((i for i, line in enumerate(text.splitlines()) if "phase starting" in line), None)
    summary_path = report / "summary.json"
    summary = yaml.safe_load(summary_path.read_text()) if summary_path.exists() else {}
    surges: dict[str, float | None] = {}  # None: not saved, or unreadable (the rest stands)
    for stage, state in (
        ("released", FAR_END_STATE),
        ("learnt", NEAR_END_STATE),
        ("push", NEAR_END_STATE),
    ):
        surges[stage] = None
        with contextlib.suppress(o2ca2.IdlException):  # PersistenceError
            surges[stage] = round(saved_surge(report / f"{stage}_x.npz", state), 2)
    cpu = _steady_cpu(samples, text)
    cpu_by_process = _steady_cpu_by_process(samples, per_process, labels)
    out.mkdir(parents=True, exist_ok=True)
    plan = (scenario or {}).get("plan", "main")
    tag = f"deployed-x{time_scale:g}" + "".join(
        part
        for part, on in (
            (f"-{plan}", plan != "main"),
            (f"-seed{seed}", seed is not None),
            ("-quick", quick),
        )
        if on
    )
    for name in ("run.png", "policy.png", "summary.md"):
        if (report / name).exists():
            shutil.copy(report / name, out / f"target-following-{tag}-{name}")
    overruns = count_overruns(text)
    lines = text.splitlines()
    during = count_overruns("\n".join(lines[up:])) if up is not None else {}
    return {
        "mode": "deployed",
        "time_scale": time_scale,
        "seed": seed,
        "plan": plan,
        "overrides": overrides or {},
        "exit_status": proc.returncode,
        "wall_s": round(wall, 1),
        "cpu_cores_mean": cpu,
        "cpu_cores_by_process": cpu_by_process,
        "steal_ms": round(stolen_ms),  # by the hypervisor, both CPUs, over the whole run
        "overruns_total": sum(overruns.values()),
        "overruns": overruns,
        "overruns_during_scenario": during,  # from the scenario's first phase on
        "scenario_started": up is not None,
        # the X policy at FAR_END_STATE as its teleoperation test released it, and at
        # NEAR_END_STATE as learnt (before the task) and in the push (None: not saved)
        "x_released_far_end_surge": surges["released"],
        "x_near_end_surge": surges["learnt"],
        "x_push_near_end_surge": surges["push"],
        "latency_ms": latency_breakdown(text),
        "scenario": summary,
        "log": str(log),
    }


def plan_over_seeds(
    deployment: Path,
    time_scale: float,
    out: Path,
    seeds: list[int],
    *,
    plan: str = "dof_tests",
    quick: bool = False,
) -> dict[str, Any]:
    """The scenario's ``plan`` once per seed (one launch each, one after another); every run's
    result is also written to ``out`` as it ends (``target-following_deployed_..._seedN.json``),
    so an interrupted series keeps what it measured, and the tables so far are printed
    (:func:`dof_tests_table`; for the ``main`` plan also :func:`task_table`). At the end, the
    convergence curves of the first six seeds per DOF (Fig. 7.10):
    ``target-following-deployed-xS[-main]-convergence-{x,yaw}.png``."""
    runs: list[dict[str, Any]] = []
    scenario = {"plan": plan}
    for seed in seeds:
        result = run_deployed(
            deployment, time_scale, out, quick=quick, seed=seed, scenario=scenario
        )
        tag = f"x{time_scale:g}_{plan}_seed{seed}{'_quick' if quick else ''}"
        (out / f"target-following_deployed_{tag}.json").write_text(
            json.dumps(result, indent=2) + "\n"
        )
        runs.append(result)
        print(dof_tests_table(runs), flush=True)
        if plan == "main":
            print(task_table(runs), flush=True)
    tag = f"x{time_scale:g}{'-main' if plan == 'main' else ''}{'-quick' if quick else ''}"
    _plot_convergence(runs[:6], out, tag)
    return {"mode": "deployed", "plan": plan, "time_scale": time_scale, "runs": runs}


def task_table(runs: list[dict[str, Any]]) -> str:
    """The task after learning (plan ``main``), one row per seed: the circle (detected, mean
    rewards, mean robot–target distance) and the push (detected, highest wall-avoidance
    activation, the hull's largest distance from the tank axis), robot–target and wall
    contacts over the run, and the X surge at the near end (:func:`saved_surge`) of the
    learner saved before the task and of the push's."""

    def cell(phase: dict[str, Any], key: str, form: str) -> str:
        value = phase.get(key)
        return "—" if value is None else form.format(value)

    rows = []
    for run in runs:
        summary = run.get("scenario") or {}
        phases = summary.get("phases", {})
        circle, push = phases.get("following", {}), phases.get("pushing", {})
        cells = [
            str(run.get("seed")),
            cell(circle, "detected", "{:.2f}"),
            cell(circle, "mean_reward_x", "{:+.2f}"),
            cell(circle, "mean_reward_yaw", "{:+.2f}"),
            cell(circle, "mean_distance_m", "{:.2f}"),
            cell(push, "detected", "{:.2f}"),
            cell(push, "max_wall_activation", "{:.2f}"),
            cell(push, "max_radius_m", "{:.2f}"),
            cell(summary, "target_contacts", "{}"),
            cell(summary, "wall_contacts", "{}"),
            cell(run, "x_near_end_surge", "{:+.2f}")
            + " / "
            + cell(run, "x_push_near_end_surge", "{:+.2f}"),
        ]
        rows.append("| " + " | ".join(cells) + " |")
    head = (
        "| seed | circle: detected | r_x | r_yaw | distance [m] | push: detected"
        " | wall avoidance max | hull from the axis max [m] | robot–target contacts"
        " | wall contacts | X surge at f_x = −1, fv_x = −1: learnt / push |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|"
    )
    return "\n".join([head, *rows])


def _plot_convergence(runs: list[dict[str, Any]], out: Path, tag: str) -> None:
    from objects.supervision.plots import plot_convergence

    for dof, name in (("x", "X"), ("yaw", "yaw")):
        attempts = [
            t["learning_rewards"]
            for run in runs
            if (t := (run.get("scenario") or {}).get("dof_tests", {}).get(dof))
        ]
        if attempts:
            path = out / f"target-following-deployed-{tag}-convergence-{dof}.png"
            plot_convergence(attempts, path, f"{name} DOF as deployed, {len(attempts)} attempts")


def dof_tests_table(runs: list[dict[str, Any]]) -> str:
    """One row per seed (criterion iterations, greedy mean, return iterations per DOF, the X
    surge at :data:`~.thesis_setup.FAR_END_STATE` as the X test released the robot, wall
    contacts, overruns, CPU, the hypervisor's steal), then the counts over the seeds.
    Overruns: every late step of every object by its runtime status (complete, start-up
    included), and those the launch log shows from the scenario's first phase on (the log
    groups late steps per second, so it may count fewer)."""
    from objects.supervision.thesis_setup import THESIS_ITERATIONS

    def cell(value: Any, form: str = "{}") -> str:
        return "—" if value is None else form.format(value)

    rows, tally = [], Counter[str]()
    for run in runs:
        tests = (run.get("scenario") or {}).get("dof_tests", {})
        during = sum(run.get("overruns_during_scenario", {}).values())
        timing = (run.get("scenario") or {}).get("timing", {})
        total = sum(int(t.get("overruns", 0)) for t in timing.values())
        cells = [str(run.get("seed"))]
        for dof in ("x", "yaw"):
            t = tests.get(dof, {})
            cells += [
                cell(t.get("iterations_to_criterion")),
                cell(t.get("greedy_mean"), "{:+.2f}"),
                cell(t.get("teleop_return_iterations")),
            ]
            tally[f"{dof} ≤ thesis"] += bool(t.get("at_or_below_thesis"))
            tally[f"{dof} greedy ≥ 0.9"] += (t.get("greedy_mean") or -1.0) >= 0.9
            tally[f"{dof} returns"] += t.get("teleop_return_iterations") is not None
        contacts = (run.get("scenario") or {}).get("wall_contacts")
        cells += [
            cell(run.get("x_released_far_end_surge"), "{:+.2f}"),
            cell(contacts),
            f"{total} / {during}",
            cell(run.get("cpu_cores_mean")),
            cell(run.get("steal_ms")),
        ]
        tally["no overrun"] += total == 0 and during == 0
        rows.append("| " + " | ".join(cells) + " |")
    head = (
        "| seed | X it. | X greedy | X back | yaw it. | yaw greedy | yaw back"
        " | X surge at f_x = 0.7, fv_x = 0, released | wall contacts"
        " | overruns: all (status) / scenario (log) | CPU [cores] | steal [ms] |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|"
    )
    n = len(runs)
    counts = ", ".join(f"{k} {v}/{n}" for k, v in tally.items())
    thesis = f"thesis: X ≈ {THESIS_ITERATIONS['x']} it., yaw ≈ {THESIS_ITERATIONS['yaw']} it."
    return "\n".join([head, *rows, "", f"{counts} ({thesis})"])


def _steady_cpu(samples: list[tuple[float, float]], text: str) -> float | None:
    """Mean CPU cores used between the second third and the end of the run (start-up excluded:
    the first imports and numba compilation dominate it)."""
    if len(samples) < 6:
        return None
    k = len(samples) // 3
    (ta, ca), (tb, cb) = samples[k], samples[-1]
    return round((cb - ca) / (tb - ta), 2) if tb > ta else None


def _steady_cpu_by_process(
    samples: list[tuple[float, float]], per_process: list[dict[int, float]], labels: dict[int, str]
) -> dict[str, float]:
    """Mean CPU cores of each process over the same window as :func:`_steady_cpu`."""
    if len(samples) < 6:
        return {}
    k = len(samples) // 3
    (ta, _), (tb, _) = samples[k], samples[-1]
    if tb <= ta:
        return {}
    first, last = per_process[k], per_process[-1]
    out: dict[str, float] = {}
    for pid, cpu in last.items():
        label = labels.get(pid, str(pid))
        out[label] = out.get(label, 0.0) + (cpu - first.get(pid, 0.0)) / (tb - ta)
    return {k: round(v, 3) for k, v in sorted(out.items(), key=lambda kv: -kv[1]) if v >= 0.001}


# ---------------------------------------------------------------------- latency, stage by stage

_LATENCY_LINE = re.compile(r"o2ca2\.object\.(?P<name>[\w.-]+): (?P=name): last \d+ [\w-]+: ")
LATENCY_STAGES: tuple[tuple[str, str, str, str], ...] = (
    ("target", "camera_forward", "published", "frame published (render + send), after exposure"),
    ("target", "camera_forward", "render", "of which rendering"),
    ("target", "target_tracking", "received", "frame at target tracking, after exposure"),
    ("target", "target_tracking", "result", "target measurement ready, after exposure"),
    ("target", "high_level_controller", "target_received", "measurement at the HLC"),
    ("target", "high_level_controller", "target", "measurement used by the HLC step"),
    ("target", "high_level_controller", "setpoint", "set-point sent (measurement's age)"),
    ("target", "low_level_controller", "wait", "set-point waits for the LLC's control step"),
    ("target", "low_level_controller", "thrusters", "LLC step: leak read, PIDs, 4 thrusters"),
    ("pose", "low_level_controller", "feedback", "velocity feedback used by the LLC step"),
    ("pose", "camera_downward", "published", "frame published, after exposure"),
    ("pose", "localization", "received", "frame at localization, after exposure"),
    ("pose", "localization", "result", "pose estimate ready, after exposure"),
    ("pose", "high_level_controller", "pose_received", "estimate at the HLC"),
    ("pose", "high_level_controller", "pose", "estimate used by the HLC step"),
)
"""The stages of :func:`latency_breakdown`: (chain, object, key of its latency line, meaning)."""


def latency_breakdown(log_text: str, skip_first: int = 1) -> dict[str, dict[str, Any]]:
    """Per ``object.key``: mean [ms] (weighted by the samples of each line), max [ms], samples,
    over the latency lines in a launch log, each object's first ``skip_first`` lines left out
    (they cover the start-up, before the scenario's first phase)."""
    seen: Counter[str] = Counter()
    sums: dict[str, list[float]] = {}
    for line in log_text.splitlines():
        m = _LATENCY_LINE.search(line)
        if m is None:
            continue
        name = m.group("name")
        seen[name] += 1
        if seen[name] <= skip_first:
            continue
        for key, (mean, largest, n) in parse_line(line[m.end() :]).items():
            acc = sums.setdefault(f"{name}.{key}", [0.0, -math.inf, 0])
            acc[0] += mean * n
            acc[1] = max(acc[1], largest)
            acc[2] += n
    return {
        k: {"mean": round(total / n, 1), "max": largest, "n": int(n)}
        for k, (total, largest, n) in sums.items()
        if n
    }


def latency_table(breakdown: dict[str, dict[str, Any]]) -> str:
    """The breakdown as a markdown table in path order (stages without data left out)."""
    rows = [
        "| chain | object | stage | mean [ms] | max [ms] | samples |",
        "|---|---|---|---|---|---|",
    ]
    for chain, name, key, meaning in LATENCY_STAGES:
        value = breakdown.get(f"{name}.{key}")
        if value is not None:
            rows.append(
                f"| {chain} | {name} | {meaning} | {value['mean']:.0f} | {value['max']:.0f} |"
                f" {value['n']} |"
            )
    return "\n".join(rows)


# ---------------------------------------------------------------------- what the learner sees

STEP_S = 0.3  # high-level period [s]


def state_quality(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """Quality of the target state the learners got, from recorded high-level steps.

    ``rows``: dicts with ``f_x``, ``f_y``, ``fv_x``, ``fv_y``, ``detected`` (the scenario's
    ``samples.json`` rows, or the fast mode's records). Returns the detected fraction, σ of f and
    fv over the detected steps, and for each axis the lag (in steps) and correlation with which
    fv best matches the change of f over one step (Δf / 0.3 s).
    """
    import numpy as np

    f = np.array([[r["f_x"], r["f_y"], r.get("fv_x", 0.0), r.get("fv_y", 0.0)] for r in rows])
    det = np.array([bool(r["detected"]) for r in rows])
    out: dict[str, Any] = {"steps": len(rows), "detected": round(float(det.mean()), 3)}
    if det.sum() > 3:
        sigma = f[det].std(axis=0)
        out.update(
            {
                k: round(float(v), 4)
                for k, v in zip(("sd_fx", "sd_fy", "sd_fvx", "sd_fvy"), sigma, strict=True)
            }
        )
    for i, axis in ((0, "x"), (1, "y")):
        rate = (f[1:, i] - f[:-1, i]) / STEP_S
        ok = det[1:] & det[:-1]
        best: tuple[int, float] | None = None
        for lag in range(-3, 4):  # fv at step k against the change over steps k+lag → k+lag+1
            pairs = [
                (f[k, 2 + i], rate[k + lag])
                for k in range(len(rate))
                if 0 <= k + lag < len(rate) and ok[k + lag] and det[k]
            ]
            if len(pairs) > 10:
                a, b = np.array(pairs).T
                if a.std() > 0 and b.std() > 0:
                    c = float(np.corrcoef(a, b)[0, 1])
                    if best is None or c > best[1]:
                        best = (lag, round(c, 3))
        out[f"fv_{axis}_lag_corr"] = best
    return out


def _phases(samples: list[dict[str, Any]], settle_steps: int = 8) -> dict[str, dict[str, Any]]:
    out = {}
    for phase in dict.fromkeys(s["phase"] for s in samples):
        rows = [s for s in samples if s["phase"] == phase]
        if phase == "starting":
            rows = rows[settle_steps:]  # after the reset's transient
        if rows:
            out[phase] = state_quality(rows)
    return out


def _fast(vision: bool, seed: int, still: int = 20, learn: int = 333) -> dict[str, Any]:
    """The fast mode's view of the main job's first two phases: robot still, then X learning."""
    from objects.supervision.closed_loop import ClosedLoop, LoopConfig

    loop = ClosedLoop(LoopConfig(seed=seed, vision=vision, dofs=("x",)))
    loop.sim.set_scenario("static", x=2.1, y=0.0, z=0.6)
    loop.layer.set_enabled("target_following", False)
    quiet = loop.run_steps(still)[8:]
    loop.layer.set_enabled("target_following", True)
    learning = loop.run_steps(learn)

    def rows(records: list[Any]) -> list[dict[str, Any]]:
        keys = ("f_x", "f_y", "fv_x", "fv_y", "detected")
        return [{k: getattr(r, k) for k in keys} for r in records]

    rewards = [r.reward_x for r in learning]
    return {
        "starting": state_quality(rows(quiet)),
        "learning_x": state_quality(rows(learning)),
        "learning_x_reward": {
            "mean": round(sum(rewards) / len(rewards), 3),
            "last20": round(sum(rewards[-20:]) / 20, 3),
        },
    }


def _run_cli(args: list[str]) -> dict[str, Any]:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m objects.supervision.deployed run")
    parser.add_argument("--time-scale", type=float, default=1.0)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--baseline", action="store_true", help="before on-arrival handling")
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--plan", choices=("main", "dof_tests"), default="main")
    parser.add_argument("--deployment", type=Path, default=Path("deployments/uris.yaml"))
    a = parser.parse_args(args)
    result = run_deployed(
        a.deployment,
        a.time_scale,
        a.out,
        quick=a.quick,
        seed=a.seed,
        overrides=BASELINE if a.baseline else None,
        scenario=DOF_TESTS if a.plan == "dof_tests" else None,
    )
    tag = f"x{a.time_scale:g}" + (f"_{a.plan}" if a.plan != "main" else "")
    tag += f"_seed{a.seed}" if a.seed is not None else ""
    tag += "_baseline" if a.baseline else ""
    (a.out / f"target-following_deployed_{tag}.json").write_text(json.dumps(result, indent=2))
    print(latency_table(result["latency_ms"]))
    return result


def main(argv: list[str] | None = None) -> int:
    """``python -m objects.supervision.deployed quality SAMPLES.json`` (a deployed run's
    samples), ``... fast vision|proj SEED`` (the fast mode, same start and target), ``...
    latency LAUNCH.log`` (the stage-by-stage latency of a run) or ``... run --time-scale S
    --out DIR [--seed N] [--baseline] [--plan main|dof_tests]`` (a deployed run)."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] == "run":
        result: Any = _run_cli(args[1:])
        result = {k: v for k, v in result.items() if k not in ("scenario", "cpu_cores_by_process")}
    elif len(args) >= 2 and args[0] == "latency":
        print(latency_table(latency_breakdown(Path(args[1]).read_text())))
        return 0
    elif len(args) >= 2 and args[0] == "quality":
        result = _phases(json.loads(Path(args[1]).read_text()))
    elif len(args) >= 2 and args[0] == "fast":
        seed = int(args[2]) if len(args) > 2 else 1
        result = _fast(args[1] == "vision", seed)
    else:
        print(main.__doc__)
        return 2
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
