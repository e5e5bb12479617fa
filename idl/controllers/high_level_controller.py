# Generated from idl/controllers/high_level_controller.idl by o2ca2 0.1 — do not edit.
"""The high-level controller of URIS (thesis §6.4.2, §7.1, Fig. 7.1): the behaviours of the
target-following task coordinated by hierarchical hybrid coordination nodes (k = 2). Periodic
thread at 0.3 s: reads target tracking and localization, asks the two SONQL behaviour objects
for the target-following actions, coordinates, and sends surge, heave and yaw set-points to
the low-level controller.
"""

from __future__ import annotations

import enum
from abc import abstractmethod

from pydantic import Field

from idl.common.types import Pose, VelocitySetpoint
from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct, UInt64
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub, Tick

__all__ = [
    "HIGH_LEVEL_CONTROLLER_INTERFACE",
    "Behaviour",
    "HighLevelControllerSkeleton",
    "HighLevelControllerStub",
    "HighLevelState",
    "InvalidCommand",
    "InvalidCommandFields",
    "InvalidWallBand",
    "InvalidWallBandFields",
    "ResponseReport",
]


class Behaviour(enum.IntEnum):
    """The four behaviours, highest priority first."""

    BEHAVIOUR_WALL_AVOIDANCE = 0
    BEHAVIOUR_TELEOPERATION = 1
    BEHAVIOUR_TARGET_RECOVERY = 2
    BEHAVIOUR_TARGET_FOLLOWING = 3


class InvalidCommandFields(IdlStruct):
    """Members of the IDL exception ``controllers::InvalidCommand``."""

    field: str = ""
    """surge or yaw"""
    value: float = 0.0


class InvalidCommand(IdlException):
    """A teleoperation command outside [-1, 1] or not a number."""

    idl_name = "controllers::InvalidCommand"
    fields_model = InvalidCommandFields
    field: str
    value: float


class InvalidWallBandFields(IdlStruct):
    """Members of the IDL exception ``controllers::InvalidWallBand``."""

    t_min_m: float = 0.0
    t_max_m: float = 0.0
    reason: str = ""


class InvalidWallBand(IdlException):
    """A wall-avoidance band outside 0 <= t_min_m < t_max_m <= the tank's radius, or not numbers."""

    idl_name = "controllers::InvalidWallBand"
    fields_model = InvalidWallBandFields
    t_min_m: float
    t_max_m: float
    reason: str


class ResponseReport(IdlStruct):
    """A behaviour or coordination-node response: activation in [0, 1] and the normalized action
    (surge, heave, yaw) with magnitude at most 1.
    """

    activation: float = 0.0
    surge: float = 0.0
    heave: float = 0.0
    yaw: float = 0.0
    enabled: bool = False
    """false when the behaviour is disabled (it is then inactive)"""


class HighLevelState(IdlStruct):
    """What the controller saw and did in its last step (published after every step)."""

    controller_enabled: bool = False
    step: UInt64 = 0
    stamp_s: float = 0.0
    """[s]"""
    wall_avoidance: ResponseReport = Field(default_factory=ResponseReport)
    teleoperation: ResponseReport = Field(default_factory=ResponseReport)
    target_recovery: ResponseReport = Field(default_factory=ResponseReport)
    target_following: ResponseReport = Field(default_factory=ResponseReport)
    coordinated: ResponseReport = Field(default_factory=ResponseReport)
    setpoint: VelocitySetpoint = Field(default_factory=VelocitySetpoint)
    """sent to the low-level controller"""
    target_available: bool = False
    """target tracking answered"""
    target_detected: bool = False
    f_x: float = 0.0
    f_y: float = 0.0
    fv_x: float = 0.0
    fv_y: float = 0.0
    reward_x: float = 0.0
    """thesis Fig. 7.3 (-1, 0, 1)"""
    reward_yaw: float = 0.0
    pose_valid: bool = False
    pose: Pose = Field(default_factory=Pose)
    wall_distance: float = 0.0
    """robot centre to tank wall (0 without a pose) [m]"""
    wall_t_min: float = 0.0
    """wall avoidance fully active at this distance [m]"""
    wall_t_max: float = 0.0
    """and inactive from this one (set_wall_band) [m]"""
    detail: str = ""
    """peers that failed this step; empty if none"""


class _HighLevelController_enable_controller_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::enable_controller``."""


class _HighLevelController_enable_controller_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::enable_controller``."""


class _HighLevelController_disable_controller_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::disable_controller``."""


class _HighLevelController_disable_controller_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::disable_controller``."""


class _HighLevelController_enable_behaviour_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::enable_behaviour``."""

    behaviour: Behaviour


class _HighLevelController_enable_behaviour_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::enable_behaviour``."""


