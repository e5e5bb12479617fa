"""The SONQL learner: phases, resumable learning, parameters, persistence, a short run."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from objects.controllers.sonql import SONQL, SONQLConfig, load, save
from objects.controllers.sonql.envs import mountain_car_jit as J
from objects.controllers.sonql.envs.mountain_car import random_starts, step


def mc_config(**kw: object) -> SONQLConfig:
    base: dict[str, object] = dict(
        state_low=(-1.2, -0.07), state_high=(0.5, 0.07), actions=(-1.0, 0.0, 1.0), seed=1
    )
    base.update(kw)
    return SONQLConfig(**base)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"density": -0.01}, "density"),
        ({"epsilon": 1.5}, "epsilon"),
        ({"epsilon": -0.1}, "epsilon"),
        ({"actions": ()}, "empty"),
        ({"alpha": 0.0}, "alpha"),
        ({"gamma": 1.2}, "gamma"),
        ({"hidden": ()}, "hidden"),
        ({"max_samples": 0}, "max_samples"),
    ],
)
def test_bad_parameters_rejected(kw: dict[str, object], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        mc_config(**kw)


def test_sample_assembly_uses_recorded_action_and_normalizes() -> None:
    agent = SONQL(mc_config())
    assert agent.assemble_sample((-0.35, 0.0), -1.0) is None  # first observation
    agent.record_action(1.0)
    s = agent.assemble_sample((0.5, 0.07), 1.0, terminal=True)
    assert s is not None
    np.testing.assert_allclose(s.state, [0.0, 0.0])
    np.testing.assert_allclose(s.next_state, [1.0, 1.0])
    assert s.action[0] == 1.0 and s.reward == 1.0 and s.terminal
    assert agent.assemble_sample((0.0, 0.0), -1.0) is None  # the episode was reset


def test_previous_action_option() -> None:
    agent = SONQL(mc_config(use_previous_action=True))
    agent.assemble_sample((0.0, 0.0), -1.0)
    agent.record_action(-1.0)
    assert agent.assemble_sample((0.1, 0.0), -1.0) is None  # no a_{t-1} yet
    agent.record_action(1.0)
    s = agent.assemble_sample((0.2, 0.0), -1.0)
    assert s is not None and s.action[0] == -1.0  # a_{t-1} for s_t → s_{t+1}


def test_learn_step_resumes_and_equals_a_full_sweep() -> None:
    rng = np.random.default_rng(0)
    a, b = SONQL(mc_config(density=0.0)), SONQL(mc_config(density=0.0))
    for agent in (a, b):
        agent.assemble_sample((0.0, 0.0), -1.0)
        for k in range(25):
            agent.record_action(float(rng.choice([-1, 0, 1])) if agent is a else 0.0)
            agent.update_database(agent.assemble_sample((0.01 * k, 0.001 * k), -1.0))
    b.database = a.database  # same samples for both
    assert a.learn_sweep() == 25
    done = [b.learn_step(10) for _ in range(3)]
    assert done == [10, 10, 5] and b.sweeps == 1
    np.testing.assert_array_equal(a.params, b.params)


def test_select_action_greedy_and_random() -> None:
    agent = SONQL(mc_config())
    state = (-0.5, 0.01)
    greedy = agent.greedy_action(state)
    assert agent.q_values(state).argmax() == [-1.0, 0.0, 1.0].index(greedy[0])
    for _ in range(20):
        assert agent.select_action(state, epsilon=0.0)[0] == greedy[0]
    seen = {agent.select_action(state, epsilon=1.0)[0] for _ in range(200)}
    assert seen == {-1.0, 0.0, 1.0}
    with pytest.raises(ValueError, match="epsilon"):
        agent.select_action(state, epsilon=2.0)


def test_select_action_within_an_allowed_subset() -> None:
    """A mask restricts both the greedy and the random choice to a subset of the actions."""
    agent = SONQL(mc_config(actions=(-1.0, -0.5, 0.0, 0.5, 1.0)))
    state = (-0.5, 0.01)
    q = agent.q_values(state)
    allowed = np.array([False, True, True, True, False])
    best = [-0.5, 0.0, 0.5][int(np.argmax(q[1:4]))]
    assert agent.select_action(state, epsilon=0.0, allowed=allowed)[0] == best
    seen = {agent.select_action(state, epsilon=1.0, allowed=allowed)[0] for _ in range(200)}
    assert seen == {-0.5, 0.0, 0.5}
    with pytest.raises(ValueError, match="allowed"):
        agent.select_action(state, allowed=np.zeros(5, dtype=bool))
    with pytest.raises(ValueError, match="allowed"):
        agent.select_action(state, allowed=np.ones(3, dtype=bool))


def test_save_load_round_trip(tmp_path: Path) -> None:
    agent = SONQL(mc_config(hidden=(4, 3)))
    agent.assemble_sample((0.0, 0.0), -1.0)
    for k in range(5):
        agent.step((0.05 * k, 0.0), -1.0)
    path = save(agent, tmp_path / "sonql")
    back = load(path)
    np.testing.assert_array_equal(back.params, agent.params)
    assert len(back.database) == len(agent.database) and back.updates == agent.updates
    np.testing.assert_array_equal(back.q_values((0.1, 0.01)), agent.q_values((0.1, 0.01)))
    assert back.config == agent.config


def test_short_mountain_car_run_beats_random_policy() -> None:
    """3000 SONQL iterations through the library API beat uniform random actions (≈ 162)."""
    agent = SONQL(mc_config(seed=2))
    rng = np.random.default_rng(2)
    p, v = random_starts(1, rng)[0]
    action, t = agent.step((p, v), 0.0), 0  # first observation: no sample yet
    for _ in range(3000):
        p, v, goal = step(p, v, float(action[0]))
        t += 1
        action = agent.step((p, v), 1.0 if goal else -1.0, goal)
        if goal or t >= 200:
            p, v = random_starts(1, rng)[0]
            agent.reset_episode()
            action, t = agent.step((p, v), 0.0), 0
    starts = random_starts(200, np.random.default_rng(5))
    lay = agent.layout
    steps = J.sonql_greedy_steps(agent.params, lay.sizes, lay.woff, lay.aoff, starts)
    rand = J.fixed_policy_steps(2, starts)
    assert steps.mean() < rand.mean() - 30


def test_learning_thread_and_control_thread_share_a_learner() -> None:
    """Phase 3 in a background thread, phases 1, 2 and 4 in the caller (§5.7)."""
    import threading

    agent = SONQL(mc_config(density=0.05))
    stop = threading.Event()

    def learner() -> None:
        while not stop.is_set():
            agent.learn_step(max_samples=7)

    thread = threading.Thread(target=learner, daemon=True)
    thread.start()
    rng = np.random.default_rng(0)
    p, v = -0.5, 0.0
    agent.assemble_sample((p, v), -1.0)
    for _ in range(300):
        action = agent.select_action((p, v))
        p, v, goal = step(p, v, float(action[0]))
        agent.update_database(agent.assemble_sample((p, v), 1.0 if goal else -1.0, goal))
        if goal:
            p, v = random_starts(1, rng)[0]
    stop.set()
    thread.join(timeout=5)
    assert not thread.is_alive()
    assert agent.updates > 0 and 0 < len(agent.database) <= 300
    assert np.all(np.isfinite(agent.params))
