"""The experiments of thesis §7.1.2–7.1.3 on the in-process closed loop (:mod:`.closed_loop`).

* :func:`learn_dof` — one DOF learning from the thesis's start (robot at the tank centre facing a
  static target placed next to the wall, x = 2.1 m); the other DOF's action is 0 (the thesis learnt
  and tested each DOF on its own, Fig. 7.4 and 7.7). Then a greedy test (ε = 0) and the
  teleoperation test: the operator drives the robot away, releases, and the behaviour must reach
  the maximum reward again.
* :func:`approach_from_start` — both learnt DOFs from the learning's start (the far end of the
  X DOF: the target 2.1 m away).
* :func:`follow_circle` — task achievement (Fig. 7.11–7.12): both learnt DOFs, learning goes on
  (ε = :data:`~.thesis_setup.TASK_EPSILON`); from the learnt distance, the target moves on a
  circle about the tank axis.
* :func:`push_to_wall` — coordination (Fig. 7.13): the target is pushed towards the robot, which
  backs off until wall avoidance stops it between target and wall (learning as
  :data:`~.thesis_setup.PUSH_LEARNING`).
* :func:`loaded_run` — a learner loaded from a file instead of learnt (e.g. a deployed run's
  ``report/learnt_x.npz``), for the task functions above.

Start, tests and convergence criterion (:func:`~.thesis_setup.iterations_to_learn`: the first
iteration at which the mean of the last 20 rewards reaches 0.9 — "near 1" — during learning, with
ε = 0.3) are :mod:`.thesis_setup`'s, shared with the deployed scenario.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from objects.supervision.closed_loop import ClosedLoop, LoopConfig, StepRecord
from objects.supervision.thesis_setup import (
    CIRCLE_RADIUS_M,
    CIRCLE_SPEED_MPS,
    FAR_END_STATE,
    FOLLOW_ROBOT_START,
    FOLLOW_TARGET_START_M,
    PUSH_LEARNING,
    PUSH_ROBOT_START,
    PUSH_TARGET_END_M,
    PUSH_TARGET_START_M,
    START_YAW_RAD,
    TARGET_NEAR_WALL_M,
    TASK_EPSILON,
    TASK_WALL_BAND_M,
    TELEOP,
    greedy_surge,
    iterations_to_learn,
    move_out_s,
)

__all__ = [
    "DofRun",
    "approach_from_start",
    "follow_circle",
    "iterations_to_learn",
    "learn_dof",
    "loaded_run",
    "push_to_wall",
]


@dataclass
class DofRun:
    """One learning run of one DOF: rewards by iteration and the test phases."""

    dof: str
    seed: int
    rewards: list[float]  # learning phase, one per iteration (0.3 s)
    iterations: int | None  # to the criterion, None if never reached
    greedy_mean: float  # mean reward of the greedy test
    teleop_return_steps: int | None  # iterations after release until r = 1 again
    teleop_rewards: list[float]  # rewards of the teleoperation test (drive away, release)
    loop: ClosedLoop
    # X: the learner's greedy surge at FAR_END_STATE as the operator released the robot
    released_far_end_surge: float | None = None


def _config(
    seed: int,
    start: tuple[float, ...],
    latency: Mapping[str, float] | None,
    layer: Mapping[str, float] | None,
    vision: bool = False,
) -> LoopConfig:
    return LoopConfig(
        seed=seed,
        vision=vision,
        start=start,  # type: ignore[arg-type]
        layer=dict(layer or {}),
        **dict(latency or {}),  # type: ignore[arg-type]
    )


def _task_layer(
    layer: Mapping[str, float] | None, wall_band_m: tuple[float, float] | None
) -> dict[str, float]:
    """``layer``'s overrides with the task's wall band (t_min, t_max [m]; None: the layer's)."""
    if wall_band_m is None:
        return dict(layer or {})
    return {**(layer or {}), "wall_t_min_m": wall_band_m[0], "wall_t_max_m": wall_band_m[1]}


def _reward(record: StepRecord, dof: str) -> float:
    return record.reward_x if dof == "x" else record.reward_yaw


def _greedy(loop: ClosedLoop, on: bool) -> None:
    _configure_learners(loop, 0.0 if on else loop.config.sonql.get("epsilon", 0.3))


def _configure_learners(loop: ClosedLoop, epsilon: float, learning: bool = True) -> None:
    """Both learners at ε ``epsilon``, learning on or off."""
    for learner in loop.learners.values():
        p = learner.get_parameters()
        learner.set_parameters(p.model_copy(update={"epsilon": epsilon, "learning": learning}))


def _task_loop(
    x_run: DofRun,
    yaw_run: DofRun,
    config: LoopConfig,
    epsilon: float,
    learning: bool = True,
) -> ClosedLoop:
    """A closed loop with both learnt learners (their episode forgotten) at ε ``epsilon``,
    learning on or off."""
    loop = ClosedLoop(config)
    loop.learners["x"] = x_run.loop.learners["x"]
    loop.learners["yaw"] = yaw_run.loop.learners["yaw"]
    for learner in loop.learners.values():
        learner.forget_episode()
    _configure_learners(loop, epsilon, learning)
    return loop


def learn_dof(
    dof: str,
    seed: int,
    iterations: int = 500,
    greedy_steps: int = 60,
    teleop: bool = True,
    sonql: dict[str, float] | None = None,
    yaw_from: DofRun | None = None,
    latency: Mapping[str, float] | None = None,
    layer: Mapping[str, float] | None = None,
    vision: bool = False,
    tracker: Mapping[str, object] | None = None,
) -> DofRun:
    """Learn ``dof`` ("x" or "yaw") for ``iterations``; greedy test; teleoperation test.

    ``yaw_from``: a yaw run whose learner also acts (and keeps learning) while X learns, as in
    the main job (yaw is learnt first); without it the other DOF's action is 0. ``latency``:
    :class:`LoopConfig` latency fields (e.g. :data:`~.closed_loop.DEPLOYED_LATENCY`); ``layer``:
    :class:`~objects.controllers.behaviour_layer.LayerConfig` overrides; ``vision``: render the
    forward camera's frames for the real tracker instead of projecting the target; ``tracker``:
    :class:`~objects.sensors.target_tracking.tracker.TrackerConfig` overrides."""
    start = (0.0, 0.0, 0.6, 0.0, 0.0, START_YAW_RAD[dof])
    dofs = (dof, "yaw") if yaw_from is not None and dof == "x" else (dof,)
    config = LoopConfig(
        seed=seed,
        start=start,
        vision=vision,
        dofs=dofs,
        sonql=dict(sonql or {}),
        layer=dict(layer or {}),
        tracker=dict(tracker or {}),
        **dict(latency or {}),  # type: ignore[arg-type]
    )
    loop = ClosedLoop(config)
    if yaw_from is not None:
        loop.learners["yaw"] = yaw_from.loop.learners["yaw"]
        loop.learners["yaw"].forget_episode()
    x, y, z = TARGET_NEAR_WALL_M
    loop.sim.set_scenario("static", x=x, y=y, z=z)
    records = loop.run_steps(iterations)
    rewards = [_reward(r, dof) for r in records]
    _greedy(loop, True)
    greedy = loop.run_steps(greedy_steps)
    back: int | None = None
    released: float | None = None
    teleop_rewards: list[float] = []
    if teleop:
        surge, yaw, duration = TELEOP[dof]
        for _ in range(round(duration / 0.3)):
            loop.teleoperate(surge, yaw)
            teleop_rewards += [_reward(r, dof) for r in loop.run_steps(1)]
        loop.layer.teleoperation.command(0.0, 0.0, loop.sim.time_s, active=False)
        if dof == "x":
            released = greedy_surge(loop.learners["x"], FAR_END_STATE)
        after = [_reward(r, dof) for r in loop.run_steps(60)]
        teleop_rewards += after
        back = next((i + 1 for i, r in enumerate(after) if r == 1.0), None)
    _greedy(loop, False)
    return DofRun(
        dof=dof,
        seed=seed,
        rewards=rewards,
        iterations=iterations_to_learn(rewards),
        greedy_mean=float(np.mean([_reward(r, dof) for r in greedy])),
        teleop_return_steps=back,
        teleop_rewards=teleop_rewards,
        loop=loop,
        released_far_end_surge=released,
    )


def loaded_run(dof: str, path: str | Path, seed: int) -> DofRun:
    """A :class:`DofRun` whose ``dof`` learner is loaded from ``path`` (written by
    :meth:`SonqlBehaviour.save`, as the deployed scenario's ``report/learnt_{dof}.npz``) instead
    of learnt: it has no learning records, only the learner the task functions take."""
    if dof not in START_YAW_RAD:
        raise ValueError(f"loaded_run: dof must be one of {sorted(START_YAW_RAD)}, got {dof!r}")
    loop = ClosedLoop(LoopConfig(seed=seed, vision=False, dofs=(dof,)))
    loop.learners[dof].load(str(path))
    return DofRun(
        dof=dof,
        seed=seed,
        rewards=[],
        iterations=None,
        greedy_mean=float("nan"),
        teleop_return_steps=None,
        teleop_rewards=[],
        loop=loop,
    )


def approach_from_start(
    x_run: DofRun,
    yaw_run: DofRun,
    seed: int,
    duration_s: float = 30.0,
    latency: Mapping[str, float] | None = None,
    layer: Mapping[str, float] | None = None,
    epsilon: float = TASK_EPSILON,
) -> ClosedLoop:
    """Both learnt DOFs from the learning's start (robot at the centre facing the static target
    next to the wall, 2.1 m away): a greedy X policy that backs off from a far target (the far
    end) keeps the robot away."""
    start = (0.0, 0.0, 0.6, 0.0, 0.0, START_YAW_RAD["x"])
    loop = _task_loop(x_run, yaw_run, _config(seed, start, latency, layer), epsilon)
    x, y, z = TARGET_NEAR_WALL_M
    loop.sim.set_scenario("static", x=x, y=y, z=z)
    loop.run_steps(round(duration_s / 0.3))
    return loop


def follow_circle(
    x_run: DofRun,
    yaw_run: DofRun,
    seed: int,
    duration_s: float = 120.0,
    radius_m: float = CIRCLE_RADIUS_M,
    speed_m_s: float = CIRCLE_SPEED_MPS,
    latency: Mapping[str, float] | None = None,
    layer: Mapping[str, float] | None = None,
    epsilon: float = TASK_EPSILON,
    present_s: float = 10.0,
    vision: bool = False,
    wall_band_m: tuple[float, float] | None = TASK_WALL_BAND_M,
) -> ClosedLoop:
    """Both learnt DOFs follow a target moving on a circle (at ε ``epsilon``),
    as the deployed scenario's ``presenting`` and ``following``: the robot at the tank centre
    with the target at the learnt distance in front of it for ``present_s``, the target moved to
    the circle's start, then ``duration_s`` on the circle (the records hold all three).
    ``vision``: render the forward camera's frames for the real tracker, as deployed;
    ``wall_band_m``: wall avoidance's (t_min, t_max) [m] in the task (None: ``layer``'s)."""
    x, y, z, yaw = FOLLOW_ROBOT_START
    config = _config(
        seed, (x, y, z, 0.0, 0.0, yaw), latency, _task_layer(layer, wall_band_m), vision
    )
    loop = _task_loop(x_run, yaw_run, config, epsilon)
    x, y, z = FOLLOW_TARGET_START_M
    loop.sim.set_scenario("static", x=x, y=y, z=z)
    loop.run_steps(round(present_s / 0.3))
    loop.sim.set_scenario("moved", x=radius_m, y=0.0, z=z, speed=speed_m_s)
    loop.run_steps(round(move_out_s(radius_m, speed_m_s) / 0.3))
    loop.sim.set_scenario("circle", radius=radius_m, depth=z, speed=speed_m_s)
    loop.run_steps(round(duration_s / 0.3))
    return loop


def push_to_wall(
    x_run: DofRun,
    yaw_run: DofRun,
    seed: int,
    duration_s: float = 60.0,
    speed_m_s: float = 0.05,
    latency: Mapping[str, float] | None = None,
    layer: Mapping[str, float] | None = None,
    epsilon: float = TASK_EPSILON,
    wall_band_m: tuple[float, float] | None = TASK_WALL_BAND_M,
) -> ClosedLoop:
    """The target, followed at the learnt distance, is pushed towards the robot, whose back is to
    the wall (robot at x = -1.2 m facing +x): wall avoidance must stop it before the wall.
    ``wall_band_m``: as :func:`follow_circle`'s."""
    x, y, z, yaw = PUSH_ROBOT_START
    config = _config(seed, (x, y, z, 0.0, 0.0, yaw), latency, _task_layer(layer, wall_band_m))
    loop = _task_loop(x_run, yaw_run, config, epsilon, PUSH_LEARNING)
    x, y, z = PUSH_TARGET_START_M
    loop.sim.set_scenario("static", x=x, y=y, z=z)
    loop.run_steps(round(10.0 / 0.3))  # settle at the learnt distance
    x, y, z = PUSH_TARGET_END_M
    loop.sim.set_scenario("moved", x=x, y=y, z=z, speed=speed_m_s)
    loop.run_steps(round(duration_s / 0.3))
    return loop
