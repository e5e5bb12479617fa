# Generated from idl/controllers/sonql_behaviour.idl by o2ca2 0.1 — do not edit.
"""A SONQL-based behaviour object (thesis §5.7, §6.4.2, §7.1.1): learns one DOF of the
target-following behaviour online. Requests thread: reward, learning sample, database update,
action. Periodic thread: network updates with the learning-sample database, in short steps.
"""

from __future__ import annotations

import enum
from abc import abstractmethod

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct, UInt32, UInt64
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub, Tick

__all__ = [
    "SONQL_BEHAVIOUR_INTERFACE",
    "InvalidParameters",
    "InvalidParametersFields",
    "LostSample",
    "PersistenceError",
    "PersistenceErrorFields",
    "SonqlBehaviourSkeleton",
    "SonqlBehaviourStub",
    "SonqlParameters",
    "SonqlStatistics",
]


class InvalidParametersFields(IdlStruct):
    """Members of the IDL exception ``controllers::InvalidParameters``."""

    reason: str = ""


class InvalidParameters(IdlException):
    """Parameters that cannot be used."""

    idl_name = "controllers::InvalidParameters"
    fields_model = InvalidParametersFields
    reason: str


class PersistenceErrorFields(IdlStruct):
    """Members of the IDL exception ``controllers::PersistenceError``."""

    reason: str = ""


class PersistenceError(IdlException):
    """Saving or loading what was learned failed."""

    idl_name = "controllers::PersistenceError"
    fields_model = PersistenceErrorFields
    reason: str


class LostSample(enum.IntEnum):
    """What a step without the target (or with an unobserved state) becomes in the database."""

    LOST_BRIDGE = 0
    """one sample (s_last, a, -1, s_observed_again) across the gap"""
    LOST_TERMINAL = 1
    """a terminal sample (s_last, a, -1); a new episode starts"""


class SonqlParameters(IdlStruct):
    """Parameters of the learner (thesis §7.1.1 defaults; the options after sweep_budget are this
    implementation's, docs/controllers.md "Learning, what was tried").
    """

    hidden: UInt32 = 0
    """neurons of the single hidden layer (6)"""
    alpha: float = 0.0
    """learning rate (0.1)"""
    gamma: float = 0.0
    """discount factor (0.9)"""
    epsilon: float = 0.0
    """exploration probability (0.3)"""
    density: float = 0.0
    """database density parameter t (0.5)"""
    use_previous_action: bool = False
    """learn with a_(t-1) (true)"""
    action_count: UInt32 = 0
    """discretized actions in [-1, 1] for the greedy search"""
    sweep_budget: UInt32 = 0
    """upper limit of updates per periodic step; stops at sweep end"""
    lost_sample: LostSample = LostSample.LOST_BRIDGE
    """a step without the target (LOST_BRIDGE)"""
    saturation_unobserved: bool = False
    """|f| = 1 counts as not observed: acts, learns nothing (false)"""
    action_limit: float = 0.0
    """largest |action| chosen, in (0, 1]; a change resets (0.5)"""
    learning: bool = True
    """false: acts on what it learnt, stores and updates nothing"""


class SonqlStatistics(IdlStruct):
    """Learning statistics."""

    samples: UInt64 = 0
    """samples received (requests)"""
    database_size: UInt32 = 0
    """learning samples kept"""
    updates: UInt64 = 0
    """network updates done by the periodic thread"""
    sweeps: UInt64 = 0
    """complete database sweeps"""
    last_reward: float = 0.0
    """-1, 0 or 1"""
    mean_reward_20: float = 0.0
    """mean of the last 20 rewards"""
    last_action: float = 0.0
    """in [-1, 1]"""
    last_position: float = 0.0
    last_velocity: float = 0.0
    stamp_s: float = 0.0
    """[s]"""


class _SonqlBehaviour_new_sample_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::new_sample``."""

    position: float
    velocity: float
    detected: bool
    executed_action: float


class _SonqlBehaviour_new_sample_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::new_sample``."""

    result: float


class _SonqlBehaviour_get_parameters_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::get_parameters``."""


class _SonqlBehaviour_get_parameters_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::get_parameters``."""

    result: SonqlParameters


class _SonqlBehaviour_set_parameters_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::set_parameters``."""

    parameters: SonqlParameters


class _SonqlBehaviour_set_parameters_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::set_parameters``."""