class _HighLevelController_disable_behaviour_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::disable_behaviour``."""

    behaviour: Behaviour


class _HighLevelController_disable_behaviour_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::disable_behaviour``."""


class _HighLevelController_teleoperate_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::teleoperate``."""

    surge: float
    yaw: float


class _HighLevelController_teleoperate_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::teleoperate``."""


class _HighLevelController_release_teleoperation_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::release_teleoperation``."""


class _HighLevelController_release_teleoperation_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::release_teleoperation``."""


class _HighLevelController_set_following_dofs_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::set_following_dofs``."""

    surge: bool
    yaw: bool


class _HighLevelController_set_following_dofs_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::set_following_dofs``."""


class _HighLevelController_set_wall_band_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::set_wall_band``."""

    t_min_m: float
    t_max_m: float


class _HighLevelController_set_wall_band_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::set_wall_band``."""


class _HighLevelController_get_state_Args(IdlStruct):
    """Arguments of ``controllers::HighLevelController::_get_state``."""


class _HighLevelController_get_state_Reply(IdlStruct):
    """Reply of ``controllers::HighLevelController::_get_state``."""

    result: HighLevelState


_HIGH_LEVEL_CONTROLLER_IDL = (
    "@period(value=0.3) @priority(value=35) interface controllers::HighLevelController {\n"
    "  void enable_controller();\n"
    "  void disable_controller();\n"
    "  void enable_behaviour(in controllers::Behaviour behaviour);\n"
    "  void disable_behaviour(in controllers::Behaviour behaviour);\n"
    "  @timeout(value=0.2) void teleoperate(in double surge, in double yaw) raises (controllers::InvalidCommand);\n"
    "  void release_teleoperation();\n"
    "  void set_following_dofs(in boolean surge, in boolean yaw);\n"
    "  void set_wall_band(in double t_min_m, in double t_max_m) raises (controllers::InvalidWallBand);\n"
    "  @published readonly attribute controllers::HighLevelState state;\n"
    "};\n"
    "struct common::Pose {\n"
    '  @unit(value="m") double x;\n'
    '  @unit(value="m") double y;\n'
    '  @unit(value="m") double z;\n'
    '  @unit(value="rad") double roll;\n'
    '  @unit(value="rad") double pitch;\n'
    '  @unit(value="rad") double yaw;\n'
    "};\n"
    "struct common::VelocitySetpoint {\n"
    '  @unit(value="m/s") double surge;\n'
    '  @unit(value="m/s") double heave;\n'
    '  @unit(value="rad/s") double yaw;\n'
    "};\n"
    "enum controllers::Behaviour { BEHAVIOUR_WALL_AVOIDANCE=0, BEHAVIOUR_TELEOPERATION=1, BEHAVIOUR_TARGET_RECOVERY=2, BEHAVIOUR_TARGET_FOLLOWING=3 };\n"
    "struct controllers::HighLevelState {\n"
    "  boolean controller_enabled;\n"
    "  uint64 step;\n"
    '  @unit(value="s") double stamp_s;\n'
    "  controllers::ResponseReport wall_avoidance;\n"
    "  controllers::ResponseReport teleoperation;\n"
    "  controllers::ResponseReport target_recovery;\n"
    "  controllers::ResponseReport target_following;\n"
    "  controllers::ResponseReport coordinated;\n"
    "  common::VelocitySetpoint setpoint;\n"
    "  boolean target_available;\n"
    "  boolean target_detected;\n"
    "  double f_x;\n"
    "  double f_y;\n"
    "  double fv_x;\n"
    "  double fv_y;\n"
    "  double reward_x;\n"
    "  double reward_yaw;\n"
    "  boolean pose_valid;\n"
    "  common::Pose pose;\n"
    '  @unit(value="m") double wall_distance;\n'
    '  @unit(value="m") double wall_t_min;\n'
    '  @unit(value="m") double wall_t_max;\n'
    "  string detail;\n"
    "};\n"
    "exception controllers::InvalidCommand {\n"
    "  string field;\n"
    "  double value;\n"
    "};\n"
    "exception controllers::InvalidWallBand {\n"
    "  double t_min_m;\n"
    "  double t_max_m;\n"
    "  string reason;\n"
    "};\n"
    "struct controllers::ResponseReport {\n"
    "  double activation;\n"
    "  double surge;\n"
    "  double heave;\n"
    "  double yaw;\n"
    "  boolean enabled;\n"
    "};\n"
)

