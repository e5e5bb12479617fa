"""PNG figures of the mountain-car benchmark (like thesis Fig. 7.15–7.25) from its JSON results.

    python benchmarks/mountain_car_plots.py docs/results/mountain-car.json [more.json ...]

Several JSON files are merged (later files add sections; trials of a SONQL configuration found
in several files are pooled). Figures are written next to the first file.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from scipy import stats

from objects.controllers.sonql.envs import mountain_car_jit as J
from objects.controllers.sonql.envs.mountain_car import P_MAX, P_MIN, V_MAX, V_MIN
from objects.controllers.sonql.network import Layout

# legend names of the benchmark's SONQL configurations (others are shown by their name)
LABELS = {
    "literal": "t 0.09 (thesis, literal t)",
    "sized": "t 0.075 (thesis, ≈ 470 samples)",
    "improved": "t 0.075, shuffled sweep",
    "improved_anneal_select": "α 5e-4→0, selected",
    "sel_a10": "α 1e-3→0, selected",
}


def label(name: str) -> str:
    return LABELS.get(name, name)


PS = np.linspace(P_MIN, P_MAX, 171)
VS = np.linspace(V_MIN, V_MAX, 141)


def ci_band(ax: Any, x: np.ndarray, curves: np.ndarray, label: str) -> None:
    """Mean curve with its 95 % confidence interval over trials (Student t)."""
    m = curves.mean(axis=0)
    n = curves.shape[0]
    h = stats.t.ppf(0.975, n - 1) * curves.std(axis=0, ddof=1) / np.sqrt(n) if n > 1 else 0
    (line,) = ax.plot(x, m, label=f"{label} (n={curves.shape[0]})")
    ax.fill_between(x, m - h, m + h, color=line.get_color(), alpha=0.25)


def reference_lines(ax: Any, res: dict[str, Any]) -> None:
    b = res.get("baselines", {})
    for key, name, style in (("forward", "always forward", ":"), ("sign_v", "a = sign(v)", "-."),
                             ("random_uniform", "uniform random", "--")):  # fmt: skip
        if key in b:
            ax.axhline(b[key]["mean"], ls=style, color="gray", lw=1, label=name)
    if "optimal" in res:
        ax.axhline(res["optimal"]["eval_starts"]["mean"], color="k", lw=1, label="optimal floor")


def curves_of(cfg: dict[str, Any], col: int) -> tuple[np.ndarray, np.ndarray]:
    rows = np.array([t["rows"] for t in cfg["trials"]])  # trials × checks × 5
    return rows[:, :, col].mean(axis=0), rows[:, :, 3]


def fig_effectiveness(res: dict[str, Any], out: Path) -> None:
    fig, axes = plt.subplots(1, 3, figsize=(18, 5))
    ax = axes[0]
    if "qlearning" in res:
        q = res["qlearning"]
        ci_band(ax, np.array(q["iterations"]), np.array(q["curves"]), "Q-learning 180×150")
    ax.set_xscale("log")
    ax.set_title("Q-learning: effectiveness vs learning iterations")
    ax = axes[1]
    for name, cfg in res.get("sonql", {}).items():
        x, c = curves_of(cfg, 0)
        ci_band(ax, x, c, f"SONQL {label(name)}")
    ax.set_title("SONQL: effectiveness vs learning iterations")
    ax = axes[2]
    for name, cfg in res.get("sonql", {}).items():
        x, c = curves_of(cfg, 1)
        ci_band(ax, x, c, f"SONQL {label(name)}")
    for size, cfg in res.get("ablation", {}).items():
        x, c = curves_of(cfg, 1)
        ci_band(ax, x, c, f"ablation D={size}")
    if "qlearning" in res:
        q = res["qlearning"]
        ci_band(ax, np.array(q["iterations"]), np.array(q["curves"]), "Q-learning")
    ax.set_xscale("log")
    ax.set_title("effectiveness vs network (table) updates")
    for ax in axes:
        reference_lines(ax, res)
        ax.set_ylim(40, 200)
        ax.set_ylabel("mean steps to goal (500 greedy episodes)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "mountain-car-effectiveness.png", dpi=110)
    plt.close(fig)
    if "ablation" in res:
        fig, ax = plt.subplots(figsize=(7, 5))
        for size, cfg in res["ablation"].items():
            x, c = curves_of(cfg, 0)
            ci_band(ax, x, c, f"D={size}")
        reference_lines(ax, res)
        ax.set_xscale("log")
        ax.set_ylim(40, 200)
        ax.set_xlabel("learning iterations")
        ax.set_ylabel("mean steps to goal (500 greedy episodes)")
        ax.set_title("database ablation at ≈ 8·10⁶ network updates (mean, 95 % CI)")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "mountain-car-ablation.png", dpi=110)
        plt.close(fig)


def sonql_maps(params: list[float]) -> tuple[np.ndarray, np.ndarray]:
    lay = Layout(3, (15, 15))
    return J.sonql_maps(np.array(params), lay.sizes, lay.woff, lay.aoff, PS, VS)


def fig_policies(res: dict[str, Any], out: Path) -> None:
    rows: list[tuple[str, list[tuple[str, np.ndarray, np.ndarray]]]] = []
    qpath = out / "mountain-car-qlearning-snaps.npz"
    if qpath.exists():
        with np.load(qpath) as data:
            its = sorted({int(k.split("_")[1]) for k in data.files})
            panels = [(f"{i:.0e} it.", data[f"act_{i}"], data[f"val_{i}"]) for i in its]
            rows.append(("Q-learning", panels))
    for name, cfg in res.get("sonql", {}).items():
        snaps = cfg["trials"][0].get("snaps", {})
        if snaps:
            keys = sorted(snaps, key=int)
            panels = [(f"{k} it.", *sonql_maps(snaps[k])) for k in keys]
            rows.append((f"SONQL {label(name)}", panels))
    if not rows:
        return
    cols = max(len(r[1]) for r in rows)
    fig, axes = plt.subplots(len(rows), cols, figsize=(3.2 * cols, 2.8 * len(rows)), squeeze=False)
    for i, (name, panels) in enumerate(rows):
        for j in range(cols):
            ax = axes[i, j]
            if j >= len(panels):
                ax.axis("off")
                continue
            title, act, _ = panels[j]
            ax.imshow(act.T, origin="lower", aspect="auto", cmap="gray", vmin=0, vmax=2,
                      extent=(P_MIN, P_MAX, V_MIN, V_MAX))  # fmt: skip
            ax.set_title(f"{name}: {title}", fontsize=8)
            ax.set_xlabel("position")
            ax.set_ylabel("velocity")
    fig.suptitle("greedy policy (white: forward, gray: none, black: reverse)")
    fig.tight_layout()
    fig.savefig(out / "mountain-car-policy.png", dpi=110)
    plt.close(fig)
    fig = plt.figure(figsize=(6 * len(rows), 5))
    for i, (name, panels) in enumerate(rows):
        title, _, val = panels[-1]
        ax = fig.add_subplot(1, len(rows), i + 1, projection="3d")
        if val.shape == (180, 150):
            p = np.linspace(P_MIN, P_MAX, 180)
            v = np.linspace(V_MIN, V_MAX, 150)
        else:
            p, v = PS, VS
        gp, gv = np.meshgrid(p, v, indexing="ij")
        ax.plot_surface(gp, gv, val, cmap="viridis", linewidth=0)
        ax.invert_zaxis()
        ax.set_title(f"V(s) {name}, {title} (axis inverted)", fontsize=9)
        ax.set_xlabel("position")
        ax.set_ylabel("velocity")
    fig.tight_layout()
    fig.savefig(out / "mountain-car-value.png", dpi=110)
    plt.close(fig)


def main(paths: list[str]) -> int:
    res: dict[str, Any] = {}
    for p in paths:
        part = json.loads(Path(p).read_text())
        for key, val in part.items():
            if key in ("sonql", "ablation") and key in res:
                for name, cfg in val.items():  # same configuration in two files: pool trials
                    if name in res[key]:
                        res[key][name]["trials"].extend(cfg["trials"])
                    else:
                        res[key][name] = cfg
            elif isinstance(val, dict) and isinstance(res.get(key), dict):
                res[key].update(val)
            else:
                res[key] = val
    out = Path(paths[0]).parent
    fig_effectiveness(res, out)
    fig_policies(res, out)
    print(f"figures written to {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
