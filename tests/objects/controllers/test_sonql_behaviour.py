"""The SONQL behaviour object through its generated stub: samples in, actions out, learning on."""

from __future__ import annotations

import math
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

import o2ca2
from idl.controllers.sonql_behaviour import (
    InvalidParameters,
    LostSample,
    PersistenceError,
    SonqlBehaviourStub,
)
from o2ca2.testing import check_object, memory_system
from objects.controllers.sonql_behaviour import SonqlBehaviour

PERIOD_S = 0.02


@pytest.fixture
def stub() -> Any:
    with memory_system() as h:
        yield h.serve_and_connect(
            SonqlBehaviour("x", seed=3), "sonql_x", SonqlBehaviourStub, period_s=PERIOD_S
        )


def test_check_object() -> None:
    assert check_object(SonqlBehaviour("yaw", seed=1)) == []


def test_defaults_are_the_thesis_parameters(stub: SonqlBehaviourStub) -> None:
    p = stub.get_parameters()
    assert (p.hidden, p.alpha, p.gamma, p.epsilon, p.density) == (6, 0.1, 0.9, 0.3, 0.5)
    assert p.use_previous_action


def test_samples_in_actions_out_and_learning_continues(stub: SonqlBehaviourStub) -> None:
    actions = []
    for k in range(12):
        position = -1.0 + k * 0.15
        action = stub.new_sample(position, 0.1, True, actions[-1] if actions else 0.0)
        assert -1.0 <= action <= 1.0
        actions.append(action)
    stats = stub.statistics()
    assert stats.samples == 12 and stats.database_size >= 1
    before = stats.updates
    deadline = time.monotonic() + 2.0
    while stub.statistics().updates <= before and time.monotonic() < deadline:
        time.sleep(PERIOD_S)
    assert stub.statistics().updates > before  # the periodic thread keeps learning
    assert stub.new_sample(-0.25, 0.0, True, actions[-1]) is not None  # requests still answered
    assert stub.statistics().last_reward == 1.0  # f_x = -0.25: goal of Fig. 7.3


def test_lost_target_closes_the_episode(stub: SonqlBehaviourStub) -> None:
    stub.new_sample(0.4, 0.0, True, 0.0)
    assert stub.new_sample(0.0, 0.0, False, 0.5) == 0.0
    stats = stub.statistics()
    assert stats.last_reward == -1.0 and stats.last_action == 0.0


def test_forget_episode_links_no_sample_across_a_jump(stub: SonqlBehaviourStub) -> None:
    """After ``forget_episode`` (the robot or target moved by hand) the next state starts a new
    episode: no sample leads from the state before the jump to the one after it."""
    learner = SonqlBehaviour("x", seed=1)

    def jumps() -> list[tuple[float, float]]:
        db = _db(learner)
        pairs = [db.sample(i) for i in range(len(db))]
        return [
            (s.state[0], s.next_state[0]) for s in pairs if abs(s.next_state[0] - s.state[0]) > 0.5
        ]

    for k in range(4):
        learner.new_sample(0.5 - 0.1 * k, -0.2, True, 0.3)
    learner.forget_episode()
    learner.new_sample(-0.9, 0.6, True, 0.3)
    learner.new_sample(-0.8, 0.6, True, 0.3)
    assert jumps() == [] and len(_db(learner)) > 0
    learner.new_sample(0.5, -0.2, True, 0.3)  # without forgetting, a jump is learnt
    assert jumps() == [(pytest.approx(-0.8), pytest.approx(0.5))]
    stub.forget_episode()  # the same, as a service


def test_parameters_validation_and_reset(stub: SonqlBehaviourStub) -> None:
    p = stub.get_parameters()
    with pytest.raises(InvalidParameters, match="epsilon"):
        stub.set_parameters(p.model_copy(update={"epsilon": 1.5}))
    stub.set_parameters(p.model_copy(update={"epsilon": 0.0}))
    assert stub.get_parameters().epsilon == 0.0
    stub.new_sample(0.1, 0.0, True, 0.0)
    stub.new_sample(0.2, 0.0, True, 0.0)
    stub.reset()
    assert stub.statistics().samples == 0 and stub.statistics().database_size == 0
    with pytest.raises(o2ca2.InvalidArgument):
        stub.new_sample("near", 0.0, True, 0.0)  # type: ignore[arg-type]


