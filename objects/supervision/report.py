"""The target-following run's report: summary table (Markdown + JSON) and plots (PNG).

:class:`Sample` is one high-level step as the supervision side sees it: the high-level
controller's published state and, for evaluation only, the simulator's ground truth.
:func:`write_report` turns a run's samples into ``summary.md``, ``summary.json``,
``run.png`` (rewards, trajectory, activations) and ``policy.png`` (learnt policy and V(s)).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from objects.supervision.pursuit import circle_settling
from objects.supervision.thesis_setup import THESIS_ITERATIONS, iterations_to_learn

__all__ = [
    "BEHAVIOURS",
    "Sample",
    "contacts_over_resets",
    "dof_test_results",
    "summarize",
    "timing",
    "write_report",
]

BEHAVIOURS = ("wall_avoidance", "teleoperation", "target_recovery", "target_following")


@dataclass(frozen=True)
class Sample:
    """One recorded step: time [s], phase, rewards, responses (a, surge, yaw), truth [m, rad]."""

    t_s: float
    phase: str
    detected: bool
    f_x: float
    f_y: float
    reward_x: float
    reward_yaw: float
    responses: dict[str, tuple[float, float, float]]
    coordinated: tuple[float, float, float]
    robot_x: float
    robot_y: float
    robot_yaw: float
    target_x: float
    target_y: float
    wall_contacts: int
    fv_x: float = 0.0  # target velocity as the controller saw it [1/s]
    fv_y: float = 0.0
    target_contacts: int = 0  # hull-target contacts so far (evaluation only)
    wall_band_m: tuple[float, float] | None = None  # wall avoidance's (t_min, t_max), if known

    @property
    def target_distance(self) -> float:
        """True distance between robot and target centres [m] (evaluation only)."""
        return math.hypot(self.target_x - self.robot_x, self.target_y - self.robot_y)

    @classmethod
    def of(cls, t_s: float, phase: str, state: Any, world: Any) -> Sample:
        """From a ``HighLevelState`` and a ground-truth ``WorldState``."""

        def triple(r: Any) -> tuple[float, float, float]:
            return (float(r.activation), float(r.surge), float(r.yaw))

        return cls(
            t_s=t_s,
            phase=phase,
            detected=bool(state.target_detected),
            f_x=float(state.f_x),
            f_y=float(state.f_y),
            reward_x=float(state.reward_x),
            reward_yaw=float(state.reward_yaw),
            responses={name: triple(getattr(state, name)) for name in BEHAVIOURS},
            coordinated=triple(state.coordinated),
            robot_x=float(world.pose.x),
            robot_y=float(world.pose.y),
            robot_yaw=float(world.pose.yaw),
            target_x=float(world.target.x),
            target_y=float(world.target.y),
            wall_contacts=int(world.contacts.wall),
            fv_x=float(state.fv_x),
            fv_y=float(state.fv_y),
            target_contacts=int(world.contacts.target),
            wall_band_m=(float(state.wall_t_min), float(state.wall_t_max)),
        )


def _mean(values: list[float]) -> float:
    return float(np.mean(values)) if values else math.nan


def contacts_over_resets(counts: list[int]) -> int:
    """All contacts of a run whose counter starts again at each simulator reset."""
    total = 0
    previous = 0
    for count in counts:
        if count < previous:  # a reset
            total += previous
        previous = count
    return total + previous


def summarize(samples: list[Sample], phase_starts: dict[str, float]) -> dict[str, Any]:
    """Per-phase numbers: iterations, mean rewards, detection, distance to the target, the
    highest wall-avoidance activation, the robot's largest distance from the tank axis and the
    wall-avoidance band at the phase's end (None if not recorded); wall and robot–target
    contacts (counted again from each simulator reset)."""
    phases: dict[str, dict[str, Any]] = {}
    for phase in phase_starts:
        rows = [s for s in samples if s.phase == phase]
        if not rows:
            continue
        last = rows[-20:]
        phases[phase] = {
            "start_s": round(phase_starts[phase], 1),
            "iterations": len(rows),
            "mean_reward_x": round(_mean([s.reward_x for s in rows]), 3),
            "mean_reward_yaw": round(_mean([s.reward_yaw for s in rows]), 3),
            "last20_reward_x": round(_mean([s.reward_x for s in last]), 3),
            "last20_reward_yaw": round(_mean([s.reward_yaw for s in last]), 3),
            "detected": round(_mean([float(s.detected) for s in rows]), 3),
            "mean_distance_m": round(_mean([s.target_distance for s in rows]), 3),
            "max_wall_activation": round(
                max(s.responses.get("wall_avoidance", (0.0,))[0] for s in rows), 3
            ),
            "max_radius_m": round(max(math.hypot(s.robot_x, s.robot_y) for s in rows), 3),
            "wall_band_m": rows[-1].wall_band_m,
        }
    return {
        "iterations": len(samples),
        "duration_s": round(samples[-1].t_s, 1) if samples else 0.0,
        "wall_contacts": contacts_over_resets([s.wall_contacts for s in samples]),
        "target_contacts": contacts_over_resets([s.target_contacts for s in samples]),
        "phases": phases,
    }


def phase_settling(
    samples: list[Sample], circle_radius_m: float, phase: str = "following"
) -> dict[str, float | None] | None:
    """Where the follower of ``phase`` (the target on its circle) went
    (:func:`objects.supervision.pursuit.circle_settling`); None without that phase."""
    rows = [s for s in samples if s.phase == phase]
    if not rows:
        return None
    return {
        **circle_settling(
            [(s.robot_x, s.robot_y) for s in rows],
            [s.robot_yaw for s in rows],
            [s.target_distance for s in rows],
            circle_radius_m,
        ),
        "circle_radius_m": circle_radius_m,
    }


def _circle_line(circle: dict[str, float | None]) -> str:
    slip, settled = circle["outward_slip_deg"], circle["settled_radius_m"]
    settles = "none exists" if settled is None else f"{settled:.2f} m from the tank axis"
    return (
        f"\nThe circle ({circle['circle_radius_m']} m, following): outward slip of the hull"
        f" {'—' if slip is None else f'{slip:+.1f}°'}; the settled circle for it {settles}"
        f" (objects/supervision/pursuit.py); reached {circle['reached_radius_m']:.2f} m over"
        " the phase's last fifth.\n"
    )


def dof_test_results(
    samples: list[Sample], held_s: dict[str, float], threshold: float = 0.9
) -> dict[str, dict[str, Any]]:
    """Per DOF of the ``dof_tests`` plan (phases ``learning_D``, ``greedy_D``, ``teleop_D``):
    iterations to the criterion (:func:`~.thesis_setup.iterations_to_learn`; None: not reached),
    whether that is at or below the thesis's, the mean reward of the learning phase's last 100
    iterations and of the greedy test, and the iterations after the teleoperation command
    (held ``held_s[D]`` s) was released until r = 1 again (None: not within the phase; the step
    that releases it is not counted); and the learning phase's rewards, one per iteration."""

    def rewards(dof: str, rows: list[Sample]) -> list[float]:
        return [s.reward_x if dof == "x" else s.reward_yaw for s in rows]

    def phase(name: str) -> list[Sample]:
        return [s for s in samples if s.phase == name]

    out: dict[str, dict[str, Any]] = {}
    for dof in held_s:
        learning = rewards(dof, phase(f"learning_{dof}"))
        if not learning:
            continue
        iterations = iterations_to_learn(learning, threshold)
        teleop = phase(f"teleop_{dof}")
        released = [s for s in teleop if s.t_s - teleop[0].t_s >= held_s[dof]][1:]
        back = next((i + 1 for i, r in enumerate(rewards(dof, released)) if r == 1.0), None)
        out[dof] = {
            "learning_iterations": len(learning),
            "iterations_to_criterion": iterations,
            "at_or_below_thesis": iterations is not None and iterations <= THESIS_ITERATIONS[dof],
            "thesis_iterations": THESIS_ITERATIONS[dof],
            "learning_last100_mean": round(_mean(learning[-100:]), 3),
            "greedy_mean": round(_mean(rewards(dof, phase(f"greedy_{dof}"))), 3),
            "teleop_return_iterations": back,
            "learning_rewards": learning,
        }
    return out


