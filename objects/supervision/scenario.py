"""The headless main job's fixed scenario, as an o2ca2 object on the supervision computer.

It drives the deployed URIS system like the thesis's operator drove the real one (§7.1.2–7.1.3),
one phase after another on the o2ca2 clock (so a deployment time scale applies). First the
learning experiments of Fig. 7.4 and 7.7, each DOF on its own, as the fast mode's
:func:`~.experiments.learn_dof` runs them (start, tests and criterion from :mod:`.thesis_setup`):

1. ``starting`` — simulator reset (robot at the tank centre facing the target), the target
   static next to the wall (x = 2.1 m), the controller disabled and the low-level controller's
   thrusters off (the robot waits, still: with the low-level velocity loop on, the jump of the
   reset turned it 1–6° before learning began) for ``settle_s`` (localization and tracking lock);
2. ``learning_x`` — both SONQL learners reset, both controllers enabled; only the X DOF of target
   following acts (the yaw DOF's action is 0): the X learner learns online for ``learning_x_s``;
3. ``greedy_x`` — the X learner's ε = 0 (learning goes on) for ``greedy_s``;
4. ``teleop_x`` — still greedy, the operator drives the robot full astern for 4 s and releases
   it (the X learner is saved then, ``released_x.npz``: the policy the return uses); the
   behaviour must bring it back to the maximum reward within ``return_s``;
5. ``resetting`` — controllers off, the X learner's ε back, the robot back at the centre with the
   target 20° to starboard, the yaw learner reset, only the yaw DOF on, held still for
   ``settle_s`` as the task's placements are (7., below): the X learner, which goes on learning
   through the yaw test, never sees the placement's jump;
6. ``learning_yaw``, ``greedy_yaw``, ``teleop_yaw`` — the same for the yaw DOF (X action 0;
   the teleoperation command is a full turn for 1.5 s; ``released_yaw.npz``);

then, in the ``"main"`` plan (the main job; ``plan="dof_tests"`` ends here, with the report):

7. ``presenting`` and ``following`` — what each learner learnt is saved to ``report_dir``
   (``learnt_x.npz``, ``learnt_yaw.npz``); both DOFs act, both learners exploit it (ε =
   :data:`~.thesis_setup.TASK_EPSILON` to the end of the push; learning goes on, until the push: 8.,
   where they are saved again, ``push_x.npz``, ``push_yaw.npz``); the robot is put back at the tank
   centre facing +x with the target at the learnt distance in front of it
   (:data:`~.thesis_setup.FOLLOW_TARGET_START_M`) and held still for ``settle_s`` (target following
   and the thrusters off, then each learner starts a new episode: the placement is a jump the
   learners must not see); wall avoidance takes the task's band (``task_wall_band_m``,
   :data:`~.thesis_setup.TASK_WALL_BAND_M`, until the report is written, when the controller's own
   is set back; None keeps the controller's); after ``present_s`` more the target is moved (by hand,
   as in the thesis) to the circle's start (``circle_radius_m``, 0); ``following`` then begins: the
   target goes round the tank axis on that circle at ``circle_speed_m_s`` for ``following_s`` (Fig.
   7.11–7.12); the robot follows it;
8. ``approaching`` and ``pushing`` — coordination (Fig. 7.13), the learners learning on or off
   as ``push_learning`` (:data:`~.thesis_setup.PUSH_LEARNING`: off; on again at the report): the
   robot is put back to the wall (x = −1.2 m, facing +x, over a coded mark so that the
   localization finds itself again) with the target 0.95 m ahead of it, held still for
   ``settle_s`` as above, and follows it for ``approach_s``; then the target is pushed towards
   the robot (to x = −1.0 m at ``push_speed_m_s``) for ``push_s``: wall avoidance must stop the
   robot between target and wall;
9. ``report``.

The report adds, per DOF, the iterations to the criterion (mean of the last 20 rewards ≥ 0.9),
the greedy mean and the iterations after the release until r = 1 again
(:func:`~.report.dof_test_results`).

``report`` — plots and a summary table are written to ``report_dir`` (with the runtime status of
every object in ``objects``: steps, overruns, execution and lateness of its periodic thread), in a
thread of its own so the periodic step stays short; the object then stops, which ends its process
and, in a headless launch, the whole launch.

Every step it records the high-level controller's published state (responses, rewards, pose
estimate) and, for evaluation only, the simulator's ground truth. Progress is printed every
``print_every_s``. Nothing here commands the thruster chain directly; all actions go through the
high-level controller's and the learners' services, as the console's would.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

import o2ca2
from idl.controllers.high_level_controller import Behaviour, HighLevelControllerStub
from idl.controllers.low_level_controller import LowLevelControllerStub
from idl.controllers.sonql_behaviour import SonqlBehaviourStub
from idl.devices.ground_truth import GroundTruthStub
from idl.devices.simulation import SimulationStub
from idl.supervision.target_following_scenario import (
    ScenarioProgress,
    TargetFollowingScenarioSkeleton,
)
from objects.controllers.behaviours import WallAvoidance
from objects.controllers.link import Link, LinkDown
from objects.supervision.report import (
    Sample,
    contacts_over_resets,
    dof_test_results,
    write_report,
)
from objects.supervision.thesis_setup import (
    CIRCLE_RADIUS_M,
    CIRCLE_SPEED_MPS,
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
    move_out_s,
)

__all__ = ["TargetFollowingScenario"]

URIS_OBJECTS = (
    "simulator",
    "camera_forward",
    "camera_downward",
    "ground_truth",
    "thruster_x1",
    "water_leakage",
    "low_level_controller",
    "sonql_x",
    "sonql_yaw",
    "high_level_controller",
    "target_tracking",
    "localization",
)
"""Objects whose runtime status (periodic-thread timing) the report lists by default."""
LEARNING_TESTS = (
    "starting",
    "learning_x",
    "greedy_x",
    "teleop_x",
    "resetting",
    "learning_yaw",
    "greedy_yaw",
    "teleop_yaw",
)
# both learners at ε = TASK_EPSILON
_TASK_PHASES = ("presenting", "following", "approaching", "pushing")
PLANS: dict[str, tuple[str, ...]] = {
    "main": (*LEARNING_TESTS, *_TASK_PHASES, "report"),
    "dof_tests": (*LEARNING_TESTS, "report"),
}
"""The phases of each plan, in order (module docstring)."""


class TargetFollowingScenario(TargetFollowingScenarioSkeleton):
    """Runs the fixed scenario once, writes the report, then stops itself."""

    def __init__(
        self,
        *,
        simulator: str = "simulator",
        ground_truth: str = "ground_truth",
        high_level: str = "high_level_controller",
        low_level: str = "low_level_controller",
        sonql_x: str = "sonql_x",
        sonql_yaw: str = "sonql_yaw",
        settle_s: float = 6.0,
        learning_x_s: float = 115.0,
        learning_yaw_s: float = 66.0,
        return_s: float = 18.0,
        greedy_s: float = 18.0,
        following_s: float = 80.0,
        circle_radius_m: float = CIRCLE_RADIUS_M,
        circle_speed_m_s: float = CIRCLE_SPEED_MPS,
        present_s: float = 10.0,
        approach_s: float = 10.0,
        push_s: float = 30.0,
        push_speed_m_s: float = 0.05,
        task_wall_band_m: tuple[float, float] | list[float] | None = TASK_WALL_BAND_M,
        push_learning: bool = PUSH_LEARNING,
        seed: int = 1,
        report_dir: str = "runs/target-following",
        print_every_s: float = 10.0,
        stop_when_done: bool = True,
        objects: list[str] | None = None,
        plan: str = "main",
    ) -> None:
        if plan not in PLANS:
            known = ", ".join(PLANS)
            raise ValueError(f"TargetFollowingScenario: unknown plan {plan!r} (known: {known})")
        self._sim: Link[Any] = Link(simulator, SimulationStub, owner=self, connect_timeout_s=1.0)
        self._truth: Link[Any] = Link(ground_truth, GroundTruthStub, owner=self)
        self._hlc: Link[Any] = Link(high_level, HighLevelControllerStub, owner=self)
        self._llc: Link[Any] = Link(low_level, LowLevelControllerStub, owner=self)
        self._sonql = {
            "x": Link(sonql_x, SonqlBehaviourStub, owner=self),
            "yaw": Link(sonql_yaw, SonqlBehaviourStub, owner=self),
        }
        self._plan = PLANS[plan]
        self._task_band = _wall_band(task_wall_band_m)
        self._band_before: tuple[float, float] | None = None  # the controller's, during the task
        self._teleop = {f"teleop_{dof}": command for dof, command in TELEOP.items()}
        # phase: (surge, yaw, how long [s]) held, then released
        self._durations = {
            "starting": settle_s,
            "resetting": settle_s,
            "learning_x": learning_x_s,
            "learning_yaw": learning_yaw_s,
            "greedy_x": greedy_s,
            "greedy_yaw": greedy_s,
            "following": following_s,
            "approaching": settle_s + approach_s,
            "pushing": push_s,
            "presenting": settle_s + present_s + move_out_s(circle_radius_m, circle_speed_m_s),
        } | {phase: command[2] + return_s for phase, command in self._teleop.items()}
        self._epsilon: dict[str, float] = {}  # a learner's ε while its greedy test runs
        self._push_learning = bool(push_learning)
        self._circle = (circle_radius_m, circle_speed_m_s)
        self._settle_s = settle_s
        self._present_s = present_s  # at the learnt distance, before the target is moved
        self._push_speed_m_s = push_speed_m_s
        self._seed = seed
        self._report_dir = Path(report_dir)
        self._print_every_s = print_every_s
        self._stop_when_done = stop_when_done
        self._phase = ""
        self._t0: float | None = None
        self._phase_t0 = 0.0
        self._last_print = -math.inf
        self._samples: list[Sample] = []
        self._phase_starts: dict[str, float] = {}
        self._finished = False  # no more steps: the report is being written
        self._report_done = False
        self._wall_time = time.monotonic()
        self._errors: list[str] = []
        self._target_moved = False  # to the circle's start, during "presenting"
        self._held = False  # target following off and thrusters off after a placement
        self._released: set[str] = set()  # the teleoperation phases whose command was released
        self._objects = list(URIS_OBJECTS if objects is None else objects)

    # ------------------------------------------------------------------ periodic thread

    def step(self, tick: o2ca2.Tick) -> None:
        if self._finished:
            return
        now = self.clock.now()
        if self._t0 is None and not self._setup(now):
            return
        assert self._t0 is not None
        self._record(now)
        elapsed = now - self._phase_t0
        if self._phase in self._teleop:
            self._teleoperate(elapsed)
        if self._held and elapsed >= self._settle_s:
            self._release()
        moved_at_s = self._settle_s + self._present_s
        if self._phase == "presenting" and not self._target_moved and elapsed >= moved_at_s:
            self._move_to_circle()
        if self._phase in self._durations and elapsed >= self._durations[self._phase]:
            self._next_phase(now)
        if now - self._last_print >= self._print_every_s:
            self._last_print = now
            self._say(self._progress_line(now))

    def progress(self) -> ScenarioProgress:
        now = self.clock.now()
        mx, my = self._means()
        return ScenarioProgress(
            phase=self._phase or "waiting",
            elapsed_s=now - self._t0 if self._t0 is not None else 0.0,
            phase_elapsed_s=now - self._phase_t0 if self._t0 is not None else 0.0,
            iterations=len(self._samples),
            mean_reward_x_20=mx,
            mean_reward_yaw_20=my,
            wall_contacts=self._wall_contacts(),
            finished=self._report_done,
            report_dir=str(self._report_dir),
        )

    # ------------------------------------------------------------------ phases

    def _setup(self, now: float) -> bool:
        """Reset the world and the learners; False while a peer is not reachable yet."""
        try:
            self._reset_to_start(START_YAW_RAD["x"])
            for link in self._sonql.values():
                link.call("reset")
            self._hlc.call("release_teleoperation")
            self._hlc.call("set_following_dofs", True, False)
            self._hlc.call("disable_controller")  # the robot waits at the centre until learning
        except LinkDown as exc:
            if now - self._last_print >= 5.0:
                self._last_print = now
                self._say(f"waiting for the system: {exc}")
            return False
        self._t0 = now
        self._enter("starting", now)
        self._say("world reset: robot at the tank centre, target next to the wall (2.1, 0) m")
        return True

    def _enter(self, phase: str, now: float) -> None:
        self._phase, self._phase_t0 = phase, now
        self._phase_starts[phase] = now - (self._t0 or now)
        self._say(f"phase {phase}")

    def _next_phase(self, now: float) -> None:
        phase = self._plan[self._plan.index(self._phase) + 1]
        try:
            self._prepare(phase)
        except (LinkDown, o2ca2.IdlException) as exc:
            self._errors.append(f"{phase}: {exc}")
        self._enter(phase, now)
        if phase == "report":
            self._finished = True
            threading.Thread(target=self._finish, name="scenario:report", daemon=True).start()

    def _prepare(self, phase: str) -> None:
        """What changes in the world, the controller and the learners as ``phase`` begins."""
        for dof in list(self._epsilon):  # a greedy test ends with its teleoperation test
            if phase not in (f"greedy_{dof}", f"teleop_{dof}", *_TASK_PHASES):
                self._configure_learner(dof, None)
        if phase in ("learning_x", "learning_yaw"):  # from the DOF's own start
            if phase == "learning_x":  # the thesis's start, with fresh learners
                for link in self._sonql.values():
                    link.call("reset")
            self._llc.call("enable_control")  # PIDs reset
            self._hlc.call("enable_controller")
        elif phase.startswith("greedy_"):
            self._configure_learner(phase.removeprefix("greedy_"), 0.0)
        elif phase == "resetting":  # held like the task's placements: the X learner goes on
            self._hlc.call("disable_controller")
            self._hlc.call("release_teleoperation")
            self._hold()
            self._place(_at_centre(START_YAW_RAD["yaw"]), TARGET_NEAR_WALL_M)
            self._sonql["yaw"].call("reset")
            self._hlc.call("set_following_dofs", False, True)
        elif phase == "presenting":
            self._save_learnt("learnt")
            self._set_task_wall_band()
            self._hlc.call("set_following_dofs", True, True)
            for dof in self._sonql:
                self._configure_learner(dof, TASK_EPSILON)
            self._hold()
            self._place(FOLLOW_ROBOT_START, FOLLOW_TARGET_START_M)
        elif phase == "following":
            radius, speed = self._circle
            self._sim.call("set_scenario", "circle", radius, 0.0, 0.6, speed)
        elif phase == "approaching":  # as the fast mode's experiments.push_to_wall
            for dof in self._sonql:
                self._configure_learner(dof, TASK_EPSILON, learning=self._push_learning)
            self._save_learnt("push")  # frozen (PUSH_LEARNING off): what the push will use
            self._hold()
            self._place(PUSH_ROBOT_START, PUSH_TARGET_START_M)
        elif phase == "pushing":
            self._sim.call("move_target", *PUSH_TARGET_END_M, self._push_speed_m_s)

    def _save_learnt(self, stage: str, dofs: tuple[str, ...] | None = None) -> None:
        """The learners' networks and databases into ``report_dir`` as ``{stage}_{dof}.npz``:
        ``released_x.npz`` (``released_yaw.npz``) as the operator releases the DOF's
        teleoperation test; ``learnt_x.npz``, ``learnt_yaw.npz`` as learnt, before the task;
        ``push_x.npz``, ``push_yaw.npz`` as the push begins (after the circle's learning: the
        push's policy). The learner's ``load`` service reads them back. The learner's own
        process writes the file: on separate computers, on its own disk. A failure is reported;
        the scenario goes on. ``dofs``: those learners only (default every one)."""
        try:
            self._report_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            self._errors.append(f"saving the learners: {exc}")
            return
        for dof in dofs or tuple(self._sonql):
            try:
                path = self._report_dir.resolve() / f"{stage}_{dof}.npz"
                self._sonql[dof].call("save", str(path))
            except (LinkDown, o2ca2.IdlException) as exc:
                self._errors.append(f"saving the {dof} learner to {stage}_{dof}.npz: {exc}")

    def _set_task_wall_band(self) -> None:
        """Wall avoidance's task band on the controller (its own band kept, back at the end).
        A refusal is reported; the task goes on with the controller's band."""
        if self._task_band is None:
            return
        try:
            state = self._hlc.call("state")
            band_before = (float(state.wall_t_min), float(state.wall_t_max))
            self._hlc.call("set_wall_band", *self._task_band)
        except (LinkDown, o2ca2.IdlException) as exc:
            self._errors.append(f"presenting: the task's wall band: {exc}")
            return
        self._band_before = band_before

    def _restore_wall_band(self) -> None:
        if self._band_before is None:
            return
        try:
            self._hlc.call("set_wall_band", *self._band_before)
        except (LinkDown, o2ca2.IdlException) as exc:
            self._errors.append(f"report: restoring the wall band: {exc}")

    def _reset_to_start(self, yaw_rad: float) -> None:
        """The robot at the tank centre heading ``yaw_rad``, the target static next to the wall;
        the thrusters off while the robot waits (with the low-level velocity loop on, the reset's
        jump turned it 1–6° before learning began)."""
        self._llc.call("disable_control")
        self._place(_at_centre(yaw_rad), TARGET_NEAR_WALL_M)

    def _place(
        self, robot: tuple[float, float, float, float], target_m: tuple[float, float, float]
    ) -> None:
        """Simulator reset with the robot at ``robot`` (x, y, z [m], yaw [rad]), the target
        static at ``target_m``: a jump, as the operator's placing both by hand."""
        self._sim.call("reset", self._seed, *robot)
        self._sim.call("set_scenario", "static", *target_m, 0.0)

    def _hold(self) -> None:
        """Before a placement by hand during the task: target following off (the learners get no
        samples, the coordinated action is 0) and the thrusters off, for ``settle_s``. The jump
        would otherwise reach the learners: the tracker's velocity filter reads it as the target
        rushing at the robot, and a good X policy backs off (deployed §15), while the low-level
        velocity loop reacts to the localization's jump."""
        self._hlc.call("disable_behaviour", Behaviour.BEHAVIOUR_TARGET_FOLLOWING)
        self._llc.call("disable_control")
        self._held = True

    def _release(self) -> None:
        """End of the hold: each learner starts a new episode (no sample bridges the jump), the
        thrusters on (PIDs reset), target following on."""
        self._held = False  # once: a failure is reported, not retried every step
        try:
            for link in self._sonql.values():
                link.call("forget_episode")
            self._llc.call("enable_control")
            self._hlc.call("enable_behaviour", Behaviour.BEHAVIOUR_TARGET_FOLLOWING)
        except (LinkDown, o2ca2.IdlException) as exc:
            self._errors.append(f"{self._phase}: {exc}")

    def _configure_learner(self, dof: str, epsilon: float | None, learning: bool = True) -> None:
        """ε = ``epsilon`` on ``dof``'s learner (its learning ε kept) and its learning on or off,
        or, with None, its learning ε back and learning on."""
        link = self._sonql[dof]
        parameters = link.call("get_parameters")
        if epsilon is not None:
            self._epsilon.setdefault(dof, float(parameters.epsilon))
        else:
            epsilon, learning = self._epsilon.pop(dof, float(parameters.epsilon)), True
        update = {"epsilon": epsilon, "learning": learning}
        link.call("set_parameters", parameters.model_copy(update=update))

    def _move_to_circle(self) -> None:
        radius, speed = self._circle
        try:
            self._sim.call("move_target", radius, 0.0, 0.6, speed)
            self._target_moved = True
        except LinkDown as exc:
            self._errors.append(f"presenting: {exc}")

    def _teleoperate(self, elapsed_s: float) -> None:
        surge, yaw, held_s = self._teleop[self._phase]
        try:
            if elapsed_s < held_s:
                self._hlc.call("teleoperate", surge, yaw)
            elif elapsed_s - held_s < 0.31:
                self._hlc.call("release_teleoperation")
        except (LinkDown, o2ca2.IdlException) as exc:
            self._errors.append(f"teleoperation: {exc}")
        if elapsed_s >= held_s and self._phase not in self._released:
            self._released.add(self._phase)
            dof = self._phase.removeprefix("teleop_")
            self._save_learnt("released", dofs=(dof,))  # the policy the return will use

    def _finish(self) -> None:
        _lowest_cpu_priority()  # the plots take ~2 s of CPU; the system is still running
        self._restore_wall_band()
        try:
            self._hlc.call("release_teleoperation")
            maps = {dof: self._policy_map(dof) for dof in ("x", "yaw")}
        except LinkDown as exc:
            self._errors.append(f"policy maps: {exc}")
            maps = {}
        held_s = {dof: command[2] for dof, command in TELEOP.items()}
        tests = dof_test_results(self._samples, held_s)
        summary = write_report(
            self._report_dir,
            self._samples,
            self._phase_starts,
            maps,
            wall_s=time.monotonic() - self._wall_time,
            errors=self._errors,
            objects=self._statuses(),
            extra={"dof_tests": tests} if tests else None,
            circle_radius_m=self._circle[0],
        )
        self._report_done = True
        self._say("report written to " + str(self._report_dir.resolve()))
        print(summary, flush=True)
        if self._stop_when_done:
            servant = getattr(self, "_o2ca2_servant", None)  # stop serving: the process ends
            if servant is not None:
                threading.Timer(0.5, servant.shutdown).start()

    def _statuses(self) -> dict[str, dict[str, Any]]:
        """Each listed object's runtime status (``status`` meta-service); absent ones skipped."""
        servant = getattr(self, "_o2ca2_servant", None)
        system = getattr(servant, "system", None)
        out: dict[str, dict[str, Any]] = {}
        for name in [*self._objects, self.object_name]:
            try:
                out[name] = o2ca2.meta(name, "status", system=system)
            except Exception as exc:  # an object that is gone or never was
                self._errors.append(f"status of {name}: {type(exc).__name__}: {exc}")
        return out

    def _policy_map(self, dof: str, n: int = 41) -> tuple[list[float], list[float]]:
        """The learner's greedy action and V(s) on an n × n grid of (f, fv) in [-1, 1]², asked
        one position row at a time: the whole grid takes the object ~35 ms, under its lock, and
        would hold its learning step and its host's other threads as long."""
        lo, hi = -1.0, 1.0
        actions: list[float] = []
        values: list[float] = []
        for position in np.linspace(lo, hi, n):  # rows in the order one call would give them
            p = float(position)
            row_actions, row_values = self._sonql[dof].call("policy_map", p, p, 1, lo, hi, n)
            actions += row_actions
            values += row_values
        return actions, values

    # ------------------------------------------------------------------ recording

    def _record(self, now: float) -> None:
        try:
            state = self._hlc.call("state")
            world = self._truth.call("state")
        except LinkDown as exc:
            self._errors.append(f"record at {now:.1f} s: {exc}")
            return
        self._samples.append(Sample.of(now - (self._t0 or now), self._phase, state, world))

    def _wall_contacts(self) -> int:
        """Wall contacts of the run so far, over the simulator's resets."""
        return contacts_over_resets([s.wall_contacts for s in self._samples])

    def _means(self) -> tuple[float, float]:
        last = self._samples[-20:]
        if not last:
            return 0.0, 0.0
        return (
            sum(s.reward_x for s in last) / len(last),
            sum(s.reward_yaw for s in last) / len(last),
        )

    def _progress_line(self, now: float) -> str:
        mx, my = self._means()
        s = self._samples[-1] if self._samples else None
        where = (
            f" robot ({s.robot_x:+.2f}, {s.robot_y:+.2f}) m, target {s.target_distance:.2f} m"
            if s
            else ""
        )
        return (
            f"t={now - (self._t0 or now):6.1f} s  {self._phase:<13} it={len(self._samples):4d}"
            f"  mean r20 x={mx:+.2f} yaw={my:+.2f}  detected={bool(s and s.detected)}{where}"
            f"  wall contacts={self._wall_contacts()}"
        )

    def _say(self, text: str) -> None:
        print(f"[scenario] {text}", file=sys.stdout, flush=True)


def _wall_band(band_m: tuple[float, float] | list[float] | None) -> tuple[float, float] | None:
    """``task_wall_band_m`` checked by wall avoidance's own rule (None: keep the controller's)."""
    if band_m is None:
        return None
    try:
        t_min, t_max = (float(v) for v in band_m)
        WallAvoidance(t_min_m=t_min, t_max_m=t_max)  # 0 <= t_min < t_max <= the tank's radius
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"TargetFollowingScenario: task_wall_band_m must be [t_min, t_max] in metres, got"
            f" {band_m!r} ({exc})"
        ) from None
    return t_min, t_max


def _at_centre(yaw_rad: float) -> tuple[float, float, float, float]:
    """The learning experiments' robot start: the tank centre at 0.6 m depth, heading
    ``yaw_rad`` (x, y, z [m], yaw [rad])."""
    return (0.0, 0.0, 0.6, yaw_rad)


def _lowest_cpu_priority() -> None:
    """Give the calling thread nice 19 (Linux: per thread), so that writing the report does not
    take CPU from the transport threads the running objects' calls go through."""
    with contextlib.suppress(AttributeError, OSError):  # not Linux / not permitted: run as is
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), 19)