def test_save_load_and_policy_map(stub: SonqlBehaviourStub, tmp_path: Path) -> None:
    for k in range(8):
        stub.new_sample(-0.8 + 0.2 * k, 0.0, True, 0.2)
    stub.save(str(tmp_path / "x"))
    actions, values = stub.policy_map(-1.0, 1.0, 5, -0.5, 0.5, 3)
    assert len(actions) == len(values) == 15
    assert all(-1.0 <= a <= 1.0 for a in actions) and all(math.isfinite(v) for v in values)
    stub.reset()
    stub.load(str(tmp_path / "x.npz"))
    assert stub.statistics().database_size >= 1
    with pytest.raises(PersistenceError):
        stub.load(str(tmp_path / "missing.npz"))


def _db(learner: SonqlBehaviour) -> Any:
    return learner._agent.database


def test_lost_target_bridges_to_the_next_detected_state() -> None:
    """§7.1.1: a continuing task without a final state; r = -1 while the target is not detected.
    The steps without the target become one sample (s_last, a, -1, s_detected_again), never a
    terminal one (a terminal -1 is worth more than the bootstrapped value of an edge state, so
    the greedy policy learnt to lose the target on purpose)."""
    learner = SonqlBehaviour("yaw", seed=1)
    for k, position in enumerate((0.7, 0.6, 0.5)):
        learner.new_sample(position, -0.3, True, 0.2 * k)
    stored = len(_db(learner))
    assert learner.new_sample(0.0, 0.0, False, 0.5) == 0.0
    assert learner.new_sample(0.0, 0.0, False, 0.8) == 0.0
    assert len(_db(learner)) == stored  # nothing learnt from the steps without a state
    learner.new_sample(0.8, 0.0, True, 0.8)
    db = _db(learner)
    assert not db.T[: len(db)].any()
    newest = db.sample(len(db) - 1)
    assert newest.reward == -1.0
    assert newest.state[0] == pytest.approx(0.5) and newest.next_state[0] == pytest.approx(0.8)


def test_terminal_lost_sample_is_still_available() -> None:
    learner = SonqlBehaviour("yaw", seed=1, lost_sample="terminal")
    for k, position in enumerate((0.7, 0.6, 0.5)):
        learner.new_sample(position, -0.3, True, 0.2 * k)
    learner.new_sample(0.0, 0.0, False, 0.5)
    db = _db(learner)
    assert db.T[len(db) - 1] and db.R[len(db) - 1] == -1.0
    with pytest.raises(ValueError, match="lost_sample"):
        SonqlBehaviour("yaw", lost_sample="absorbing")


def test_a_saturated_position_is_not_learnt_from_but_acted_on() -> None:
    """With ``saturation_unobserved``, f_x = +1 (beyond 3 m f_x stays at +1 whatever the robot
    does) is not observed (the learner still acts there), and the samples bridge over it; by
    default it is a state like any other."""
    learner = SonqlBehaviour("x", seed=2, saturation_unobserved=True)
    for k, position in enumerate((0.8, 0.9, 0.95)):
        learner.new_sample(position, 0.1, True, -0.5 * k / 2)
    stored = len(_db(learner))
    for _ in range(3):
        assert -1.0 <= learner.new_sample(1.0, 0.0, True, -0.5) <= 1.0
    assert len(_db(learner)) == stored
    learner.new_sample(0.97, -0.1, True, 0.5)
    newest = _db(learner).sample(len(_db(learner)) - 1)
    assert newest.reward == -1.0 and not newest.terminal
    assert newest.state[0] == pytest.approx(0.95) and newest.next_state[0] == pytest.approx(0.97)
    plain = SonqlBehaviour("x", seed=2)
    for position in (0.8, 0.9, 0.95, 1.0, 1.0):
        plain.new_sample(position, 0.1, True, 0.0)
    assert _db(plain).sample(len(_db(plain)) - 1).next_state[0] == pytest.approx(1.0)


