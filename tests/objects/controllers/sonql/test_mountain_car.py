"""Mountain-car dynamics (§7.2.1), the Gymnasium wrapper, baselines and the Q-learning update."""

from __future__ import annotations

import math

import numpy as np
import pytest

from objects.controllers.sonql import TabularQ
from objects.controllers.sonql.envs import MountainCarEnv, random_starts, step
from objects.controllers.sonql.envs import mountain_car_jit as J
from objects.controllers.sonql.envs.mountain_car_optimal import greedy_steps, value_iteration


def test_step_hand_computed() -> None:
    p, v, goal = step(-0.5, 0.0, 1.0)
    v_exp = 0.001 - 0.0025 * math.cos(-1.5)
    assert math.isclose(v, v_exp) and math.isclose(p, -0.5 + v_exp) and not goal
    p, v, _ = step(0.1, 0.01, -1.0)
    v_exp = 0.01 - 0.001 - 0.0025 * math.cos(0.3)
    assert math.isclose(v, v_exp) and math.isclose(p, 0.1 + v_exp)


def test_bounds() -> None:
    assert step(-0.5, 0.07, 1.0)[1] == 0.07  # velocity clipped above
    assert step(-0.3, -0.07, -1.0)[1] == -0.07  # and below
    p, v, goal = step(-1.19, -0.05, -1.0)  # left wall: stop
    assert (p, v, goal) == (-1.2, 0.0, False)
    p, v, goal = step(0.49, 0.03, 1.0)  # goal reached, position bounded
    assert p == 0.5 and goal and v > 0


def test_gymnasium_env() -> None:
    from gymnasium.utils.env_checker import check_env

    env = MountainCarEnv()
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=0, options={"state": (0.45, 0.07)})
    obs, r, term, trunc, _ = env.step(2)
    assert term and not trunc and r == 1.0 and obs[0] == 0.5
    env.reset(seed=0, options={"state": (-0.5, 0.0)})
    for _ in range(200):
        _, r, term, trunc, _ = env.step(1)
    assert trunc and not term and r == -1.0
    with pytest.raises(ValueError):
        env.step(3)


def test_fixed_policies() -> None:
    starts = random_starts(300, np.random.default_rng(0))
    forward = J.fixed_policy_steps(0, starts).mean()
    sign_v = J.fixed_policy_steps(1, starts).mean()
    assert 75 < forward < 97 and 45 < sign_v < 60


def test_q_learning_update_hand_computed() -> None:
    q = TabularQ((0.0,), (1.0,), (2,), 2, alpha=0.5, gamma=0.9, epsilon=0.0, seed=0)
    q.Q[:] = [[1.0, 2.0], [3.0, 4.0]]
    err = q.update((0.2,), 0, -1.0, (0.7,), False)  # target −1 + 0.9·4 = 2.6
    assert math.isclose(err, 1.6) and math.isclose(q.Q[0, 0], 1.8)
    q.update((0.7,), 1, 1.0, (0.2,), True)  # terminal: target r
    assert math.isclose(q.Q[1, 1], 2.5)
    assert q.greedy((0.1,)) == 1 and q.cell((0.99,)) == 1


def test_q_learning_rejects_bad_parameters() -> None:
    with pytest.raises(ValueError, match="empty"):
        TabularQ((0.0,), (1.0,), (2,), 0)
    with pytest.raises(ValueError, match="epsilon"):
        TabularQ((0.0,), (1.0,), (2,), 2, epsilon=1.1)


def test_value_iteration_floor_on_coarse_grid() -> None:
    tg, _ = value_iteration(120, 1e-6, 1000)
    starts = random_starts(300, np.random.default_rng(0))
    opt = greedy_steps(tg, starts).mean()
    assert 40 < opt < J.fixed_policy_steps(1, starts).mean() + 3


def test_ensemble_of_one_equals_single_network() -> None:
    from objects.controllers.sonql.network import Layout, init_params

    lay = Layout(3, (15, 15))
    params = init_params(lay, "lecun", np.random.default_rng(4))
    starts = random_starts(50, np.random.default_rng(1))
    one = J.sonql_greedy_steps(params, lay.sizes, lay.woff, lay.aoff, starts)
    ens = J.ensemble_greedy_steps(params[None], lay.sizes, lay.woff, lay.aoff, starts)
    np.testing.assert_array_equal(one, ens)
