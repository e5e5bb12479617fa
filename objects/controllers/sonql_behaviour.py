"""A SONQL behaviour object (thesis §5.7, §6.4.2, §7.1.1): one DOF of target following.

Two instances run on the onboard computer: ``sonql_x`` (state f_x, fv_x; action v_{f,x}) and
``sonql_yaw`` (state f_y, fv_y; action v_{f,yaw}), both on the SONQL library
(:mod:`objects.controllers.sonql`).

*Requests thread* — :meth:`SonqlBehaviour.new_sample`, once per high-level step (0.3 s):

1. the action the coordinator really executed at the previous step is recorded (off-policy);
2. the reward of the new state is computed (thesis Fig. 7.3, :mod:`objects.controllers.rewards`);
3. the learning sample is assembled and added to the database (density rule);
4. the ε-greedy action for the new state is returned.

Steps without the target (not detected) return 0 and give r = -1 (Fig. 7.3). The task is
continuing, "without a final state" (§7.1.1, γ), so they do not end an episode: by default
(``lost_sample="bridge"``) the gap becomes one learning sample (s_last, a, -1, s_next), s_next
being the first state observed again (target recovery brings the target back). The earlier
``"terminal"`` rule (a terminal sample of reward -1, no bootstrap) made losing the target worth
more than staying at the image edge, whose bootstrapped value is far below -1, and the greedy
policy learnt to turn the target out of the image (docs/controllers.md, "what was tried").
The learner chooses its action in [-``action_limit``, ``action_limit``] (default 0.5 of the
set-point range, i.e. 0.15 m/s and 0.15 rad/s): at full set-point one 0.3 s step moves the target
by about half the r = 1 band and the robot needs about 0.16 m to stop; the greedy policies
learnt with the full range swung across the band (docs/controllers.md, "what was tried"). The
network's action input still spans [-1, 1], the actions the other behaviours execute.

Options for the investigation: ``reacquire_skip`` (detected steps after a loss that are not
learnt from, while the tracker's velocity filter restarts), ``saturation_unobserved`` (a state at
the end of the f range, |f| = 1, where f no longer changes with the distance, counts as not
observed: the learner acts but bridges over it; off by default, it left the greedy policy
unlearnt at the far and near ends), ``saturation_edge`` (with it, act there as at |f| = edge),
``sweeps_per_sample`` (cap on database sweeps per new sample; 0 = continuous, as §5.7),
``fill_budget`` (do ``sweep_budget`` updates per periodic step across sweep ends, instead of
stopping at the end of a sweep), ``action_lookahead_s`` (choose the action for the state
predicted that far ahead at the observed velocity), ``limit_normalized`` (normalize the action
input to the ``action_limit`` range, clipping executed actions to it), ``full_range_beyond``
(farther than this from the goal, in f, the learner chooses in the whole set-point range [-1, 1]
at about the same spacing; nearer, within ±``action_limit``; learning bootstraps on the whole set).

*Periodic thread* — every ``step`` runs at most ``sweep_budget`` network updates with the database,
resuming the sweep where the previous step stopped, so learning is continuous and requests are
never kept waiting for more than one short step (thesis §5.7, Fig. 5.6).

*Learning off* (``SonqlParameters.learning`` false): ``new_sample`` still computes the reward
and answers the ε-greedy action of what was learnt, but stores no sample, and the periodic
thread updates nothing; the first sample after learning is switched on again starts an episode.

Parameters default to §7.1.1: one hidden layer of 6 neurons, α = 0.1, γ = 0.9, ε = 0.3, t = 0.5,
learning with a_{t-1}.
"""

from __future__ import annotations

import math
from collections import deque
from pathlib import Path

import numpy as np

import o2ca2
from idl.controllers.sonql_behaviour import (
    InvalidParameters,
    LostSample,
    PersistenceError,
    SonqlBehaviourSkeleton,
    SonqlParameters,
    SonqlStatistics,
)
from objects.controllers.rewards import X_REWARD, YAW_REWARD, RewardBands
from objects.controllers.sonql import SONQL, SONQLConfig
from objects.controllers.sonql import load as load_agent
from objects.controllers.sonql import save as save_agent
from objects.controllers.sonql.database import LearningSample