def test_with_learning_off_it_acts_on_what_it_learnt_and_stores_nothing() -> None:
    """``learning`` false (a parameter, for a task run on a learnt behaviour): the learner answers
    its greedy action and counts the reward, but the database and the network stay as they were;
    switched on again, it learns from the next sample on, none linking across the frozen steps."""
    learner = SonqlBehaviour("x", seed=4, epsilon=0.0)
    for position in (0.6, 0.4, 0.2, 0.0):
        learner.new_sample(position, -0.2, True, -0.25)
    learner.step(None)  # type: ignore[arg-type]
    learner.set_parameters(learner.get_parameters().model_copy(update={"learning": False}))
    db, weights = _db(learner), learner._agent.params.copy()
    stored, samples = len(db), learner.statistics().samples
    for position in (-0.25, -0.6, -1.0):
        greedy = float(learner._agent.greedy_action(learner._state(position, 0.3))[0])
        assert learner.new_sample(position, 0.3, True, 0.5) == greedy
        learner.step(None)  # type: ignore[arg-type]
    assert len(db) == stored and (learner._agent.params == weights).all()
    assert learner.statistics().samples == samples + 3
    assert learner.statistics().last_reward == -1.0 and learner.statistics().last_position == -1.0
    learner.set_parameters(learner.get_parameters().model_copy(update={"learning": True}))
    learner.new_sample(-0.9, 0.3, True, 0.5)  # starts an episode: no sample yet
    assert len(_db(learner)) == stored
    learner.new_sample(-0.8, 0.3, True, 0.5)
    learner.new_sample(-0.7, 0.3, True, 0.5)  # learning with a_(t-1): the first sample
    newest = _db(learner).sample(len(_db(learner)) - 1)
    assert newest.state[0] == pytest.approx(-0.8) and newest.next_state[0] == pytest.approx(-0.7)
    learner.step(None)  # type: ignore[arg-type]
    assert (learner._agent.params != weights).any()


def test_far_end_samples_are_replaced_only_by_far_end_samples() -> None:
    """With ``far_group`` 0.9, X samples whose state lies ≥ 0.9 from the goal (f_x ≥ 0.65) form
    their own group: the samples nearer the goal never remove them, while far-end samples still
    replace each other by the density rule; off by default (one group, the thesis's rule)."""

    def states(learner: SonqlBehaviour) -> list[float]:
        db = _db(learner)
        return [round(float(db.sample(k).state[0]), 2) for k in range(len(db))]

    for far_group in (0.9, 0.0):
        learner = SonqlBehaviour("x", seed=3, far_group=far_group)
        for position in (0.75, 0.6, 0.5, 0.4, 0.3):  # r = -1, each within t = 0.5 of the last
            learner.new_sample(position, 0.0, True, 0.0)
        assert states(learner) == ([0.75, 0.4] if far_group else [0.4])
    learner.new_sample(0.7, 0.0, True, 0.0)
    learner.new_sample(0.7, 0.0, True, 0.0)
    # default: the far sample replaced the near one; grouped: it replaces the far one only
    assert states(learner) == [0.7]
    grouped = SonqlBehaviour("x", seed=3, far_group=0.9)
    for position in (0.75, 0.6, 0.5, 0.4, 0.3, 0.7, 0.7):
        grouped.new_sample(position, 0.0, True, 0.0)
    assert states(grouped) == [0.3, 0.7]
    with pytest.raises(ValueError, match="far_group"):
        SonqlBehaviour("x", far_group=-0.5)