HIGH_LEVEL_CONTROLLER_INTERFACE = InterfaceSpec(
    name="controllers::HighLevelController",
    idl_text=_HIGH_LEVEL_CONTROLLER_IDL,
    version_hash="bf0746767cfc0e8c",
    operations={
        "enable_controller": OperationSpec(
            name="enable_controller",
            method="enable_controller",
            kind="operation",
            parameters=(),
            args_model=_HighLevelController_enable_controller_Args,
            reply_model=_HighLevelController_enable_controller_Reply,
            has_result=False,
            doc="Start sending set-points again; both SONQL learners first forget their episode.",
        ),
        "disable_controller": OperationSpec(
            name="disable_controller",
            method="disable_controller",
            kind="operation",
            parameters=(),
            args_model=_HighLevelController_disable_controller_Args,
            reply_model=_HighLevelController_disable_controller_Reply,
            has_result=False,
            doc="Stop: zero set-points are sent once, then nothing (the low-level watchdog holds zero);\nno SONQL learner is asked meanwhile (none learns from an action not executed).",
        ),
        "enable_behaviour": OperationSpec(
            name="enable_behaviour",
            method="enable_behaviour",
            kind="operation",
            parameters=(ParameterSpec("behaviour", "in", Behaviour),),
            args_model=_HighLevelController_enable_behaviour_Args,
            reply_model=_HighLevelController_enable_behaviour_Reply,
            has_result=False,
        ),
        "disable_behaviour": OperationSpec(
            name="disable_behaviour",
            method="disable_behaviour",
            kind="operation",
            parameters=(ParameterSpec("behaviour", "in", Behaviour),),
            args_model=_HighLevelController_disable_behaviour_Args,
            reply_model=_HighLevelController_disable_behaviour_Reply,
            has_result=False,
            doc="A disabled behaviour is inactive (activation 0) until enabled again.",
        ),
        "teleoperate": OperationSpec(
            name="teleoperate",
            method="teleoperate",
            kind="operation",
            parameters=(ParameterSpec("surge", "in", float), ParameterSpec("yaw", "in", float)),
            args_model=_HighLevelController_teleoperate_Args,
            reply_model=_HighLevelController_teleoperate_Reply,
            has_result=False,
            raises=(InvalidCommand,),
            timeout_s=0.2,
            doc="Operator command (joystick): surge and yaw in [-1, 1]; the teleoperation behaviour is\nactive while commands keep arriving (each lasts teleoperation_max_age_s, default 1 s).",
        ),
        "release_teleoperation": OperationSpec(
            name="release_teleoperation",
            method="release_teleoperation",
            kind="operation",
            parameters=(),
            args_model=_HighLevelController_release_teleoperation_Args,
            reply_model=_HighLevelController_release_teleoperation_Reply,
            has_result=False,
            doc="Joystick released: the teleoperation behaviour becomes inactive at once.",
        ),
        "set_following_dofs": OperationSpec(
            name="set_following_dofs",
            method="set_following_dofs",
            kind="operation",
            parameters=(ParameterSpec("surge", "in", bool), ParameterSpec("yaw", "in", bool)),
            args_model=_HighLevelController_set_following_dofs_Args,
            reply_model=_HighLevelController_set_following_dofs_Reply,
            has_result=False,
            doc="Which DOFs of target following execute their learnt action (the other's is 0): the thesis\nlearnt and tested each DOF on its own (§7.1.2). Both learners keep receiving samples.",
        ),
        "set_wall_band": OperationSpec(
            name="set_wall_band",
            method="set_wall_band",
            kind="operation",
            parameters=(
                ParameterSpec("t_min_m", "in", float),
                ParameterSpec("t_max_m", "in", float),
            ),
            args_model=_HighLevelController_set_wall_band_Args,
            reply_model=_HighLevelController_set_wall_band_Reply,
            has_result=False,
            raises=(InvalidWallBand,),
            doc='Wall avoidance\'s thresholds (thesis §7.1, Fig. 7.2: "obtained experimentally"): activation\n1 at t_min_m from the wall or closer, 0 from t_max_m [m]; defaults 0.5 and 0.8 m.',
        ),
        "_get_state": OperationSpec(
            name="_get_state",
            method="state",
            kind="getter",
            parameters=(),
            args_model=_HighLevelController_get_state_Args,
            reply_model=_HighLevelController_get_state_Reply,
            has_result=True,
            allowed_when_disabled=True,
        ),
    },
    period_s=0.3,
    priority=35,
    published=("state",),
    exceptions={
        "controllers::InvalidCommand": InvalidCommand,
        "controllers::InvalidWallBand": InvalidWallBand,
    },
)