__all__ = ["SonqlBehaviour"]

_REWARDS: dict[str, RewardBands] = {"x": X_REWARD, "yaw": YAW_REWARD}
_LOST_SAMPLES: dict[str, LostSample] = {
    "bridge": LostSample.LOST_BRIDGE,
    "terminal": LostSample.LOST_TERMINAL,
}


class SonqlBehaviour(SonqlBehaviourSkeleton):
    """SONQL learner of one DOF of the target-following behaviour, as an o2ca2 object."""

    def __init__(
        self,
        dof: str = "x",
        *,
        hidden: int = 6,
        alpha: float = 0.1,
        gamma: float = 0.9,
        epsilon: float = 0.3,
        density: float = 0.5,
        use_previous_action: bool = True,
        action_count: int = 21,
        sweep_budget: int = 40,
        velocity_limit: float = 1.0,
        reward_inner: float | None = None,
        reward_outer: float | None = None,
        lost_sample: str = "bridge",
        reacquire_skip: int = 0,
        sweeps_per_sample: float = 0.0,
        saturation_unobserved: bool = False,
        fill_budget: bool = False,
        action_limit: float = 0.5,
        learning: bool = True,
        limit_normalized: bool = False,
        action_lookahead_s: float = 0.0,
        saturation_edge: float = 1.0,
        far_group: float = 0.0,
        full_range_beyond: float = 0.0,
        seed: int | None = None,
    ) -> None:
        if dof not in _REWARDS:
            raise ValueError(f"SonqlBehaviour.dof: expected one of {sorted(_REWARDS)}, got {dof!r}")
        if not (velocity_limit > 0.0 and math.isfinite(velocity_limit)):
            raise ValueError(f"SonqlBehaviour.velocity_limit: must be > 0, got {velocity_limit}")
        self._dof = dof
        base = _REWARDS[dof]
        self._reward = RewardBands(
            goal=base.goal,
            inner=base.inner if reward_inner is None else reward_inner,
            outer=base.outer if reward_outer is None else reward_outer,
        )
        if lost_sample not in _LOST_SAMPLES:
            raise ValueError(
                f"SonqlBehaviour.lost_sample: 'terminal' or 'bridge', got {lost_sample!r}"
            )
        if not (0.0 <= action_lookahead_s <= 1.0):
            raise ValueError(
                f"SonqlBehaviour.action_lookahead_s: must be in [0, 1] s, got {action_lookahead_s}"
            )
        if not (0.0 < saturation_edge <= 1.0):
            raise ValueError(
                f"SonqlBehaviour.saturation_edge: must be in (0, 1], got {saturation_edge}"
            )
        if not (far_group == 0.0 or 0.0 < far_group < 2.0):
            raise ValueError(
                f"SonqlBehaviour.far_group: must be 0 (off) or in (0, 2), got {far_group}"
            )
        if not (full_range_beyond == 0.0 or 0.0 < full_range_beyond < 2.0):
            raise ValueError(
                f"SonqlBehaviour.full_range_beyond: must be 0 (off) or in (0, 2), "
                f"got {full_range_beyond}"
            )
        self._far_group = float(far_group)
        self._full_range_beyond = float(full_range_beyond)
        self._limit_normalized = bool(limit_normalized)
        self._action_lookahead_s = float(action_lookahead_s)
        self._saturation_edge = float(saturation_edge)
        self._velocity_limit = float(velocity_limit)
        self._reacquire_skip = int(reacquire_skip)
        self._sweeps_per_sample = float(sweeps_per_sample)
        self._fill_budget = bool(fill_budget)
        self._seed = seed
        self._parameters = SonqlParameters(
            hidden=hidden,
            alpha=alpha,
            gamma=gamma,
            epsilon=epsilon,
            density=density,
            use_previous_action=use_previous_action,
            action_count=action_count,
            sweep_budget=sweep_budget,
            lost_sample=_LOST_SAMPLES[lost_sample],
            saturation_unobserved=saturation_unobserved,
            action_limit=action_limit,
            learning=learning,
        )
        self._agent = SONQL(self._config(self._parameters))
        self._reset_statistics()
        _warm_up(self._config(self._parameters))

    # ------------------------------------------------------------------ periodic thread

    def step(self, tick: o2ca2.Tick) -> None:
        if not self._parameters.learning:
            return
        agent = self._agent
        cap = self._sweeps_per_sample
        if cap > 0.0 and agent.sweeps - self._sweeps_at_sample >= cap:
            return
        budget = int(self._parameters.sweep_budget)
        if not self._fill_budget:
            agent.learn_step(budget)
            return
        while budget > 0:  # sweep_budget updates, across sweep ends (§5.7: all available time)
            done = agent.learn_step(budget)
            if done == 0:
                return
            budget -= done

    # ------------------------------------------------------------------ requests thread

    def new_sample(
        self, position: float, velocity: float, detected: bool, executed_action: float
    ) -> float:
        agent = self._agent
        usable = detected and math.isfinite(position) and math.isfinite(velocity)
        state = self._state(position, velocity) if usable else None
        reward = self._reward(position if usable else None, usable)
        self._samples += 1
        self._rewards.append(reward)
        self._last_reward = reward
        self._sweeps_at_sample = agent.sweeps
        if not self._parameters.learning:  # act on what was learnt (see set_parameters)
            if state is None:
                return 0.0
            self._last_position, self._last_velocity = float(state[0]), float(state[1])
            return self._act(state)
        bound = self._parameters.action_limit if self._limit_normalized else 1.0
        executed = (
            max(-bound, min(bound, executed_action)) if math.isfinite(executed_action) else None
        )
        bridge = self._parameters.lost_sample == LostSample.LOST_BRIDGE
        saturated = (
            state is not None
            and self._parameters.saturation_unobserved
            and abs(float(state[0])) >= 0.999
        )
        if state is None or saturated:
            self._enter_gap(executed)
            if state is None:
                self._since_lost = 0  # the tracker's velocity filter restarts with the target
                self._last_state = None
                self._last_action = 0.0
                return 0.0
            edge = self._saturation_edge  # acts as at the edge of the observed range
            return self._act(np.array([math.copysign(edge, float(state[0])), float(state[1])]))
        if self._lost:
            self._since_lost += 1
            if self._since_lost <= self._reacquire_skip:
                # the velocity filter restarted with the detection: fv is not yet reliable
                return self._act(state)
            self._lost = False
            if not (bridge and self._has_episode):
                agent.reset_episode()
            if executed is not None:
                agent.record_action([executed])
            # bridge: (s_last, a, -1, s_observed_again); terminal: a new episode starts here
            self._store(agent.assemble_sample(state, -1.0))
        else:
            if executed is not None:
                agent.record_action([executed])
            self._store(agent.assemble_sample(state, reward))
        self._has_episode = True
        self._last_state = state
        self._last_position, self._last_velocity = float(state[0]), float(state[1])
        return self._act(state)

    def _store(self, sample: LearningSample | None) -> None:
        """Add ``sample`` to the database; with ``far_group``, a sample whose state lies at least
        that far from the goal (in f) is in the far-end group, replaced only by far-end samples."""
        if sample is None:
            return
        far = self._far_group > 0.0 and abs(float(sample.state[0]) - self._reward.goal) >= (
            self._far_group
        )
        self._agent.update_database(sample, 1 if far else 0)

    def _act(self, state: np.ndarray) -> float:
        """The ε-greedy action for ``state`` (predicted ``action_lookahead_s`` ahead at the
        observed velocity), remembered as the last action."""
        ahead = self._action_lookahead_s
        if ahead > 0.0:
            f = max(-1.0, min(1.0, float(state[0]) + ahead * float(state[1])))
            state = np.array([f, float(state[1])])
        agent = self._agent
        self._last_action = float(agent.select_action(state, allowed=self._allowed(state))[0])
        return self._last_action

    def _allowed(self, state: np.ndarray) -> np.ndarray | None:
        """With ``full_range_beyond``, the actions the learner may choose in ``state``: within
        ±``action_limit`` near the goal, the whole set farther than that from it (in f)."""
        beyond = self._full_range_beyond
        if beyond == 0.0 or abs(float(state[0]) - self._reward.goal) >= beyond:
            return None
        return np.abs(self._agent.actions[:, 0]) <= self._parameters.action_limit + 1e-9

    def _enter_gap(self, executed: float | None) -> None:
        """A step whose state is not observed (target lost, or at the end of the f range)."""
        if self._lost:
            return
        self._lost = True
        self._since_lost = self._reacquire_skip  # no skip unless the target was not detected
        agent = self._agent
        if executed is not None:
            agent.record_action([executed])
        if self._parameters.lost_sample == LostSample.LOST_TERMINAL:
            if self._last_state is not None:
                self._store(agent.assemble_sample(self._last_state, -1.0, terminal=True))
            agent.reset_episode()

    def get_parameters(self) -> SonqlParameters:
        return self._parameters

    def set_parameters(self, parameters: SonqlParameters) -> None:
        try:
            config = self._config(parameters)
        except ValueError as exc:
            raise InvalidParameters(reason=str(exc)) from None
        if parameters.sweep_budget < 1:
            raise InvalidParameters(reason="sweep_budget must be at least 1")
        old = self._parameters
        self._parameters = parameters
        shape = ("hidden", "action_count", "action_limit")
        if any(getattr(parameters, k) != getattr(old, k) for k in shape):
            self._agent = SONQL(config)
            self._reset_statistics()
            self.log.info(
                "network reset: hidden=%d actions=%d limit=%g",
                parameters.hidden,
                parameters.action_count,
                parameters.action_limit,
            )
            return
        self._agent.config = config
        self._agent.database.density = float(parameters.density)
        if parameters.learning != old.learning:  # no sample links across the frozen steps
            self.forget_episode()

    def reset(self) -> None:
        self._agent = SONQL(self._config(self._parameters))
        self._reset_statistics()

    def save(self, path: str) -> None:
        try:
            written = save_agent(self._agent, Path(path))
        except (OSError, ValueError) as exc:
            raise PersistenceError(reason=f"save {path}: {exc}") from None
        self.log.info("learned network and database saved to %s", written)

    def load(self, path: str) -> None:
        try:
            agent = load_agent(Path(path))
        except (OSError, ValueError, KeyError) as exc:
            raise PersistenceError(reason=f"load {path}: {exc}") from None
        expected = self._config(self._parameters)
        if not np.array_equal(agent.layout.sizes, SONQL(expected).layout.sizes):
            raise PersistenceError(reason=f"load {path}: network shape differs from this object's")
        self._agent = agent
        self.forget_episode()

    def forget_episode(self) -> None:
        """Start a new episode at the next sample: no learning sample links to the last state
        (after the robot or the target is moved by hand, or the learner to another run)."""
        self._agent.reset_episode()
        self._last_state = None
        self._lost = False
        self._has_episode = False

    def policy_map(
        self,
        position_min: float,
        position_max: float,
        n_position: int,
        velocity_min: float,
        velocity_max: float,
        n_velocity: int,
    ) -> tuple[list[float], list[float]]:
        if not (1 <= n_position <= 200 and 1 <= n_velocity <= 200):
            raise ValueError("policy_map: grid sizes must be in 1..200")
        actions: list[float] = []
        values: list[float] = []
        for p in np.linspace(position_min, position_max, n_position):
            for v in np.linspace(velocity_min, velocity_max, n_velocity):
                state = self._state(float(p), float(v))
                q = self._agent.q_values(state)
                allowed = self._allowed(state)
                if allowed is not None:
                    q = np.where(allowed, q, -np.inf)
                k = int(np.argmax(q))
                actions.append(float(self._agent.actions[k, 0]))
                values.append(float(q[k]))
        return actions, values

    def statistics(self) -> SonqlStatistics:
        rewards = self._rewards
        return SonqlStatistics(
            samples=self._samples,
            database_size=len(self._agent.database),
            updates=self._agent.updates,
            sweeps=self._agent.sweeps,
            last_reward=self._last_reward,
            mean_reward_20=float(np.mean(rewards)) if rewards else 0.0,
            last_action=self._last_action,
            last_position=self._last_position,
            last_velocity=self._last_velocity,
            stamp_s=self.clock.now(),
        )

    # ------------------------------------------------------------------ internals

    def _config(self, p: SonqlParameters) -> SONQLConfig:
        if p.action_count < 2:
            raise ValueError("action_count must be at least 2")
        if not (0.0 < p.action_limit <= 1.0):
            raise ValueError(f"action_limit must be in (0, 1], got {p.action_limit}")
        limit, a_max = self._velocity_limit, float(p.action_limit)
        # the learner chooses in [-a_max, a_max]; the network's action input (and the database
        # distance) spans [-1, 1] (the executed actions of the other behaviours) or, with
        # limit_normalized, [-a_max, a_max] (executed actions are then clipped to it)
        bound = a_max if self._limit_normalized else 1.0
        count = int(p.action_count)
        if self._full_range_beyond > 0.0:  # the set spans [-1, 1] at about the same spacing
            a_max, count = 1.0, round((count - 1) / float(p.action_limit)) + 1
        return SONQLConfig(
            state_low=(-1.0, -limit),
            state_high=(1.0, limit),
            actions=tuple(np.linspace(-a_max, a_max, count).tolist()),
            action_low=(-bound,),
            action_high=(bound,),
            hidden=(int(p.hidden),),
            alpha=p.alpha,
            gamma=p.gamma,
            epsilon=p.epsilon,
            density=p.density,
            use_previous_action=p.use_previous_action,
            init="bounded",
            seed=self._seed,
        )

    def _state(self, position: float, velocity: float) -> np.ndarray:
        limit = self._velocity_limit
        return np.array([max(-1.0, min(1.0, position)), max(-limit, min(limit, velocity))])

    def _reset_statistics(self) -> None:
        self._samples = 0
        self._rewards: deque[float] = deque(maxlen=20)
        self._last_reward = 0.0
        self._last_action = 0.0
        self._last_position = 0.0
        self._last_velocity = 0.0
        self._last_state: np.ndarray | None = None
        self._lost = False  # the target was not detected at the last step(s)
        self._since_lost = 0  # detected steps since the last loss
        self._has_episode = False  # a detected state is stored in the agent (bridge mode)
        self._sweeps_at_sample = 0


_warmed = False


def _warm_up(config: SONQLConfig) -> None:
    """Run every compiled kernel once on a throwaway learner (numba loads or compiles them on the
    first call: with a warm disk cache it takes milliseconds, on a fresh machine seconds, not
    something a request or a periodic step should wait for).

    Learning samples need an executed action and, learning with a_{t-1}, the one before it, so
    the throwaway learner acts at four states before its database has a sample to sweep."""
    global _warmed
    if _warmed:
        return
    agent = SONQL(config)
    for position in (0.0, 0.25, 0.5, 0.75):
        state = np.array([position, 0.0])
        agent.update_database(agent.assemble_sample(state, 0.0))  # the density rule's insert
        agent.select_action(state, epsilon=0.0)  # the greedy search; recorded as executed
    if len(agent.database) == 0:
        raise RuntimeError("SonqlBehaviour warm-up: no learning sample was assembled")
    agent.learn_step(4)  # the sweep
    agent.q_values(np.array([0.0, 0.0]))
    _warmed = True
