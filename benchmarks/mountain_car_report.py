"""Merge and summarize mountain-car SONQL results (JSON files of ``benchmarks/mountain_car.py``).

    python benchmarks/mountain_car_report.py merge OUT.json IN.json [IN.json ...]
    python benchmarks/mountain_car_report.py table IN.json [IN.json ...] [--ref FILE[,FILE]:NAME]

``merge`` pools the trials of each SONQL / ablation configuration found in several files (a run
split into several jobs with ``--seed0``/``--seeds``) and recomputes the summaries; a seed found
twice is kept once if both give the same scores, else it is an error. ``table`` prints, per
configuration and for the final and the validation-selected network: trials, mean ± sd, 95 %
confidence interval of the mean (Student t), median, min–max, trials ≤ 53 and ≤ 51.8; with
``--ref``, the mean paired difference (same seed) to the reference configuration ``NAME``
pooled from the given files, with its 95 % interval.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

SECTIONS = ("sonql", "ablation")
THESIS_LINE = 53.0
SIGN_V_LINE = 51.8
SIGN_V_MEASURED = 51.27  # a = sign(v) on the 500 test starts


def _trial_seed(trial: dict[str, Any], index: int, cfg_seed0: int | None) -> int:
    if "seed" in trial:
        return int(trial["seed"])
    if cfg_seed0 is None:
        raise ValueError(f"trial {index} has no seed and its file gives no --seed0")
    return cfg_seed0 + index


def _file_seed0(res: dict[str, Any]) -> int | None:
    argv = res.get("argv", [])
    return int(argv[argv.index("--seed0") + 1]) if "--seed0" in argv else None


def pooled(paths: list[str]) -> dict[str, dict[str, dict[str, Any]]]:
    """section → configuration → {"config", "trials"} pooled over files, trials sorted by seed.

    Trials of files written before trials recorded their seed get ``--seed0 + index``. Files
    may differ in the kernel only (exact kernels retrace each other); each trial records its
    file's kernel ("default": the benchmark default when the file was written).
    """
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for path in paths:
        res = json.loads(Path(path).read_text())
        seed0 = _file_seed0(res)
        for section in SECTIONS:
            for name, cfg in res.get(section, {}).items():
                config = {k: v for k, v in cfg["config"].items() if k != "kernel"}
                kernel = cfg["config"].get("kernel", "default")
                into = out.setdefault(section, {}).setdefault(
                    name, {"config": config, "trials": {}}
                )
                if into["config"] != config:
                    raise ValueError(f"merge of {section}/{name}: {path} has another config")
                off = None if seed0 is None else seed0 + (int(name) if section == "ablation" else 0)
                for i, trial in enumerate(cfg["trials"]):
                    seed = _trial_seed(trial, i, off)
                    if seed in into["trials"]:
                        old = into["trials"][seed]
                        if (old["final"], old["selected"]) != (trial["final"], trial["selected"]):
                            raise ValueError(
                                f"merge of {section}/{name}: seed {seed} twice with different "
                                f"scores ({path})"
                            )
                        continue  # the same trial retraced (e.g. by another exact kernel)
                    into["trials"][seed] = {"kernel": kernel, **trial, "seed": seed}
    for section in out.values():
        for cfg in section.values():
            cfg["trials"] = [cfg["trials"][s] for s in sorted(cfg["trials"])]
    return out


def _summary(x: np.ndarray) -> dict[str, float]:
    return {"mean": float(x.mean()), "sd": float(x.std(ddof=1)) if x.size > 1 else 0.0,
            "min": float(x.min()), "max": float(x.max()), "n": int(x.size)}  # fmt: skip


def merge(out_path: str, paths: list[str]) -> None:
    """Write the pooled configurations of ``paths`` to ``out_path`` with fresh summaries."""
    res: dict[str, Any] = {"merged_from": paths}
    for section, cfgs in pooled(paths).items():
        res[section] = {}
        for name, cfg in cfgs.items():
            trials = cfg["trials"]
            res[section][name] = {
                "config": cfg["config"],
                **{key: _summary(np.array([t[key] for t in trials], dtype=float))
                   for key in ("final", "selected", "ensemble", "db_final", "updates")},
                "seconds_per_trial": float(np.mean([t["seconds"] for t in trials])),
                "trials": trials,
            }  # fmt: skip
    Path(out_path).write_text(json.dumps(res))
    print(f"wrote {out_path}", file=sys.stderr)


def ci95(x: np.ndarray) -> float:
    """Half-width of the 95 % confidence interval of the mean (Student t, n − 1 d.o.f.)."""
    if x.size < 2:
        return float("nan")
    return float(stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size))


def describe(x: np.ndarray) -> str:
    """mean ± sd (95 % CI ± h; median; min–max; ≤ 53; ≤ 51.8; < 51.27) of per-trial scores."""
    sd = x.std(ddof=1) if x.size > 1 else 0.0
    return (f"{x.mean():.2f} ± {sd:.2f} (CI ± {ci95(x):.2f}; median {np.median(x):.2f}; "
            f"{x.min():.2f}–{x.max():.2f}; ≤53: {(x <= THESIS_LINE).sum()}/{x.size}; "
            f"≤51.8: {(x <= SIGN_V_LINE).sum()}; "
            f"<51.27: {(x < SIGN_V_MEASURED).sum()})")  # fmt: skip


def paired(trials: list[dict[str, Any]], ref: list[dict[str, Any]], key: str) -> str:
    """Mean paired difference (trial − reference of the same seed) ± its 95 % interval, and
    how many seeds give exactly the reference's score."""
    by_seed = {t["seed"]: t[key] for t in ref}
    d = np.array([t[key] - by_seed[t["seed"]] for t in trials if t["seed"] in by_seed])
    if d.size == 0:
        return "no common seeds"
    same = int((np.abs(d) < 1e-9).sum())
    return f"Δ {d.mean():+.2f} (CI ± {ci95(d):.2f}, {d.size} seeds, {same} identical)"