def _dof_tests_table(tests: dict[str, dict[str, Any]]) -> str:
    head = (
        "| DOF | iterations to last-20 mean ≥ 0.9 (thesis) | learning last-100 | greedy mean"
        " | teleoperation: back to r = 1 after [it.] |\n|---|---|---|---|---|\n"
    )
    return head + "".join(
        f"| {dof} | {_fmt(t['iterations_to_criterion'])} of {t['learning_iterations']}"
        f" ({t['thesis_iterations']}) | {t['learning_last100_mean']:+.2f} |"
        f" {t['greedy_mean']:+.2f} | {_fmt(t['teleop_return_iterations'])} |\n"
        for dof, t in tests.items()
    )


def _fmt(value: int | None) -> str:
    return "—" if value is None else str(value)


def _table(summary: dict[str, Any]) -> str:
    head = (
        "| phase | start [s] | iterations | mean r_x | mean r_yaw | last-20 r_x | last-20 r_yaw"
        " | detected | robot–target [m] | wall avoidance max a | robot from the axis max [m]"
        " | wall band [m] |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    rows = "".join(
        f"| {name} | {p['start_s']} | {p['iterations']} | {p['mean_reward_x']:+.2f} |"
        f" {p['mean_reward_yaw']:+.2f} | {p['last20_reward_x']:+.2f} |"
        f" {p['last20_reward_yaw']:+.2f} | {p['detected']:.2f} | {p['mean_distance_m']:.2f} |"
        f" {p['max_wall_activation']:.2f} | {p['max_radius_m']:.2f} | {_band(p['wall_band_m'])} |\n"
        for name, p in summary["phases"].items()
    )
    return head + rows


