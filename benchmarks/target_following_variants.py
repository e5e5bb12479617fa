"""Learner and loop variants of the target-following learning experiment, on 10 seeds (fast mode).

Each variant is a set of keyword overrides: ``sonql`` (:class:`SonqlBehaviour`), ``layer``
(:class:`LayerConfig`), ``latency`` (``"deployed"`` or :class:`LoopConfig` latency fields) and
``vision`` (true: rendered frames for the real tracker, as deployed), ``tracker``
(:class:`TrackerConfig` overrides) and ``iterations``
(learning iterations per DOF, e.g. ``{"x": 383}``; default 500 X and 300 yaw).
Per variant and DOF, the same runs as ``benchmarks/target_following.py`` (learning from the
thesis's start, greedy test, teleoperation test; identical numbers for the same options) on two
worker processes, and one summary line: reached / at or below the thesis, median and largest
iterations to the criterion, greedy tests ≥ 0.9, their median, teleoperation returns, mean
reward of the last 100 learning iterations; then the per-seed greedy means, iterations and
teleoperation return iterations.
docs/controllers.md ("Learning, what was tried") quotes these lines.

Run: ``python benchmarks/target_following_variants.py VARIANTS.json [--seeds N] [--only a,b]``
(``docs/results/target-following-variants.json`` holds the variants of the tables).
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
import time
from pathlib import Path
from typing import Any

# benchmarks/simulator.py would shadow the simulator package: keep this folder off the path
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import numpy as np  # noqa: E402

THESIS_ITERATIONS = {"x": 370, "yaw": 200}
ITERATIONS = {"x": 500, "yaw": 300}

Result = tuple[str, str, int, int | None, float, int | None, float]


def _run(task: tuple[str, str, int, dict[str, Any]]) -> Result:
    from objects.supervision.closed_loop import DEPLOYED_LATENCY
    from objects.supervision.experiments import learn_dof

    name, dof, seed, variant = task
    latency = variant.get("latency")
    if latency == "deployed":
        latency = DEPLOYED_LATENCY
    run = learn_dof(
        dof,
        seed,
        iterations=int(variant.get("iterations", {}).get(dof, ITERATIONS[dof])),
        sonql=variant.get("sonql"),
        latency=latency,
        layer=variant.get("layer"),
        vision=bool(variant.get("vision", False)),
        tracker=variant.get("tracker"),
    )
    last100 = float(np.mean(run.rewards[-100:]))
    return name, dof, seed, run.iterations, run.greedy_mean, run.teleop_return_steps, last100


def summary(dof: str, results: list[Result]) -> str:
    """One line: reached, ≤ thesis, iterations, greedy ≥ 0.9, returns, last-100, per seed."""
    its = [r[3] for r in results]
    greedy = [r[4] for r in results]
    reached = [i for i in its if i is not None]
    n = len(results)
    med = f"{np.median(reached):.0f}" if reached else "—"
    top = max(reached) if reached else "—"
    return (
        f"{dof}: reached {len(reached)}/{n}, ≤ thesis "
        f"{sum(i <= THESIS_ITERATIONS[dof] for i in reached)}, median {med}, max {top}"
        f" | greedy ≥ 0.9 {sum(g >= 0.9 for g in greedy)}/{n}, median {np.median(greedy):.2f}"
        f" | back {sum(r[5] is not None for r in results)}/{n}"
        f" | last-100 {np.mean([r[6] for r in results]):.2f}"
        f" | greedy {','.join(f'{g:.2f}' for g in greedy)}"
        f" | it. {','.join('—' if i is None else str(i) for i in its)}"
        f" | back {','.join('—' if r[5] is None else str(r[5]) for r in results)}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("variants", type=Path, help="JSON object: name → overrides")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--only", default="", help="comma-separated variant names")
    parser.add_argument("--dofs", default="yaw,x")
    args = parser.parse_args(argv)
    variants: dict[str, dict[str, Any]] = json.loads(args.variants.read_text())
    if args.only:
        wanted = args.only.split(",")
        unknown = set(wanted) - set(variants)
        if unknown:
            parser.error(f"unknown variants {sorted(unknown)}")
        variants = {k: variants[k] for k in wanted}
    dofs = args.dofs.split(",")
    t0 = time.perf_counter()
    with mp.get_context("spawn").Pool(2) as pool:
        for name, variant in variants.items():
            tasks = [(name, d, s, variant) for d in dofs for s in range(args.seeds)]
            results = pool.map(_run, tasks, chunksize=1)
            print(f"[{name}] {json.dumps(variant)}", flush=True)
            for dof in dofs:
                rows = sorted((r for r in results if r[1] == dof), key=lambda r: r[2])
                print("    " + summary(dof, rows), flush=True)
    print(f"{time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
