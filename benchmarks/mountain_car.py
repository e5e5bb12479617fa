"""Mountain-car benchmark of thesis §7.2: baselines, optimal floor, Q-learning, SONQL, ablation.

Every method is evaluated the same way as the thesis (500 greedy episodes from random starts, mean
steps to goal, capped at 200) and on the same 500 start states (seed 2003), so differences of a
step are real. Results go to a JSON file; ``--plots`` draws the PNG figures from it.

    python benchmarks/mountain_car.py --quick                 # smoke test, ~30 s
    nice -n 10 python benchmarks/mountain_car.py --only sonql --trials 20 --out docs/results
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from objects.controllers.sonql.envs import mountain_car_jit as J
from objects.controllers.sonql.envs import mountain_car_optimal as O
from objects.controllers.sonql.envs.mountain_car import P_MAX, P_MIN, V_MAX, V_MIN, random_starts
from objects.controllers.sonql.envs.mountain_car_specialized import (
    sonql_greedy_steps_specialized,
    sonql_run_specialized,
)
from objects.controllers.sonql.network import Layout, init_params

EVAL_SEED = 2003
VALID_SEED = 4242
KERNELS_SPECIALIZED = ("specialized", "specialized_f32")
SECTIONS = ("baselines", "optimal", "qlearning", "sonql", "ablation", "timing")


def summary(x: np.ndarray) -> dict[str, float]:
    """Mean, standard deviation, min and max of a 1-D array (JSON-ready)."""
    x = np.asarray(x, dtype=float)
    return {
        "mean": float(x.mean()),
        "sd": float(x.std(ddof=1)) if x.size > 1 else 0.0,
        "min": float(x.min()),
        "max": float(x.max()),
        "n": int(x.size),
    }


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# -- baselines and floor ---------------------------------------------------------------------
def run_baselines(starts: np.ndarray) -> dict[str, Any]:
    """Always forward, a = sign(v), uniform random (and two readings of 'random policy')."""
    J.seed(EVAL_SEED)
    rand = J.fixed_policy_steps(2, starts)
    tables = []
    for k in range(20):  # a random Q table's greedy policy: a fixed random action per cell
        rng = np.random.default_rng(k)
        q = rng.random((180 * 150, 3))
        tables.append(
            J.tabular_greedy_steps(q, LOW, HIGH, BINS, starts).mean()
        )  # fmt: skip
    return {
        "forward": summary(J.fixed_policy_steps(0, starts)),
        "sign_v": summary(J.fixed_policy_steps(1, starts)),
        "random_uniform": summary(rand),
        "random_uniform_capped_fraction": float((rand >= 200).mean()),
        "random_uniform_successful_only": float(rand[rand < 200].mean()),
        "random_fixed_table": summary(np.array(tables)),
    }


def run_optimal(starts: np.ndarray, grid: int, n_extra: int) -> dict[str, Any]:
    """Minimum-time value iteration floor on the evaluation starts and ``n_extra`` more."""
    t0 = time.time()
    tg, sweeps = O.value_iteration(grid, 1e-7, 5000)
    steps = O.greedy_steps(tg, starts)
    extra = O.greedy_steps(tg, random_starts(n_extra, np.random.default_rng(7)))
    return {
        "grid": grid,
        "sweeps": int(sweeps),
        "eval_starts": summary(steps),
        "per_episode_sd": float(steps.std()),
        "extra_starts": summary(extra),
        "extra_per_episode_sd": float(extra.std()),
        "seconds": time.time() - t0,
    }


# -- tabular Q-learning ------------------------------------------------------------------------
LOW = np.array([P_MIN, V_MIN])
HIGH = np.array([P_MAX, V_MAX])
BINS = np.array([180, 150], dtype=np.int64)


def run_qlearning(starts: np.ndarray, trials: int, iters: int) -> dict[str, Any]:
    """Thesis §7.2.2: 180 × 150 grid, α 0.5, γ 0.95, ε 0.3, random table, log-spaced checks."""
    checks = np.unique(np.round(np.logspace(3, np.log10(iters), 25)).astype(np.int64))
    curves = np.zeros((trials, checks.size))
    snaps: dict[str, np.ndarray] = {}
    t0 = time.time()
    for trial in range(trials):
        rng = np.random.default_rng(10_000 + trial)
        q = rng.random((int(BINS.prod()), 3))
        J.seed(10_000 + trial)
        env = np.array([*random_starts(1, rng)[0], 0.0])
        done = 0
        for c, it in enumerate(checks):
            J.tabular_run(q, LOW, HIGH, BINS, env, int(it - done), 0.5, 0.95, 0.3)
            done = int(it)
            curves[trial, c] = J.tabular_greedy_steps(q, LOW, HIGH, BINS, starts).mean()
            if trial == 0 and c in (4, 12, 18, checks.size - 1):
                q3 = q.reshape(180, 150, 3)
                snaps[f"act_{int(it)}"] = q3.argmax(axis=2).astype(np.int8)
                snaps[f"val_{int(it)}"] = q3.max(axis=2).astype(np.float32)
        log(f"qlearning trial {trial}: {curves[trial, -1]:.2f} ({time.time() - t0:.0f} s)")
    np.savez_compressed(
        OUT / "mountain-car-qlearning-snaps.npz", **{k: np.array(v) for k, v in snaps.items()}
    )
    return {
        "iterations": checks.tolist(),
        "curves": curves.tolist(),
        "final": summary(curves[:, -1]),
        "seconds_per_trial": (time.time() - t0) / trials,
    }


# -- SONQL ---------------------------------------------------------------------------------------
ORDERS = {"insertion": J.ORDER_INSERTION, "newest_first": J.ORDER_NEWEST_FIRST,
          "shuffled": J.ORDER_SHUFFLED}  # fmt: skip


def sonql_trial(
    seed: int,
    starts: np.ndarray,
    valid: np.ndarray,
    iters: int,
    density: float,
    max_samples: int = 0,
    order: str = "insertion",
    alpha: float = 1e-4,
    alpha_end: float | None = None,
    decay_from: float = 0.5,
    eval_every: int = 1000,
    init: str = "lecun",
    chunk: int = 100,
    snaps_at: tuple[int, ...] = (),
    ensemble: int = 5,
    kernel: str = "simd",
    epsilon: float = 0.3,
    valid_every: int | None = None,
    epsilon_end: float | None = None,
    valid_n: int | None = None,
) -> dict[str, Any]:
    """One SONQL trial on mountain car with the thesis network (2 × 15) and γ 0.95, ε 0.3.

    ``alpha_end``: if given, α stays at ``alpha`` until ``decay_from``·iters, then decays
    linearly to ``alpha_end`` at the end (beyond the thesis). Checkpoints every ``eval_every``
    iterations record the test score (500 starts) and a validation score (200 other starts)
    used only to pick a network. ``ensemble``: the final score is also measured for the greedy
    policy of the mean Q of the last ``ensemble`` checkpoint networks (beyond the thesis).
    ``kernel``: "simd" (the packed SIMD sweep, φ without libm), "fused" (the earlier kernel,
    libm φ; retraces the runs made before the SIMD kernel bit for bit), "specialized" (the SIMD
    rule compiled for this shape: retraces "simd" bit for bit, faster) or "specialized_f32"
    (the same in float32; the learnt float32 weights are evaluated in float64).
    ``valid_every``: validation checks more often than test checkpoints (default: at every
    checkpoint); "selected" is the test score of the network with the best validation score
    (the later one on ties), measured once at the end.
    ``epsilon_end``: if given, ε follows the same schedule as α (constant, then linear to
    ``epsilon_end``). ``valid_n``: validation on this many starts (seed ``VALID_SEED``)
    instead of ``valid``.
    """
    valid_every = eval_every if valid_every is None else valid_every
    if valid_n is not None:
        valid = random_starts(valid_n, np.random.default_rng(VALID_SEED))
    chunk = math.gcd(chunk, valid_every, eval_every)
    if kernel in KERNELS_SPECIALIZED:
        run = sonql_run_specialized(kernel)
    else:
        run = {"simd": J.sonql_run, "fused": J.sonql_run_fused}[kernel]

    def greedy(p: np.ndarray, st: np.ndarray) -> np.ndarray:
        if kernel in KERNELS_SPECIALIZED:  # the same steps as the packed evaluation, faster
            return sonql_greedy_steps_specialized()(p, lay.woff, st)
        if kernel == "simd":
            return J.sonql_greedy_steps_packed(p, lay.sizes, lay.woff, st)
        return J.sonql_greedy_steps(p, lay.sizes, lay.woff, lay.aoff, st)

    lay = Layout(3, (15, 15))
    rng = np.random.default_rng(seed)
    params = init_params(lay, init, rng)
    cap = 16384
    S, A, R = np.zeros((cap, 2)), np.zeros((cap, 1)), np.zeros(cap)
    S2, T = np.zeros((cap, 2)), np.zeros(cap, dtype=np.bool_)
    J.seed(seed)
    env = np.array([*random_starts(1, rng)[0], 0.0])
    n = updates = done = 0
    rows: list[tuple[int, int, int, float, float]] = []
    snaps: dict[str, list[float]] = {}
    best_valid, best_params = np.inf, None
    recent: list[np.ndarray] = []
    t0 = time.time()
    while done < iters:
        k = min(chunk, iters - done)
        a = _scheduled(alpha, alpha_end, done, decay_from, iters)
        eps = _scheduled(epsilon, epsilon_end, done, decay_from, iters)
        n, u = run(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, n, env, k,
                   a, 0.95, eps, density, max_samples, ORDERS[order])  # fmt: skip
        updates += u
        done += k
        val = np.nan
        if done % valid_every == 0 or done % eval_every == 0 or done == iters:
            val = greedy(params, valid).mean()
            if val <= best_valid:
                best_valid, best_params = val, params.copy()
        if done % eval_every == 0 or done == iters:
            test = greedy(params, starts).mean()
            rows.append((done, updates, n, float(test), float(val)))
            recent.append(params.copy())
        if done in snaps_at:
            snaps[str(done)] = params.tolist()
    stack = np.array(recent[-ensemble:])
    ens = J.ensemble_greedy_steps(stack, lay.sizes, lay.woff, lay.aoff, starts).mean()
    best_test = greedy(best_params, starts).mean()
    return {
        "seed": int(seed),
        "rows": rows,
        "final": rows[-1][3],
        "ensemble": float(ens),
        "selected": float(best_test),
        "db_final": int(n),
        "updates": int(updates),
        "seconds": time.time() - t0,
        "params": params.tolist(),
        "snaps": snaps,
    }


def _scheduled(start: float, end: float | None, done: int, decay_from: float, iters: int) -> float:
    """``start`` until ``decay_from``·``iters`` iterations, then linear to ``end`` at ``iters``."""
    if end is None or done < decay_from * iters:
        return start
    return start + (end - start) * (done - decay_from * iters) / ((1 - decay_from) * iters)


def _trial_job(job: tuple[int, np.ndarray, np.ndarray, dict[str, Any]]) -> dict[str, Any]:
    seed, starts, valid, kw = job
    return sonql_trial(seed, starts, valid, **kw)


def run_sonql_config(
    name: str,
    starts: np.ndarray,
    valid: np.ndarray,
    trials: int,
    seed0: int,
    jobs: int = 1,
    on_trial: Any = None,
    seeds: list[int] | None = None,
    **kw: Any,
) -> dict[str, Any]:
    """Several trials of one SONQL configuration; keeps trial 0's network snapshots.

    Trial k uses seed ``seed0 + k``, or ``seeds[k]`` when ``seeds`` is given (then ``trials``
    and ``seed0`` are ignored).
    ``jobs`` > 1 runs trials in that many worker processes (one trial per core at a time);
    ``on_trial(partial summary)`` is called after every finished trial (for incremental saves).
    """
    out: list[dict[str, Any]] = []
    seeds = [seed0 + t for t in range(trials)] if seeds is None else seeds
    jobs_list = [(s, starts, valid, kw) for s in seeds]
    if jobs > 1:
        import multiprocessing as mp

        pool = mp.get_context("fork").Pool(jobs)
        results = pool.imap(_trial_job, jobs_list)
    else:
        pool = None
        results = map(_trial_job, jobs_list)
    for trial, res in enumerate(results):
        if trial > 0:
            res.pop("snaps")
            res.pop("params")
        out.append(res)
        log(f"{name} trial {trial}: final {res['final']:.2f} selected {res['selected']:.2f} "
            f"ensemble {res['ensemble']:.2f} "
            f"db {res['db_final']} updates {res['updates']} ({res['seconds']:.0f} s)")  # fmt: skip
        if on_trial is not None:
            on_trial(_config_summary(kw, out))
    if pool is not None:
        pool.close()
    return _config_summary(kw, out)


def _config_summary(kw: dict[str, Any], out: list[dict[str, Any]]) -> dict[str, Any]:
    finals = np.array([r["final"] for r in out])
    return {
        "config": {k: v for k, v in kw.items() if k != "snaps_at"},
        "final": summary(finals),
        "selected": summary(np.array([r["selected"] for r in out])),
        "ensemble": summary(np.array([r["ensemble"] for r in out])),
        "db_final": summary(np.array([r["db_final"] for r in out])),
        "updates": summary(np.array([r["updates"] for r in out])),
        "seconds_per_trial": float(np.mean([r["seconds"] for r in out])),
        "trials": out,
    }


# -- timing ------------------------------------------------------------------------------------
def _filled_database(density: float, iters: int) -> Any:
    """A database filled by random-action driving (for timing at a realistic size)."""
    from objects.controllers.sonql import LearningSample, SampleDatabase
    from objects.controllers.sonql.envs.mountain_car import step

    rng = np.random.default_rng(1)
    db = SampleDatabase(2, 1, density)
    p, v = random_starts(1, rng)[0]
    t = 0
    for _ in range(iters):
        a = float(rng.integers(3) - 1)
        p2, v2, goal = step(p, v, a)
        db.add(LearningSample(np.array([(p + 0.35) / 0.85, v / 0.07]), np.array([a]),
                              1.0 if goal else -1.0,
                              np.array([(p2 + 0.35) / 0.85, v2 / 0.07]), goal))  # fmt: skip
        p, v, t = p2, v2, t + 1
        if goal or t >= 200:
            (p, v), t = random_starts(1, rng)[0], 0
    return db


def run_timing(quick: bool) -> dict[str, Any]:
    """Wall time per 1000 SONQL iterations (one full sweep each) of each implementation."""
    import torch

    from objects.controllers.sonql import SONQL, SONQLConfig
    from objects.controllers.sonql.kernels import sweep, sweep_plain
    from objects.controllers.sonql.network import QNetwork
    from objects.controllers.sonql.reference import torch_batched_step, torch_sweep
    from objects.controllers.sonql.simd import sweep_simd
    from objects.controllers.sonql.simd_specialized import (
        sweep_specialized,
        sweep_specialized_f32,
    )

    torch.set_num_threads(1)
    db = _filled_database(0.09, 3000 if quick else 30_000)
    n = len(db)
    S, A, R, S2, T = db.S[:n], db.A[:n], db.R[:n], db.S2[:n], db.T[:n]
    acts = np.array([[-1.0], [0.0], [1.0]])
    lay = Layout(3, (15, 15))
    params = init_params(lay, "lecun", np.random.default_rng(0))
    out: dict[str, Any] = {"database_samples": n}

    def per_1000(fn: Any, reps: int) -> float:
        fn()  # warm-up: compilation, torch's lazy initialization
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        return (time.perf_counter() - t0) / reps * 1000

    order = np.arange(n, dtype=np.int64)
    reps = 20 if quick else 200
    out["numba_sweep_plain"] = per_1000(
        lambda: sweep_plain(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, order, 0, n,
                            acts, 1e-4, 0.95), reps)  # fmt: skip
    out["numba_sweep"] = per_1000(
        lambda: sweep(params, lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T, order, 0, n, acts,
                      1e-4, 0.95), reps)  # fmt: skip
    sweeps = {"simd": sweep_simd, "specialized": sweep_specialized,
              "specialized_f32": sweep_specialized_f32}  # fmt: skip
    for _round in range(3):  # interleaved rounds, best of 3: the same load for every kernel
        for name, fn in sweeps.items():
            t = per_1000(
                lambda fn=fn: fn(params.copy(), lay.sizes, lay.woff, lay.aoff, S, A, R, S2, T,
                                 order, 0, n, acts, 1e-4, 0.95), reps)  # fmt: skip
            out[f"numba_sweep_{name}"] = min(t, out.get(f"numba_sweep_{name}", np.inf))
    for name in sweeps:
        out[f"us_per_update_{name}"] = out[f"numba_sweep_{name}"] / n * 1e3
    # a whole compiled iteration (step, database update, fused sweep, action), t = 0.09, from
    # a database already at its steady size: 1000 iterations per call
    cap = 16384
    Sd, Ad, Rd = np.zeros((cap, 2)), np.zeros((cap, 1)), np.zeros(cap)
    S2d, Td = np.zeros((cap, 2)), np.zeros(cap, dtype=np.bool_)
    Sd[:n], Ad[:n], Rd[:n], S2d[:n], Td[:n] = S, A, R, S2, T
    env = np.array([-0.5, 0.0, 0.0, 0.0])
    state = {"n": n}

    def compiled_iterations(run: Any) -> None:
        p2 = params.copy()
        state["n"], _u = run(p2, lay.sizes, lay.woff, lay.aoff, Sd.copy(), Ad.copy(), Rd.copy(),
                             S2d.copy(), Td.copy(), n, env.copy(), 1000, 1e-4, 0.95, 0.3, 0.09, 0,
                             J.ORDER_INSERTION)  # fmt: skip

    # the whole iteration, 1000 iterations per call (so the result is per 1000 iterations)
    k = 2 if quick else 5
    out["compiled_iteration"] = per_1000(lambda: compiled_iterations(J.sonql_run), k) / 1000
    out["compiled_iteration_fused"] = (
        per_1000(lambda: compiled_iterations(J.sonql_run_fused), k) / 1000
    )
    for name in KERNELS_SPECIALIZED:
        out[f"compiled_iteration_{name}"] = (
            per_1000(lambda name=name: compiled_iterations(sonql_run_specialized(name)), k) / 1000
        )
    out["compiled_iteration_db"] = int(state["n"])
    # one trial's evaluation work: 500 test + 200 validation greedy episodes of a learnt net
    starts = random_starts(700, np.random.default_rng(9))
    p3 = params.copy()
    J.sonql_run(p3, lay.sizes, lay.woff, lay.aoff, Sd.copy(), Ad.copy(), Rd.copy(),
                S2d.copy(), Td.copy(), n, env.copy(), 3000, 1e-3, 0.95, 0.3, 0.09, 0,
                J.ORDER_INSERTION)  # fmt: skip
    out["eval_700_episodes_packed"] = (
        per_1000(lambda: J.sonql_greedy_steps_packed(p3, lay.sizes, lay.woff, starts), k) / 1000
    )
    greedy_spec = sonql_greedy_steps_specialized()
    out["eval_700_episodes_specialized"] = (
        per_1000(lambda: greedy_spec(p3, lay.woff, starts), k) / 1000
    )
    out["eval_700_episodes_tanh"] = (
        per_1000(lambda: J.sonql_greedy_steps(p3, lay.sizes, lay.woff, lay.aoff, starts), k) / 1000
    )
    agent = SONQL(SONQLConfig((-1.2, -0.07), (0.5, 0.07), (-1.0, 0.0, 1.0), seed=0))
    agent.database = db
    agent.assemble_sample((0.0, 0.0), -1.0)
    out["library_api_step"] = per_1000(
        lambda: agent.step((0.01, 0.001), -1.0), 20 if quick else 100
    )
    out["library_api_learn_step"] = per_1000(lambda: agent.learn_sweep(), reps)
    net = QNetwork(3, (15, 15))
    net.load_flat(params)
    m = min(n, 20)  # time the slow reference on a slice of the database, scaled to n samples
    out["torch_autograd_per_sample"] = (
        per_1000(lambda: torch_sweep(net, S[:m], A[:m], R[:m], S2[:m], T[:m], acts, 1e-4, 0.95), 1)
        * n
        / m
    )
    out["torch_batched_summed_step"] = per_1000(
        lambda: torch_batched_step(net, S, A, R, S2, T, acts, 1e-4, 0.95), 20 if quick else 200
    )
    out["load_average_1min"] = os.getloadavg()[0]
    log(f"timing (s per 1000 iterations, {n} samples): {out}")
    return out


def main(argv: list[str] | None = None) -> int:
    global OUT
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="few trials, few iterations (smoke test)")
    ap.add_argument("--trials", type=int, default=None, help="trials per learning configuration")
    ap.add_argument("--only", default=",".join(SECTIONS), help=f"comma list of {SECTIONS}")
    ap.add_argument("--configs", default="literal,sized,improved", help="SONQL configurations")
    ap.add_argument("--out", type=Path, default=Path("docs/results"), help="output directory")
    ap.add_argument("--tag", default="", help="suffix of the JSON results file")
    ap.add_argument("--seed0", type=int, default=None, help="first SONQL trial seed (default 100)")
    ap.add_argument(
        "--seeds", default=None, help="comma list of SONQL seeds (overrides --trials, --seed0)"
    )
    ap.add_argument("--sizes", default="1,85,150,280", help="ablation database sizes to run")
    ap.add_argument("--jobs", type=int, default=1, help="worker processes for SONQL trials")
    ap.add_argument(
        "--kernel", default=None, choices=("simd", "fused", *KERNELS_SPECIALIZED),
        help="SONQL kernel of every configuration that names none (default: simd)",
    )  # fmt: skip
    args = ap.parse_args(argv)
    OUT = args.out
    OUT.mkdir(parents=True, exist_ok=True)
    quick = args.quick
    trials = args.trials if args.trials is not None else (2 if quick else 10)
    only = set(args.only.split(","))
    starts = random_starts(500, np.random.default_rng(EVAL_SEED))
    valid = random_starts(200, np.random.default_rng(VALID_SEED))
    res: dict[str, Any] = {"quick": quick, "trials": trials, "argv": sys.argv[1:]}
    t_all = time.time()
    path = OUT / f"mountain-car{args.tag}.json"

    def save_partial(section: str, name: str) -> Any:
        def save(summary_: dict[str, Any]) -> None:
            res.setdefault(section, {})[name] = summary_
            res["seconds"] = time.time() - t_all
            path.write_text(json.dumps(res))

        return save

    if "baselines" in only:
        res["baselines"] = run_baselines(starts)
        log(f"baselines: {json.dumps({k: v for k, v in res['baselines'].items()})}")
    if "optimal" in only:
        res["optimal"] = run_optimal(starts, 150 if quick else 1600, 2000 if quick else 200_000)
        log(f"optimal: {res['optimal']['eval_starts']}")
    if "qlearning" in only:
        res["qlearning"] = run_qlearning(starts, trials, 20_000 if quick else 10_000_000)
        log(f"qlearning: {res['qlearning']['final']}")
    iters = 1000 if quick else 20_000
    every = 500 if quick else 1000
    snaps = (2000, 5000, 10000, 20000)
    configs = {
        "literal": dict(density=0.09),
        "sized": dict(density=DENSITY_470),
        "improved": dict(density=DENSITY_470, order="shuffled"),
        "improved_anneal": dict(density=DENSITY_470, order="shuffled", alpha_end=0.0),
        "sized_anneal": dict(density=DENSITY_470, alpha_end=0.0),
        "sized_fused": dict(density=DENSITY_470, kernel="fused"),  # the kernel of the 52 trials
        "literal_fused": dict(density=0.09, kernel="fused"),
        "literal_anneal": dict(density=0.09, alpha_end=0.0),
        # screening of the quality goals (beyond the thesis): a larger α, decayed to 0 over the
        # second half of the run
        "sized_a2_anneal": dict(density=DENSITY_470, alpha=2e-4, alpha_end=0.0),
        "sized_a3_anneal": dict(density=DENSITY_470, alpha=3e-4, alpha_end=0.0),
        "sized_a3": dict(density=DENSITY_470, alpha=3e-4),
        "sized_a3_anneal_v250": dict(
            density=DENSITY_470, alpha=3e-4, alpha_end=0.0, valid_every=250
        ),
        "sized_a5_anneal_v250": dict(
            density=DENSITY_470, alpha=5e-4, alpha_end=0.0, valid_every=250
        ),
        # the improved configuration (beyond the thesis; docs/results/mountain-car.md): the thesis
        # network, γ, ε, sweep order and t = 0.075, with α 5·10⁻⁴ decayed linearly to 0 over the
        # second half, and the network kept that scores best on 200 validation starts (checked
        # every 250 iterations; the 500 test starts are never used to choose)
        "improved_anneal_select": dict(
            density=DENSITY_470, alpha=5e-4, alpha_end=0.0, valid_every=250
        ),
        # screening for "≤ 53 in every trial" (changes to improved_anneal_select, one each)
        "sel_a10": dict(density=DENSITY_470, alpha=1e-3, alpha_end=0.0, valid_every=250),
        "sel_eps_decay": dict(
            density=DENSITY_470, alpha=5e-4, alpha_end=0.0, valid_every=250, epsilon_end=0.05
        ),
        "sel_v1000x100": dict(
            density=DENSITY_470, alpha=5e-4, alpha_end=0.0, valid_every=100, valid_n=1000
        ),
        "sel_bounded": dict(
            density=DENSITY_470, alpha=5e-4, alpha_end=0.0, valid_every=250, init="bounded"
        ),
        "sel_a20": dict(density=DENSITY_470, alpha=2e-3, alpha_end=0.0, valid_every=250),
        "sel_a10_v1000x100": dict(
            density=DENSITY_470, alpha=1e-3, alpha_end=0.0, valid_every=100, valid_n=1000
        ),
        "sel_late_decay": dict(
            density=DENSITY_470, alpha=5e-4, alpha_end=0.0, valid_every=250, decay_from=0.75
        ),
    }
    seeds = None if args.seeds is None else [int(x) for x in args.seeds.split(",")]
    kernel_kw = {} if args.kernel is None else {"kernel": args.kernel}
    if "sonql" in only:
        res["sonql"] = {}
        for i, name in enumerate(args.configs.split(",")):
            # with --seed0 every configuration uses the same seeds (paired comparisons)
            seed0 = 100 * (i + 1) if args.seed0 is None else args.seed0
            res["sonql"][name] = run_sonql_config(
                name, starts, valid, trials, seed0, jobs=args.jobs, seeds=seeds,
                on_trial=save_partial("sonql", name), iters=iters, eval_every=every,
                snaps_at=snaps, **{**kernel_kw, **configs[name]},
            )  # fmt: skip
    if "ablation" in only:
        budget = 10_000 if quick else 8_000_000
        res["ablation"] = {}
        sizes = {int(x) for x in args.sizes.split(",")}
        for size, (density, full_iters) in ABLATION.items():
            if size not in sizes:
                continue
            d_iters = full_iters if not quick else (budget if size == 1 else int(budget / size))
            ev = max(d_iters // (8 if quick else 20), 1)
            ev = max(50, ev // 50 * 50)
            d_iters = max(ev, d_iters // ev * ev)
            res["ablation"][str(size)] = run_sonql_config(
                f"D={size}", starts, valid, trials, (args.seed0 or 5000) + size, jobs=args.jobs,
                on_trial=save_partial("ablation", str(size)), iters=d_iters, eval_every=ev,
                density=density, max_samples=1 if size == 1 else 0,
                chunk=100 if size > 1 else ev, **kernel_kw,
            )  # fmt: skip
    if "timing" in only:
        res["timing"] = run_timing(quick)
    res["seconds"] = time.time() - t_all
    path.write_text(json.dumps(res))
    log(f"wrote {path} ({res['seconds']:.0f} s)")
    return 0


OUT = Path("docs/results")
DENSITY_470 = 0.075  # gives ≈ 470–510 samples (measured; the literal t = 0.09 gives ≈ 330)
# database-size ablation at ≈ 8·10⁶ network updates: size → (t, learning iterations). The
# iterations of D = 85 / 150 / 280 are 8·10⁶ / D (the database fills within a few thousand
# iterations); D = 470 is t = 0.075, whose database is still growing: 19 000 iterations give
# ≈ 8·10⁶ updates (the 20 000-iteration runs give 8.6–8.8·10⁶).
ABLATION = {1: (0.0, 8_000_000), 85: (0.17, 94_000), 150: (0.13, 52_000), 280: (0.095, 28_000),
            470: (DENSITY_470, 19_000)}  # fmt: skip

if __name__ == "__main__":
    raise SystemExit(main())