class _SonqlBehaviour_reset_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::reset``."""


class _SonqlBehaviour_reset_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::reset``."""


class _SonqlBehaviour_forget_episode_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::forget_episode``."""


class _SonqlBehaviour_forget_episode_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::forget_episode``."""


class _SonqlBehaviour_save_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::save``."""

    path: str


class _SonqlBehaviour_save_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::save``."""


class _SonqlBehaviour_load_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::load``."""

    path: str


class _SonqlBehaviour_load_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::load``."""


class _SonqlBehaviour_policy_map_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::policy_map``."""

    position_min: float
    position_max: float
    n_position: UInt32
    velocity_min: float
    velocity_max: float
    n_velocity: UInt32


class _SonqlBehaviour_policy_map_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::policy_map``."""

    actions: list[float]
    values: list[float]


class _SonqlBehaviour_get_statistics_Args(IdlStruct):
    """Arguments of ``controllers::SonqlBehaviour::_get_statistics``."""


class _SonqlBehaviour_get_statistics_Reply(IdlStruct):
    """Reply of ``controllers::SonqlBehaviour::_get_statistics``."""

    result: SonqlStatistics


_SONQL_BEHAVIOUR_IDL = (
    "@period(value=0.05) @priority(value=30) interface controllers::SonqlBehaviour {\n"
    "  @timeout(value=0.2) double new_sample(in double position, in double velocity, in boolean detected, in double executed_action);\n"
    "  controllers::SonqlParameters get_parameters();\n"
    "  void set_parameters(in controllers::SonqlParameters parameters) raises (controllers::InvalidParameters);\n"
    "  void reset();\n"
    "  void forget_episode();\n"
    "  void save(in string path) raises (controllers::PersistenceError);\n"
    "  void load(in string path) raises (controllers::PersistenceError);\n"
    "  void policy_map(in double position_min, in double position_max, in uint32 n_position, in double velocity_min, in double velocity_max, in uint32 n_velocity, out sequence<double> actions, out sequence<double> values);\n"
    "  @published readonly attribute controllers::SonqlStatistics statistics;\n"
    "};\n"
    "exception controllers::InvalidParameters {\n"
    "  string reason;\n"
    "};\n"
    "enum controllers::LostSample { LOST_BRIDGE=0, LOST_TERMINAL=1 };\n"
    "exception controllers::PersistenceError {\n"
    "  string reason;\n"
    "};\n"
    "struct controllers::SonqlParameters {\n"
    "  uint32 hidden;\n"
    "  double alpha;\n"
    "  double gamma;\n"
    "  double epsilon;\n"
    "  double density;\n"
    "  boolean use_previous_action;\n"
    "  uint32 action_count;\n"
    "  uint32 sweep_budget;\n"
    "  controllers::LostSample lost_sample;\n"
    "  boolean saturation_unobserved;\n"
    "  double action_limit;\n"
    "  @default(value=TRUE) boolean learning;\n"
    "};\n"
    "struct controllers::SonqlStatistics {\n"
    "  uint64 samples;\n"
    "  uint32 database_size;\n"
    "  uint64 updates;\n"
    "  uint64 sweeps;\n"
    "  double last_reward;\n"
    "  double mean_reward_20;\n"
    "  double last_action;\n"
    "  double last_position;\n"
    "  double last_velocity;\n"
    '  @unit(value="s") double stamp_s;\n'
    "};\n"
)