def test_learner_options_are_parameters_through_the_stub() -> None:
    """lost_sample and saturation_unobserved are configured by set_parameters (not only by the
    constructor), and the learner then behaves accordingly."""
    learner = SonqlBehaviour("x", seed=4)
    with memory_system() as h:
        stub = h.serve_and_connect(learner, "sonql_x", SonqlBehaviourStub, period_s=PERIOD_S)
        p = stub.get_parameters()
        assert p.lost_sample == LostSample.LOST_BRIDGE and not p.saturation_unobserved
        assert p.action_limit == 0.5
        changed = p.model_copy(
            update={"lost_sample": LostSample.LOST_TERMINAL, "saturation_unobserved": True}
        )
        stub.set_parameters(changed)
        got = stub.get_parameters()
        assert got.lost_sample == LostSample.LOST_TERMINAL and got.saturation_unobserved
        for position in (0.8, 0.9, 1.0):  # f = 1 is not learnt from now
            stub.new_sample(position, 0.1, True, 0.0)
        db = _db(learner)
        assert db.sample(len(db) - 1).next_state[0] == pytest.approx(0.9)
        stub.new_sample(0.0, 0.0, False, 0.3)  # the lost target ends the episode
        assert db.T[len(db) - 1] and db.R[len(db) - 1] == -1.0
        assert db.sample(len(db) - 1).state[0] == pytest.approx(0.9)


def test_action_limit_bounds_the_actions_and_resets_the_network() -> None:
    """The learner chooses actions in [-action_limit, action_limit] (half the set-point range by
    default: a full-speed step overshoots the r = 1 band); a new limit is a new action set."""
    learner = SonqlBehaviour("yaw", seed=5, epsilon=1.0)
    with memory_system() as h:
        stub = h.serve_and_connect(learner, "sonql_yaw", SonqlBehaviourStub, period_s=PERIOD_S)
        actions = [stub.new_sample(0.1 * (k % 5), 0.0, True, 0.0) for k in range(60)]
        assert max(abs(a) for a in actions) == pytest.approx(0.5)
        p = stub.get_parameters()
        stub.set_parameters(p.model_copy(update={"action_limit": 0.2}))
        assert stub.statistics().samples == 0  # network and database reset
        actions = [stub.new_sample(0.1 * (k % 5), 0.0, True, 0.0) for k in range(60)]
        assert max(abs(a) for a in actions) == pytest.approx(0.2)
        with pytest.raises(InvalidParameters, match="action_limit"):
            stub.set_parameters(p.model_copy(update={"action_limit": 1.5}))


def test_full_range_beyond_widens_the_actions_far_from_the_goal() -> None:
    """With ``full_range_beyond`` the learner chooses in [-1, 1] (same spacing) farther than that
    from the goal in f, and within ±action_limit nearer; the policy map follows the same rule."""
    learner = SonqlBehaviour("x", seed=5, epsilon=1.0, full_range_beyond=0.5)
    assert len(learner._agent.actions) == 41  # 21 actions over ±0.5 → 41 over ±1
    with memory_system() as h:
        stub = h.serve_and_connect(learner, "sonql_x", SonqlBehaviourStub, period_s=PERIOD_S)
        near = [stub.new_sample(-0.25 + 0.1 * (k % 4), 0.0, True, 0.0) for k in range(80)]
        far = [stub.new_sample(0.5 + 0.1 * (k % 4), 0.0, True, 0.0) for k in range(80)]
        assert max(abs(a) for a in near) == pytest.approx(0.5)
        assert max(abs(a) for a in far) == pytest.approx(1.0)
        actions, _ = stub.policy_map(-0.4, -0.1, 4, -0.5, 0.5, 3)
        assert max(abs(a) for a in actions) <= 0.5 + 1e-9
    with pytest.raises(ValueError, match="full_range_beyond"):
        SonqlBehaviour("x", full_range_beyond=-0.1)


_WARM_UP_CHECK = """
from objects.controllers.sonql import kernels
from objects.controllers.sonql_behaviour import SonqlBehaviour
SonqlBehaviour("x", seed=1)
used = ("db_insert_grouped", "best_action", "q_values", "sweep")
print(",".join(name for name in used if not getattr(kernels, name).signatures))
"""


@pytest.mark.timeout(120)
def test_construction_loads_every_kernel_a_step_or_request_uses() -> None:
    """A fresh interpreter (numba has loaded nothing): constructing the object leaves no kernel
    of the sample insert, the action choice or the sweep to load at the first sample or step,
    which with a cold disk cache took seconds (a 7 s step at a deployed start-up)."""
    done = subprocess.run(
        [sys.executable, "-c", _WARM_UP_CHECK], capture_output=True, text=True, timeout=110
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "", f"not loaded at construction: {done.stdout.strip()}"
