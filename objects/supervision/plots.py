"""Plots of the target-following task (thesis Fig. 7.4–7.13), matplotlib on the Agg backend.

* :func:`plot_run` — mean of the last 20 rewards per DOF over time with the phases, the
  trajectory of robot and target seen from above (ground truth), every behaviour's activation
  and the coordinated surge and yaw (Fig. 7.11–7.12);
* :func:`plot_policy_maps` — greedy action and V(s) over (position, velocity) for each DOF
  (Fig. 7.5–7.6, 7.8–7.9);
* :func:`plot_convergence` — mean of the last 20 rewards of several attempts and their average
  (Fig. 7.10).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["plot_convergence", "plot_policy_maps", "plot_run"]

_BEHAVIOURS = ("wall_avoidance", "teleoperation", "target_recovery", "target_following")
_COLOURS = dict(zip(_BEHAVIOURS, ("tab:red", "tab:purple", "tab:orange", "tab:green"), strict=True))


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def running_mean_20(values: Sequence[float]) -> np.ndarray:
    """Mean of the last (up to) 20 values, per index."""
    r = np.asarray(values, dtype=float)
    c = np.concatenate([[0.0], np.cumsum(r)])
    n = np.arange(1, len(r) + 1)
    lo = np.maximum(0, n - 20)
    return (c[n] - c[lo]) / (n - lo)


def plot_run(samples: Sequence[Any], phase_starts: dict[str, float], path: Path) -> None:
    """Rewards, activations, each behaviour's surge and yaw action with the coordinated response
    (Fig. 7.12), and the trajectory (Fig. 7.11) of one run (samples: :class:`.report.Sample`-like
    records)."""
    plt = _plt()
    t = np.array([s.t_s for s in samples])
    fig = plt.figure(figsize=(13, 11))
    grid = fig.add_gridspec(4, 2, width_ratios=(1.6, 1.0))
    ax_r = fig.add_subplot(grid[0, 0])
    ax_r.plot(t, running_mean_20([s.reward_x for s in samples]), label="X DOF")
    ax_r.plot(t, running_mean_20([s.reward_yaw for s in samples]), label="yaw DOF")
    for name, start in phase_starts.items():
        ax_r.axvline(start, color="grey", lw=0.6)
        ax_r.text(start, -1.05, f" {name}", fontsize=7, rotation=90, va="bottom")
    ax_r.set_ylim(-1.1, 1.1)
    ax_r.set_ylabel("mean of last 20 rewards")
    ax_r.legend(loc="upper right", fontsize=8)
    ax_a = fig.add_subplot(grid[1, 0], sharex=ax_r)
    for name in _BEHAVIOURS:
        ax_a.plot(t, [s.responses[name][0] for s in samples], label=name, color=_COLOURS[name])
    ax_a.set_ylabel("activation")
    ax_a.legend(loc="upper right", fontsize=7, ncol=2)
    for row, (axis, dof) in enumerate(((1, "surge"), (2, "yaw")), start=2):
        ax = fig.add_subplot(grid[row, 0], sharex=ax_r)
        for name in _BEHAVIOURS:
            active = [
                s.responses[name][axis] if s.responses[name][0] > 0 else math.nan for s in samples
            ]  # a behaviour's action is drawn while it is active
            ax.plot(t, active, lw=0.7, color=_COLOURS[name], label=name)
        ax.plot(t, [s.coordinated[axis] for s in samples], color="k", lw=1.0, label="coordinated")
        ax.set_ylim(-1.1, 1.1)
        ax.set_ylabel(f"{dof} action")
        ax.legend(loc="upper right", fontsize=7, ncol=3)
    ax.set_xlabel("time [s]")
    ax_t = fig.add_subplot(grid[:, 1])
    theta = np.linspace(0.0, 2.0 * math.pi, 200)
    ax_t.plot(2.25 * np.cos(theta), 2.25 * np.sin(theta), color="k", lw=1)
    ax_t.plot(1.75 * np.cos(theta), 1.75 * np.sin(theta), color="tab:red", lw=0.5, ls=":")
    for who, colour in (("robot", "tab:blue"), ("target", "tab:orange")):
        x, y = _broken_at_jumps(
            [getattr(s, f"{who}_x") for s in samples], [getattr(s, f"{who}_y") for s in samples]
        )
        ax_t.plot(x, y, lw=0.8, color=colour, label=who)
        ax_t.plot(x[:1], y[:1], "o", ms=4, color=colour)  # where it started
    ax_t.set_aspect("equal")
    ax_t.set_xlim(-2.4, 2.4)
    ax_t.set_ylim(-2.4, 2.4)
    ax_t.set_xlabel("x [m] (ground truth)")
    ax_t.set_ylabel("y [m]")
    ax_t.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _broken_at_jumps(
    x: Sequence[float], y: Sequence[float], jump_m: float = 0.3
) -> tuple[np.ndarray, np.ndarray]:
    """The path with a gap (NaN) wherever it jumps more than ``jump_m`` in one step (a reset
    puts the robot or the target elsewhere): no line is drawn across the tank there."""
    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    jumps = np.flatnonzero(np.hypot(np.diff(xs), np.diff(ys)) > jump_m) + 1
    return np.insert(xs, jumps, math.nan), np.insert(ys, jumps, math.nan)


def plot_policy_maps(
    maps: dict[str, tuple[Sequence[float], Sequence[float]]],
    path: Path,
    extent: tuple[float, float, float, float] = (-1.0, 1.0, -1.0, 1.0),
) -> None:
    """Greedy action and V(s) of each DOF on a square (position × velocity) grid."""
    plt = _plt()
    fig, axes = plt.subplots(len(maps), 2, figsize=(10, 4.2 * len(maps)), squeeze=False)
    labels = {"x": ("f_x", "fv_x", "v_f,x"), "yaw": ("f_y", "fv_y", "v_f,yaw")}
    for row, (dof, (actions, values)) in enumerate(maps.items()):
        n = round(math.sqrt(len(actions)))
        a = np.asarray(actions).reshape(n, n).T  # rows: velocity, columns: position
        v = np.asarray(values).reshape(n, n).T
        pos, vel, act = labels.get(dof, ("position", "velocity", "action"))
        im = axes[row, 0].imshow(a, origin="lower", extent=extent, cmap="coolwarm", vmin=-1, vmax=1)
        axes[row, 0].set_title(f"{dof} DOF: greedy action {act}")
        fig.colorbar(im, ax=axes[row, 0])
        im = axes[row, 1].imshow(v, origin="lower", extent=extent, cmap="viridis")
        axes[row, 1].set_title(f"{dof} DOF: V(s) = max_a Q(s, a)")
        fig.colorbar(im, ax=axes[row, 1])
        for ax in axes[row]:
            ax.set_xlabel(pos)
            ax.set_ylabel(vel)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_convergence(attempts: Sequence[Sequence[float]], path: Path, title: str) -> None:
    """Mean of the last 20 rewards of each attempt (by iteration) and their average."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 4.5))
    curves = [running_mean_20(r) for r in attempts]
    for i, c in enumerate(curves):
        ax.plot(np.arange(1, len(c) + 1), c, lw=0.8, alpha=0.7, label=f"attempt {i + 1}")
    n = min(len(c) for c in curves)
    ax.plot(np.arange(1, n + 1), np.mean([c[:n] for c in curves], axis=0), "k", lw=2, label="mean")
    ax.set_ylim(-1.05, 1.05)
    ax.set_xlabel("learning iteration (0.3 s)")
    ax.set_ylabel("mean of last 20 rewards")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=2, loc="lower right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