SONQL_BEHAVIOUR_INTERFACE = InterfaceSpec(
    name="controllers::SonqlBehaviour",
    idl_text=_SONQL_BEHAVIOUR_IDL,
    version_hash="f53e31b0aede39a1",
    operations={
        "new_sample": OperationSpec(
            name="new_sample",
            method="new_sample",
            kind="operation",
            parameters=(
                ParameterSpec("position", "in", float),
                ParameterSpec("velocity", "in", float),
                ParameterSpec("detected", "in", bool),
                ParameterSpec("executed_action", "in", float),
            ),
            args_model=_SonqlBehaviour_new_sample_Args,
            reply_model=_SonqlBehaviour_new_sample_Reply,
            has_result=True,
            timeout_s=0.2,
            doc="A new observation of the DOF: target position f and velocity fv (normalized, thesis\n§6.2.2), whether the target is detected, and the action really executed at the previous\nstep (from the coordinator). Returns the action for this step, in [-1, 1].",
        ),
        "get_parameters": OperationSpec(
            name="get_parameters",
            method="get_parameters",
            kind="operation",
            parameters=(),
            args_model=_SonqlBehaviour_get_parameters_Args,
            reply_model=_SonqlBehaviour_get_parameters_Reply,
            has_result=True,
        ),
        "set_parameters": OperationSpec(
            name="set_parameters",
            method="set_parameters",
            kind="operation",
            parameters=(ParameterSpec("parameters", "in", SonqlParameters),),
            args_model=_SonqlBehaviour_set_parameters_Args,
            reply_model=_SonqlBehaviour_set_parameters_Reply,
            has_result=False,
            raises=(InvalidParameters,),
            doc="Change the parameters; a change of hidden or action_count resets the network.",
        ),
        "reset": OperationSpec(
            name="reset",
            method="reset",
            kind="operation",
            parameters=(),
            args_model=_SonqlBehaviour_reset_Args,
            reply_model=_SonqlBehaviour_reset_Reply,
            has_result=False,
            doc="Reset the network weights, the database and the statistics.",
        ),
        "forget_episode": OperationSpec(
            name="forget_episode",
            method="forget_episode",
            kind="operation",
            parameters=(),
            args_model=_SonqlBehaviour_forget_episode_Args,
            reply_model=_SonqlBehaviour_forget_episode_Reply,
            has_result=False,
            doc="Start a new episode at the next sample: no learning sample links the state before to the\nnext one (after the robot or the target is moved by hand, a jump).",
        ),
        "save": OperationSpec(
            name="save",
            method="save",
            kind="operation",
            parameters=(ParameterSpec("path", "in", str),),
            args_model=_SonqlBehaviour_save_Args,
            reply_model=_SonqlBehaviour_save_Reply,
            has_result=False,
            raises=(PersistenceError,),
            doc="Save / load the network and database (a path on the object's computer).",
        ),
        "load": OperationSpec(
            name="load",
            method="load",
            kind="operation",
            parameters=(ParameterSpec("path", "in", str),),
            args_model=_SonqlBehaviour_load_Args,
            reply_model=_SonqlBehaviour_load_Reply,
            has_result=False,
            raises=(PersistenceError,),
        ),
        "policy_map": OperationSpec(
            name="policy_map",
            method="policy_map",
            kind="operation",
            parameters=(
                ParameterSpec("position_min", "in", float),
                ParameterSpec("position_max", "in", float),
                ParameterSpec("n_position", "in", UInt32),
                ParameterSpec("velocity_min", "in", float),
                ParameterSpec("velocity_max", "in", float),
                ParameterSpec("n_velocity", "in", UInt32),
                ParameterSpec("actions", "out", list[float]),
                ParameterSpec("values", "out", list[float]),
            ),
            args_model=_SonqlBehaviour_policy_map_Args,
            reply_model=_SonqlBehaviour_policy_map_Reply,
            has_result=False,
            doc="Greedy action and state value V(s) over a grid of states (for the policy/value maps).",
        ),
        "_get_statistics": OperationSpec(
            name="_get_statistics",
            method="statistics",
            kind="getter",
            parameters=(),
            args_model=_SonqlBehaviour_get_statistics_Args,
            reply_model=_SonqlBehaviour_get_statistics_Reply,
            has_result=True,
            allowed_when_disabled=True,
        ),
    },
    period_s=0.05,
    priority=30,
    published=("statistics",),
    exceptions={
        "controllers::InvalidParameters": InvalidParameters,
        "controllers::PersistenceError": PersistenceError,
    },
)


