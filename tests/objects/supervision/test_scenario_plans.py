"""The scenario's plans, stepped on a fake clock against fake peers (no Zenoh, no processes)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from pydantic import BaseModel

from idl.controllers.high_level_controller import Behaviour
from idl.controllers.sonql_behaviour import PersistenceError
from objects.sensors.localization.localizer import Localizer
from objects.sensors.localization.service import DEFAULT_CAMERA_FILE, CameraModel
from objects.supervision.report import (
    BEHAVIOURS,
    Sample,
    dof_test_results,
    phase_settling,
    summarize,
    write_report,
)
from objects.supervision.scenario import PLANS, TargetFollowingScenario
from objects.supervision.thesis_setup import (
    FOLLOW_ROBOT_START,
    FOLLOW_TARGET_START_M,
    PUSH_ROBOT_START,
    PUSH_TARGET_END_M,
    START_YAW_RAD,
    TASK_EPSILON,
    TASK_WALL_BAND_M,
    TELEOP,
)
from simulator.world import Simulator


class FakeParameters(BaseModel):
    epsilon: float = 0.3
    learning: bool = True


class FakePeer:
    """Records every call; answers ``state``, ``get_parameters`` and ``set_parameters``."""

    def __init__(self, name: str, calls: list[tuple[str, str, tuple[Any, ...]]]) -> None:
        self.object_name = name
        self.calls = calls
        self.parameters = FakeParameters()
        self.reward = -1.0
        self.failing: set[str] = set()  # operations that raise PersistenceError

    def __getattr__(self, operation: str) -> Any:
        def call(*args: Any) -> Any:
            self.calls.append((self.object_name, operation, args))
            if operation in self.failing:
                raise PersistenceError(reason=f"{operation}: disk full")
            if operation == "set_parameters":
                self.parameters = args[0]
            if operation == "get_parameters":
                return self.parameters
            if operation == "state":
                return _state(self.reward)
            return None

        return call


def _response() -> SimpleNamespace:
    return SimpleNamespace(activation=0.0, surge=0.0, yaw=0.0)


def _state(reward: float) -> SimpleNamespace:
    return SimpleNamespace(
        target_detected=True,
        f_x=0.0,
        f_y=0.0,
        fv_x=0.0,
        fv_y=0.0,
        reward_x=reward,
        reward_yaw=reward,
        coordinated=_response(),
        wall_avoidance=_response(),
        teleoperation=_response(),
        target_recovery=_response(),
        target_following=_response(),
        pose=SimpleNamespace(x=0.0, y=0.0, yaw=0.0),
        target=SimpleNamespace(x=2.1, y=0.0),
        contacts=SimpleNamespace(wall=0, target=0),
        wall_t_min=0.5,
        wall_t_max=0.8,
    )


class SteppedScenario(TargetFollowingScenario):
    now_s = 0.0

    @property
    def clock(self) -> Any:
        return SimpleNamespace(now=lambda: self.now_s)


def _run(
    plan: str, tmp_path: Path, failing: dict[str, set[str]] | None = None, **options: Any
) -> tuple[SteppedScenario, list[tuple[str, str, tuple]]]:
    calls: list[tuple[str, str, tuple[Any, ...]]] = []
    peers = {n: FakePeer(n, calls) for n in ("sim", "truth", "hlc", "llc", "sx", "syaw")}
    for name, operations in (failing or {}).items():
        peers[name].failing = operations
    scenario = SteppedScenario(
        simulator=peers["sim"],  # type: ignore[arg-type]
        ground_truth=peers["truth"],  # type: ignore[arg-type]
        high_level=peers["hlc"],  # type: ignore[arg-type]
        low_level=peers["llc"],  # type: ignore[arg-type]
        sonql_x=peers["sx"],  # type: ignore[arg-type]
        sonql_yaw=peers["syaw"],  # type: ignore[arg-type]
        settle_s=0.9,
        learning_x_s=1.5,
        learning_yaw_s=1.5,
        greedy_s=0.9,
        return_s=0.9,
        following_s=0.9,
        plan=plan,
        report_dir=str(tmp_path),
        stop_when_done=False,
        print_every_s=1e9,
        objects=[],
        **options,
    )
    scenario._finish = lambda: None  # type: ignore[method-assign]  # no plots in this test
    for _ in range(400):
        scenario.step(None)  # type: ignore[arg-type]
        if scenario._phase == "report":
            break
        scenario.now_s += 0.3
    return scenario, calls


def _phases_seen(scenario: SteppedScenario) -> list[str]:
    return list(scenario._phase_starts)


@pytest.mark.timeout(20)
@pytest.mark.parametrize("push_learning", [False, True])
def test_the_push_runs_with_learning_on_or_off(tmp_path: Path, push_learning: bool) -> None:
    """``push_learning``: both learners learn on or off from the push's placement to the end of
    the push (through the tests and the circle they learn), and learn again at the report."""
    _, calls = _run("main", tmp_path, push_learning=push_learning)
    changes = [(n, a[0].epsilon, a[0].learning) for n, op, a in calls if op == "set_parameters"]
    placement = calls.index(("sim", "reset", (1, *PUSH_ROBOT_START)))
    set_before = sum(op == "set_parameters" for _, op, _ in calls[:placement])
    assert all(c[2] for c in changes[: set_before - 2])
    assert changes[set_before - 2 : set_before] == [
        ("sx", TASK_EPSILON, push_learning),
        ("syaw", TASK_EPSILON, push_learning),
    ]
    assert changes[set_before:] == [("syaw", 0.3, True), ("sx", 0.3, True)]


@pytest.mark.timeout(20)
def test_the_main_plan_adds_the_moving_target_and_the_push(tmp_path: Path) -> None:
    scenario, calls = _run("main", tmp_path)
    assert _phases_seen(scenario) == list(PLANS["main"])
    assert PLANS["main"][: len(PLANS["dof_tests"]) - 1] == PLANS["dof_tests"][:-1]
    tests_end = calls.index(("hlc", "set_following_dofs", (True, True)))
    after = calls[tests_end:]  # both DOFs for the task
    # both learners exploit (TASK_EPSILON) from the following to the end of the push, then their
    # learning ε again at the report
    epsilons = [(n, a[0].epsilon) for n, op, a in calls if op == "set_parameters"]
    assert epsilons[3:] == [("sx", TASK_EPSILON), ("syaw", TASK_EPSILON)] * 2 + [
        ("syaw", 0.3),
        ("sx", 0.3),
    ]
    report = calls.index(("sx", "set_parameters", (FakeParameters(epsilon=0.3),)), tests_end)
    assert report > calls.index(("sim", "move_target", (*PUSH_TARGET_END_M, 0.05)))
    # the following starts at the learnt distance; the target is then moved to the circle's
    # start and goes round it
    present = after.index(("sim", "reset", (1, *FOLLOW_ROBOT_START)))
    placed = after.index(("sim", "set_scenario", ("static", *FOLLOW_TARGET_START_M, 0.0)))
    moved = after.index(("sim", "move_target", (1.4, 0.0, 0.6, 0.05)))
    circle = after.index(("sim", "set_scenario", ("circle", 1.4, 0.0, 0.6, 0.05)))
    assert present < placed < moved < circle
    push = after.index(("sim", "reset", (1, *PUSH_ROBOT_START)))
    assert ("sim", "move_target", (*PUSH_TARGET_END_M, 0.05)) in after[push:]


@pytest.mark.timeout(20)
def test_dof_tests_learn_each_dof_alone_with_greedy_and_teleoperation_tests(
    tmp_path: Path,
) -> None:
    scenario, calls = _run("dof_tests", tmp_path)
    assert _phases_seen(scenario) == list(PLANS["dof_tests"])
    ops = [(name, op, args) for name, op, args in calls if name != "truth" and op != "state"]
    # greedy tests: ε = 0 during greedy and teleoperation, then the learner's own ε again
    epsilons = [(n, a[0].epsilon) for n, op, a in ops if op == "set_parameters"]
    assert epsilons == [("sx", 0.0), ("sx", 0.3), ("syaw", 0.0), ("syaw", 0.3)]
    # the yaw test starts again from its own start, with a fresh yaw learner and X off
    reset = ops.index(("sim", "reset", (1, 0.0, 0.0, 0.6, START_YAW_RAD["yaw"])))
    assert ("syaw", "reset", ()) in ops[reset:]
    assert ("hlc", "set_following_dofs", (False, True)) in ops[reset:]
    assert ops.index(("hlc", "disable_controller", ())) < reset
    # each DOF's teleoperation command, then released
    for dof in ("x", "yaw"):
        surge, yaw, _ = TELEOP[dof]
        assert ("hlc", "teleoperate", (surge, yaw)) in ops
    assert sum(op == "release_teleoperation" for _, op, _ in ops) >= 3


@pytest.mark.timeout(20)
def test_the_task_has_its_wall_band_and_the_controller_gets_its_own_back(tmp_path: Path) -> None:
    scenario, calls = _run("main", tmp_path)
    bands = [(i, args) for i, (name, op, args) in enumerate(calls) if op == "set_wall_band"]
    yaw_test = calls.index(("hlc", "set_following_dofs", (False, True)))
    task = calls.index(("hlc", "set_following_dofs", (True, True)))
    assert [args for _, args in bands] == [TASK_WALL_BAND_M]  # learning keeps the controller's
    assert yaw_test < bands[0][0] < task
    scenario._restore_wall_band()  # as the report is written
    assert calls[-1] == ("hlc", "set_wall_band", (0.5, 0.8))


@pytest.mark.timeout(20)
@pytest.mark.parametrize(("plan", "band"), [("dof_tests", TASK_WALL_BAND_M), ("main", None)])
def test_no_wall_band_is_set_without_the_task_or_with_none(
    tmp_path: Path, plan: str, band: tuple[float, float] | None
) -> None:
    scenario, calls = _run(plan, tmp_path, task_wall_band_m=band)
    assert not [c for c in calls if c[1] == "set_wall_band"]
    scenario._restore_wall_band()
    assert not [c for c in calls if c[1] == "set_wall_band"]


@pytest.mark.parametrize(
    "band", [(0.6, 0.35), (0.35,), (-0.1, 0.6), ("near", 0.6), (0.3, math.inf)]
)
def test_an_invalid_task_wall_band_is_refused_by_name(band: Any) -> None:
    with pytest.raises(ValueError, match=r"task_wall_band_m must be \[t_min, t_max\]"):
        TargetFollowingScenario(task_wall_band_m=band)


def test_unknown_plan_is_refused_by_name() -> None:
    with pytest.raises(ValueError, match=r"unknown plan 'tour'.*main, dof_tests"):
        TargetFollowingScenario(plan="tour")


def _sample(t_s: float, phase: str, reward: float) -> Sample:
    zero = (0.0, 0.0, 0.0)
    return Sample(t_s, phase, True, 0.0, 0.0, reward, -reward, {}, zero, 0.0, 0.0, 0.0, 2.1, 0.0, 0)


def test_dof_test_results_count_criterion_greedy_and_return() -> None:
    learning = [-1.0] * 30 + [1.0] * 20  # last-20 mean reaches 0.9 (19 of 20) at iteration 49
    samples = [_sample(0.3 * i, "learning_x", r) for i, r in enumerate(learning)]
    samples += [_sample(20.0 + 0.3 * i, "greedy_x", r) for i, r in enumerate([1.0, 0.0])]
    # held 1.0 s: steps at 0, 0.3, 0.6, 0.9 s are held; the 1.2 s step releases it
    teleop = [-1.0, -1.0, -1.0, -1.0, -1.0, 0.0, 0.0, 1.0]
    samples += [_sample(30.0 + 0.3 * i, "teleop_x", r) for i, r in enumerate(teleop)]
    result = dof_test_results(samples, {"x": 1.0, "yaw": 1.5})
    assert set(result) == {"x"}  # no yaw phases: no yaw result
    x = result["x"]
    assert x["iterations_to_criterion"] == 49
    assert x["at_or_below_thesis"] is True
    assert x["greedy_mean"] == 0.5
    assert x["teleop_return_iterations"] == 3  # 0, 0, then r = 1
    assert x["learning_last100_mean"] == pytest.approx(-0.2)


def test_contacts_are_summed_over_the_simulator_resets_of_a_run() -> None:
    """The simulator counts contacts again from 0 after each reset (the scenario resets it
    before the yaw test and before the push): a run's total adds every reset's count."""
    walls = [0, 1, 1, 2, 0, 0, 1, 0]  # resets after 2 and after 1
    targets = [0, 0, 0, 0, 0, 3, 3, 1]  # a reset after 3
    samples = [
        Sample(
            **{
                **_sample(0.3 * i, "following", 0.0).__dict__,
                "wall_contacts": w,
                "target_contacts": t,
            }
        )
        for i, (w, t) in enumerate(zip(walls, targets, strict=True))
    ]
    summary = summarize(samples, {"following": 0.0})
    assert summary["wall_contacts"] == 3 and summary["target_contacts"] == 4


def test_the_report_says_where_the_follower_of_the_circle_settled(tmp_path: Path) -> None:
    """A follower going round a 1.0 m circle, its heading 20° inside its velocity, 1.0 m behind
    a target it points at: the report gives the slip and the settled circle for it."""
    samples = []
    for i in range(100):
        angle = 0.01 * i  # counter-clockwise
        heading = angle + math.pi / 2 + math.radians(20.0)
        x, y = math.cos(angle), math.sin(angle)
        tx, ty = x + math.cos(heading), y + math.sin(heading)
        base = _sample(0.3 * i, "following", 1.0).__dict__
        truth = {"robot_x": x, "robot_y": y, "robot_yaw": heading, "target_x": tx, "target_y": ty}
        responses = {name: (0.0, 0.0, 0.0) for name in BEHAVIOURS}  # what the plots draw
        samples.append(Sample(**{**base, **truth, "responses": responses}))
    circle_radius_m = math.hypot(tx, ty)
    text = write_report(tmp_path, samples, {"following": 0.0}, {}, circle_radius_m=circle_radius_m)
    circle = json.loads((tmp_path / "summary.json").read_text())["circle"]
    assert circle["outward_slip_deg"] == pytest.approx(20.0, abs=0.5)
    assert circle["settled_radius_m"] == pytest.approx(1.0, abs=0.01)
    assert circle["reached_radius_m"] == pytest.approx(1.0)
    assert f"outward slip of the hull {circle['outward_slip_deg']:+.1f}°" in text
    assert f"the settled circle for it {circle['settled_radius_m']:.2f} m from the tank" in text
    assert phase_settling(samples, circle_radius_m, phase="pushing") is None


def test_dof_test_results_say_when_the_criterion_or_the_return_is_not_reached() -> None:
    samples = [_sample(0.3 * i, "learning_yaw", -0.5) for i in range(300)]
    result = dof_test_results(
        [Sample(**{**s.__dict__, "reward_yaw": 0.5}) for s in samples], {"yaw": 1.5}
    )
    assert result["yaw"]["iterations_to_criterion"] is None
    assert result["yaw"]["at_or_below_thesis"] is False
    assert result["yaw"]["teleop_return_iterations"] is None


@pytest.mark.timeout(20)
def test_the_robot_waits_with_its_thrusters_off_after_each_reset(tmp_path: Path) -> None:
    """Before each DOF learns, the low-level controller is off while the robot waits at its
    start (its velocity loop would otherwise react to the reset's jump and turn the robot), and
    it is on again (PIDs reset) when learning begins."""
    _, calls = _run("dof_tests", tmp_path)
    ops = [(name, op) for name, op, _ in calls if name in ("sim", "llc", "hlc")]
    resets = [i for i, o in enumerate(ops) if o == ("sim", "reset")]
    assert len(resets) == 2
    for reset in resets:
        before, after = ops[:reset], ops[reset:]
        assert before[-1] == ("llc", "disable_control")
        enable = after.index(("llc", "enable_control"))
        assert ("hlc", "enable_controller") in after[enable:]
        assert ("llc", "disable_control") not in after[:enable]


@pytest.mark.parametrize(
    "name, eta",
    [
        ("x start", (0.0, 0.0, 0.6, START_YAW_RAD["x"])),
        ("yaw start", (0.0, 0.0, 0.6, START_YAW_RAD["yaw"])),
        ("push start", PUSH_ROBOT_START),
    ],
)
def test_the_localization_finds_itself_at_every_pose_the_scenario_resets_to(
    name: str, eta: tuple[float, float, float, float]
) -> None:
    """After the simulator's reset (a jump) the localization has no track to follow: it needs a
    coded mark in view, or the low-level controller keeps the thrusters off (the deployed push
    stood still for 30 s at its old start, x = -1.0 m, where no mark is in view)."""
    sim = Simulator()
    x, y, z, yaw = eta
    sim.reset(seed=0, eta=np.array([x, y, z, 0.0, 0.0, yaw]))
    estimate = Localizer(CameraModel.load(DEFAULT_CAMERA_FILE)).process(
        sim.render_downward().image, 0.0
    )
    assert estimate.valid, f"{name}: {estimate.reason}"
    assert estimate.pose[:2] == pytest.approx([x, y], abs=0.02)


@pytest.mark.timeout(20)
def test_each_placement_after_learning_began_is_held_still_and_unseen_by_the_learners(
    tmp_path: Path,
) -> None:
    """The placements by hand once a learner has learnt (the yaw test's start, the following's
    and the push's) are jumps: target following and the thrusters are off while the robot
    settles, then each learner starts a new episode before target following is on again
    (deployed §15: the jump read as the target rushing at the robot made good X policies back
    off; §17: the X learner, fed through the yaw test, kept a sample across the yaw test's
    placement)."""
    _, calls = _run("main", tmp_path)
    following = ("hlc", "disable_behaviour", (Behaviour.BEHAVIOUR_TARGET_FOLLOWING,))
    holds = [i for i, c in enumerate(calls) if c == following]
    assert len(holds) == 3
    placements = [
        ("sim", "reset", (1, 0.0, 0.0, 0.6, START_YAW_RAD["yaw"])),
        ("sim", "reset", (1, *FOLLOW_ROBOT_START)),
        ("sim", "reset", (1, *PUSH_ROBOT_START)),
    ]
    for hold, placement in zip(holds, placements, strict=True):
        after = calls[hold:]
        release = after.index(("hlc", "enable_behaviour", (Behaviour.BEHAVIOUR_TARGET_FOLLOWING,)))
        held = [(name, op) for name, op, _ in after[:release]]
        assert ("llc", "disable_control") in held
        assert after.index(placement) < release
        assert held[-3:] == [
            ("sx", "forget_episode"),
            ("syaw", "forget_episode"),
            ("llc", "enable_control"),
        ]
    # the target moves out to the circle only after the robot was released at the learnt distance
    first_release = calls.index(
        ("hlc", "enable_behaviour", (Behaviour.BEHAVIOUR_TARGET_FOLLOWING,))
    )
    assert first_release < calls.index(("sim", "move_target", (1.4, 0.0, 0.6, 0.05)))


def test_what_each_learner_learnt_is_saved_before_the_task_and_the_push(tmp_path: Path) -> None:
    _, calls = _run("main", tmp_path)
    saves = [(name, args) for name, op, args in calls if op == "save"]
    assert saves == [
        ("sx", (str(tmp_path.resolve() / "released_x.npz"),)),
        ("syaw", (str(tmp_path.resolve() / "released_yaw.npz"),)),
        ("sx", (str(tmp_path.resolve() / "learnt_x.npz"),)),
        ("syaw", (str(tmp_path.resolve() / "learnt_yaw.npz"),)),
        ("sx", (str(tmp_path.resolve() / "push_x.npz"),)),
        ("syaw", (str(tmp_path.resolve() / "push_yaw.npz"),)),
    ]
    # the push's: after the circle and its learners' setting for the push, before its placement
    pushed = calls.index(("sx", "save", saves[4][1]))
    circle = [i for i, (n, op, a) in enumerate(calls) if op == "set_scenario" and a[0] == "circle"]
    configured = [i for i, (n, op, a) in enumerate(calls) if op == "set_parameters"]
    placement = calls.index(("sim", "reset", (1, *PUSH_ROBOT_START)))
    assert circle[0] < max(i for i in configured if i < placement) < pushed < placement
    # after both DOFs' tests (the yaw test's teleoperation), before the task begins
    saved = calls.index(("sx", "save", saves[2][1]))
    surge, yaw, _ = TELEOP["yaw"]
    assert max(i for i, c in enumerate(calls) if c == ("hlc", "teleoperate", (surge, yaw))) < saved
    assert saved < calls.index(("hlc", "set_following_dofs", (True, True)))


def test_each_teleoperation_test_saves_its_learner_as_it_releases_the_robot(
    tmp_path: Path,
) -> None:
    for plan in PLANS:
        _, calls = _run(plan, tmp_path)
        for dof, name in (("x", "sx"), ("yaw", "syaw")):
            saved = calls.index((name, "save", (str(tmp_path.resolve() / f"released_{dof}.npz"),)))
            surge, yaw, _ = TELEOP[dof]
            held = [i for i, c in enumerate(calls) if c == ("hlc", "teleoperate", (surge, yaw))]
            released = [i for i, c in enumerate(calls) if c[1] == "release_teleoperation"]
            assert max(held) < min(i for i in released if i > max(held)) < saved


def test_a_learner_that_cannot_save_is_reported_and_the_task_goes_on(tmp_path: Path) -> None:
    scenario, calls = _run("main", tmp_path, failing={"sx": {"save"}})
    assert _phases_seen(scenario) == list(PLANS["main"])
    errors = [e for e in scenario._errors if "saving" in e]
    assert [e.split(": ")[0] for e in errors] == [
        "saving the x learner to released_x.npz",
        "saving the x learner to learnt_x.npz",
        "saving the x learner to push_x.npz",
    ]
    assert all("save: disk full" in e for e in errors)
    assert ("syaw", "save", (str(tmp_path.resolve() / "learnt_yaw.npz"),)) in calls
    assert ("syaw", "save", (str(tmp_path.resolve() / "push_yaw.npz"),)) in calls
    assert ("hlc", "set_following_dofs", (True, True)) in calls


def test_the_dof_tests_plan_saves_only_the_released_learners(tmp_path: Path) -> None:
    _, calls = _run("dof_tests", tmp_path)
    assert [c[2][0] for c in calls if c[1] == "save"] == [
        str(tmp_path.resolve() / "released_x.npz"),
        str(tmp_path.resolve() / "released_yaw.npz"),
    ]