def table(paths: list[str], ref: str | None) -> None:
    ref_trials = None
    if ref is not None:
        files, name = ref.rsplit(":", 1)
        ref_trials = pooled(files.split(","))["sonql"][name]["trials"]
    for section, cfgs in pooled(paths).items():
        for name, cfg in cfgs.items():
            trials = cfg["trials"]
            seeds = [t["seed"] for t in trials]
            print(f"{section}/{name}: {len(trials)} trials, seeds {seeds[0]}–{seeds[-1]}, "
                  f"database {np.mean([t['db_final'] for t in trials]):.0f}, "
                  f"updates {np.mean([t['updates'] for t in trials]):.3g}, "
                  f"{np.mean([t['seconds'] for t in trials]):.1f} s/trial, "
                  f"kernel {'/'.join(sorted({t['kernel'] for t in trials}))}")  # fmt: skip
            for key in ("final", "selected", "ensemble"):
                x = np.array([t[key] for t in trials])
                line = f"  {key:8s} {describe(x)}"
                if ref_trials is not None:
                    line += "  " + paired(trials, ref_trials, key)
                print(line)
            worst = sorted(trials, key=lambda t: -t["selected"])[:5]
            print("  worst selected: " + ", ".join(f"{t['seed']}: {t['selected']:.2f}"
                                                   for t in worst))  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("merge", help="pool the trials of several result files")
    m.add_argument("out")
    m.add_argument("inputs", nargs="+")
    t = sub.add_parser("table", help="print the summary of each configuration")
    t.add_argument("inputs", nargs="+")
    t.add_argument("--ref", default=None, help="FILE[,FILE]:NAME of a paired reference")
    args = ap.parse_args(argv)
    if args.cmd == "merge":
        merge(args.out, args.inputs)
    else:
        table(args.inputs, args.ref)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