class SonqlBehaviourSkeleton(Skeleton):
    """IDL interface ``controllers::SonqlBehaviour``.

    Periodic thread: default period 0.05 s, priority 30.
    """

    interface = SONQL_BEHAVIOUR_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def new_sample(
        self,
        position: float,
        velocity: float,
        detected: bool,
        executed_action: float,
    ) -> float:
        """A new observation of the DOF: target position f and velocity fv (normalized, thesis
        §6.2.2), whether the target is detected, and the action really executed at the previous
        step (from the coordinator). Returns the action for this step, in [-1, 1].
        """

    @abstractmethod
    def get_parameters(self) -> SonqlParameters:
        """IDL ``controllers::SonqlParameters get_parameters();``."""

    @abstractmethod
    def set_parameters(self, parameters: SonqlParameters) -> None:
        """Change the parameters; a change of hidden or action_count resets the network.

        Raises: InvalidParameters.
        """

    @abstractmethod
    def reset(self) -> None:
        """Reset the network weights, the database and the statistics."""

    @abstractmethod
    def forget_episode(self) -> None:
        """Start a new episode at the next sample: no learning sample links the state before to the
        next one (after the robot or the target is moved by hand, a jump).
        """

    @abstractmethod
    def save(self, path: str) -> None:
        """Save / load the network and database (a path on the object's computer).

        Raises: PersistenceError.
        """

    @abstractmethod
    def load(self, path: str) -> None:
        """IDL ``void load(in string path) raises (controllers::PersistenceError);``.

        Raises: PersistenceError.
        """

    @abstractmethod
    def policy_map(
        self,
        position_min: float,
        position_max: float,
        n_position: UInt32,
        velocity_min: float,
        velocity_max: float,
        n_velocity: UInt32,
    ) -> tuple[list[float], list[float]]:
        """Greedy action and state value V(s) over a grid of states (for the policy/value maps)."""

    @abstractmethod
    def statistics(self) -> SonqlStatistics:
        """IDL ``@published readonly attribute controllers::SonqlStatistics statistics;``."""


class SonqlBehaviourStub(Stub):
    """IDL interface ``controllers::SonqlBehaviour``."""

    interface = SONQL_BEHAVIOUR_INTERFACE

    def new_sample(
        self,
        position: float,
        velocity: float,
        detected: bool,
        executed_action: float,
        *,
        timeout: float | None = None,
    ) -> float:
        """A new observation of the DOF: target position f and velocity fv (normalized, thesis
        §6.2.2), whether the target is detected, and the action really executed at the previous
        step (from the coordinator). Returns the action for this step, in [-1, 1].
        """
        arguments = {
            "position": position,
            "velocity": velocity,
            "detected": detected,
            "executed_action": executed_action,
        }
        return self._call["new_sample"](arguments, timeout).result

    def get_parameters(self, *, timeout: float | None = None) -> SonqlParameters:
        """IDL ``controllers::SonqlParameters get_parameters();``."""
        return self._call["get_parameters"]({}, timeout).result

    def set_parameters(self, parameters: SonqlParameters, *, timeout: float | None = None) -> None:
        """Change the parameters; a change of hidden or action_count resets the network.

        Raises: InvalidParameters.
        """
        self._call["set_parameters"]({"parameters": parameters}, timeout)

    def reset(self, *, timeout: float | None = None) -> None:
        """Reset the network weights, the database and the statistics."""
        self._call["reset"]({}, timeout)

    def forget_episode(self, *, timeout: float | None = None) -> None:
        """Start a new episode at the next sample: no learning sample links the state before to the
        next one (after the robot or the target is moved by hand, a jump).
        """
        self._call["forget_episode"]({}, timeout)

    def save(self, path: str, *, timeout: float | None = None) -> None:
        """Save / load the network and database (a path on the object's computer).

        Raises: PersistenceError.
        """
        self._call["save"]({"path": path}, timeout)

    def load(self, path: str, *, timeout: float | None = None) -> None:
        """IDL ``void load(in string path) raises (controllers::PersistenceError);``.

        Raises: PersistenceError.
        """
        self._call["load"]({"path": path}, timeout)

    def policy_map(
        self,
        position_min: float,
        position_max: float,
        n_position: UInt32,
        velocity_min: float,
        velocity_max: float,
        n_velocity: UInt32,
        *,
        timeout: float | None = None,
    ) -> tuple[list[float], list[float]]:
        """Greedy action and state value V(s) over a grid of states (for the policy/value maps)."""
        arguments = {
            "position_min": position_min,
            "position_max": position_max,
            "n_position": n_position,
            "velocity_min": velocity_min,
            "velocity_max": velocity_max,
            "n_velocity": n_velocity,
        }
        reply = self._call["policy_map"](arguments, timeout)
        return reply.actions, reply.values

    def statistics(self, *, timeout: float | None = None) -> SonqlStatistics:
        """IDL ``@published readonly attribute controllers::SonqlStatistics statistics;``."""
        return self._call["_get_statistics"]({}, timeout).result