class HighLevelControllerSkeleton(Skeleton):
    """IDL interface ``controllers::HighLevelController``.

    Periodic thread: default period 0.3 s, priority 35.
    """

    interface = HIGH_LEVEL_CONTROLLER_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def enable_controller(self) -> None:
        """Start sending set-points again; both SONQL learners first forget their episode."""

    @abstractmethod
    def disable_controller(self) -> None:
        """Stop: zero set-points are sent once, then nothing (the low-level watchdog holds zero);
        no SONQL learner is asked meanwhile (none learns from an action not executed).
        """

    @abstractmethod
    def enable_behaviour(self, behaviour: Behaviour) -> None:
        """IDL ``void enable_behaviour(in controllers::Behaviour behaviour);``."""

    @abstractmethod
    def disable_behaviour(self, behaviour: Behaviour) -> None:
        """A disabled behaviour is inactive (activation 0) until enabled again."""

    @abstractmethod
    def teleoperate(self, surge: float, yaw: float) -> None:
        """Operator command (joystick): surge and yaw in [-1, 1]; the teleoperation behaviour is
        active while commands keep arriving (each lasts teleoperation_max_age_s, default 1 s).

        Raises: InvalidCommand.
        """

    @abstractmethod
    def release_teleoperation(self) -> None:
        """Joystick released: the teleoperation behaviour becomes inactive at once."""

    @abstractmethod
    def set_following_dofs(self, surge: bool, yaw: bool) -> None:
        """Which DOFs of target following execute their learnt action (the other's is 0): the thesis
        learnt and tested each DOF on its own (§7.1.2). Both learners keep receiving samples.
        """

    @abstractmethod
    def set_wall_band(self, t_min_m: float, t_max_m: float) -> None:
        """Wall avoidance's thresholds (thesis §7.1, Fig. 7.2: "obtained experimentally"): activation
        1 at t_min_m from the wall or closer, 0 from t_max_m [m]; defaults 0.5 and 0.8 m.

        Raises: InvalidWallBand.
        """

    @abstractmethod
    def state(self) -> HighLevelState:
        """IDL ``@published readonly attribute controllers::HighLevelState state;``."""


class HighLevelControllerStub(Stub):
    """IDL interface ``controllers::HighLevelController``."""

    interface = HIGH_LEVEL_CONTROLLER_INTERFACE

    def enable_controller(self, *, timeout: float | None = None) -> None:
        """Start sending set-points again; both SONQL learners first forget their episode."""
        self._call["enable_controller"]({}, timeout)

    def disable_controller(self, *, timeout: float | None = None) -> None:
        """Stop: zero set-points are sent once, then nothing (the low-level watchdog holds zero);
        no SONQL learner is asked meanwhile (none learns from an action not executed).
        """
        self._call["disable_controller"]({}, timeout)

    def enable_behaviour(self, behaviour: Behaviour, *, timeout: float | None = None) -> None:
        """IDL ``void enable_behaviour(in controllers::Behaviour behaviour);``."""
        self._call["enable_behaviour"]({"behaviour": behaviour}, timeout)

    def disable_behaviour(self, behaviour: Behaviour, *, timeout: float | None = None) -> None:
        """A disabled behaviour is inactive (activation 0) until enabled again."""
        self._call["disable_behaviour"]({"behaviour": behaviour}, timeout)

    def teleoperate(self, surge: float, yaw: float, *, timeout: float | None = None) -> None:
        """Operator command (joystick): surge and yaw in [-1, 1]; the teleoperation behaviour is
        active while commands keep arriving (each lasts teleoperation_max_age_s, default 1 s).

        Raises: InvalidCommand.
        """
        self._call["teleoperate"]({"surge": surge, "yaw": yaw}, timeout)

    def release_teleoperation(self, *, timeout: float | None = None) -> None:
        """Joystick released: the teleoperation behaviour becomes inactive at once."""
        self._call["release_teleoperation"]({}, timeout)

    def set_following_dofs(self, surge: bool, yaw: bool, *, timeout: float | None = None) -> None:
        """Which DOFs of target following execute their learnt action (the other's is 0): the thesis
        learnt and tested each DOF on its own (§7.1.2). Both learners keep receiving samples.
        """
        self._call["set_following_dofs"]({"surge": surge, "yaw": yaw}, timeout)

    def set_wall_band(
        self,
        t_min_m: float,
        t_max_m: float,
        *,
        timeout: float | None = None,
    ) -> None:
        """Wall avoidance's thresholds (thesis §7.1, Fig. 7.2: "obtained experimentally"): activation
        1 at t_min_m from the wall or closer, 0 from t_max_m [m]; defaults 0.5 and 0.8 m.

        Raises: InvalidWallBand.
        """
        self._call["set_wall_band"]({"t_min_m": t_min_m, "t_max_m": t_max_m}, timeout)

    def state(self, *, timeout: float | None = None) -> HighLevelState:
        """IDL ``@published readonly attribute controllers::HighLevelState state;``."""
        return self._call["_get_state"]({}, timeout).result