def _band(band_m: tuple[float, float] | None) -> str:
    return "—" if band_m is None else f"{band_m[0]:.2f}–{band_m[1]:.2f}"


def timing(statuses: dict[str, dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Per object, from its ``status`` meta-service: period, steps, overruns, missed periods,
    execution mean / p99 / max and start lateness p99 / max [ms] of its periodic thread."""
    out: dict[str, dict[str, float]] = {}
    for name, st in statuses.items():
        ex, late = st.get("execution") or {}, st.get("lateness") or {}
        out[name] = {
            "period_ms": round(1e3 * float(st.get("period_s") or 0.0), 1),
            "steps": int(st.get("steps") or 0),
            "overruns": int(st.get("overruns") or 0),
            "missed_periods": int(st.get("missed_periods") or 0),
            "exec_mean_ms": round(1e3 * float(ex.get("mean_s") or 0.0), 2),
            "exec_p99_ms": round(1e3 * float(ex.get("p99_s") or 0.0), 2),
            "exec_max_ms": round(1e3 * float(ex.get("max_s") or 0.0), 2),
            "late_p99_ms": round(1e3 * float(late.get("p99_s") or 0.0), 2),
            "late_max_ms": round(1e3 * float(late.get("max_s") or 0.0), 2),
            "requests": int(st.get("requests") or 0),
            "request_p99_ms": round(
                1e3 * float((st.get("request_latency") or {}).get("p99_s") or 0.0), 2
            ),
        }
    return out


def _timing_table(rows: dict[str, dict[str, float]]) -> str:
    head = (
        "| object | period [ms] | steps | overruns | exec mean / p99 / max [ms]"
        " | start late p99 / max [ms] | requests | request p99 [ms] |\n"
        "|---|---|---|---|---|---|---|---|\n"
    )
    return head + "".join(
        f"| {n} | {r['period_ms']:g} | {r['steps']} | {r['overruns']} |"
        f" {r['exec_mean_ms']:.1f} / {r['exec_p99_ms']:.1f} / {r['exec_max_ms']:.1f} |"
        f" {r['late_p99_ms']:.1f} / {r['late_max_ms']:.1f} | {r['requests']} |"
        f" {r['request_p99_ms']:.1f} |\n"
        for n, r in rows.items()
    )


def write_report(
    directory: Path,
    samples: list[Sample],
    phase_starts: dict[str, float],
    maps: dict[str, tuple[list[float], list[float]]],
    *,
    wall_s: float = math.nan,
    errors: list[str] | None = None,
    extra: dict[str, Any] | None = None,
    objects: dict[str, dict[str, Any]] | None = None,
    circle_radius_m: float | None = None,
) -> str:
    """Write summary.md / summary.json / run.png / policy.png; return the Markdown summary.

    ``objects``: the runtime status of each object (its ``status`` meta-service), summarized
    as the periodic threads' timing table; ``circle_radius_m``: the target's circle in the
    ``following`` phase, for :func:`phase_settling`."""
    directory.mkdir(parents=True, exist_ok=True)
    summary = summarize(samples, phase_starts)
    summary["wall_clock_s"] = round(wall_s, 1)
    summary["errors"] = (errors or [])[:20]
    summary["timing"] = timing(objects or {})
    summary.update(extra or {})
    circle = None if circle_radius_m is None else phase_settling(samples, circle_radius_m)
    if circle is not None:
        summary["circle"] = circle
    text = (
        f"# Target-following run\n\n{summary['iterations']} high-level steps over"
        f" {summary['duration_s']} s (o2ca2 clock; {summary['wall_clock_s']} s wall clock);"
        f" wall contacts: {summary['wall_contacts']}; robot–target contacts:"
        f" {summary['target_contacts']}.\n\n{_table(summary)}"
    )
    if circle is not None:
        text += _circle_line(circle)
    if summary.get("dof_tests"):
        text += "\nLearning tests (thesis §7.1.2, each DOF on its own):\n\n"
        text += _dof_tests_table(summary["dof_tests"])
    if summary["timing"]:
        text += "\nPeriodic threads (runtime status at the end of the run):\n\n"
        text += _timing_table(summary["timing"])
    if summary["errors"]:
        text += "\nErrors:\n" + "".join(f"- {e}\n" for e in summary["errors"])
    (directory / "summary.md").write_text(text)
    (directory / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    (directory / "samples.json").write_text(json.dumps([asdict(s) for s in samples]) + "\n")
    if samples:
        from objects.supervision.plots import plot_policy_maps, plot_run

        plot_run(samples, phase_starts, directory / "run.png")
        if maps:
            plot_policy_maps(maps, directory / "policy.png")
    return text
