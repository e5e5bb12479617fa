# Generated from idl/controllers/low_level_controller.idl by o2ca2 0.1 — do not edit.
"""The low-level controller of URIS (thesis §6.4.2, Fig. 6.19-6.20): four velocity PIDs (surge,
heave, pitch, yaw) fed back from localization, superposed and allocated to X1, X2, Z1, Z2.
Periodic thread at 0.1 s; set-points come from the high-level controller.
"""

from __future__ import annotations

import enum
from abc import abstractmethod

from pydantic import Field

from idl.common.types import Velocity, VelocitySetpoint
from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub, Tick

__all__ = [
    "LOW_LEVEL_CONTROLLER_INTERFACE",
    "ControlDof",
    "InvalidGains",
    "InvalidGainsFields",
    "InvalidSetpoint",
    "InvalidSetpointFields",
    "LowLevelControllerSkeleton",
    "LowLevelControllerStub",
    "LowLevelState",
    "PidSettings",
    "PidVariables",
    "StopReason",
]


class ControlDof(enum.IntEnum):
    """The four controlled degrees of freedom."""

    DOF_SURGE = 0
    DOF_HEAVE = 1
    DOF_PITCH = 2
    DOF_YAW = 3


class StopReason(enum.IntEnum):
    """Why the thrusters are not driven (STOP_NONE: running)."""

    STOP_NONE = 0
    STOP_DISABLED = 1
    STOP_WATER_LEAK = 2
    STOP_LOCALIZATION_INVALID = 3
    STOP_LOCALIZATION_UNREACHABLE = 4


class InvalidSetpointFields(IdlStruct):
    """Members of the IDL exception ``controllers::InvalidSetpoint``."""

    field: str = ""
    """surge, heave or yaw"""
    value: float = 0.0
    limit: float = 0.0
    """largest allowed magnitude [m/s or rad/s]"""


class InvalidSetpoint(IdlException):
    """A set-point outside the allowed range, or not a number."""

    idl_name = "controllers::InvalidSetpoint"
    fields_model = InvalidSetpointFields
    field: str
    value: float
    limit: float


class InvalidGainsFields(IdlStruct):
    """Members of the IDL exception ``controllers::InvalidGains``."""

    reason: str = ""


class InvalidGains(IdlException):
    """PID gains that cannot be used (not finite, negative limits...)."""

    idl_name = "controllers::InvalidGains"
    fields_model = InvalidGainsFields
    reason: str


class PidSettings(IdlStruct):
    """Gains and limits of one PID; units of the DOF (surge/heave: N and m/s; pitch/yaw: N·m, rad/s)."""

    kp: float = 0.0
    """[out / (in)]"""
    ki: float = 0.0
    """[out / (in · s)]"""
    kd: float = 0.0
    """[out · s / in]"""
    kff: float = 0.0
    """set-point feed-forward [out / in]"""
    u_max: float = 0.0
    """output saturation [out]"""
    i_max: float = 0.0
    """integral-term clamp [out]"""


class PidVariables(IdlStruct):
    """Internal variables of one PID after the last step."""

    setpoint: float = 0.0
    measurement: float = 0.0
    error: float = 0.0
    p_term: float = 0.0
    integral: float = 0.0
    """integral term, already times ki [out]"""
    d_term: float = 0.0
    output: float = 0.0
    """after saturation [out]"""
    saturated: bool = False


class LowLevelState(IdlStruct):
    """Everything the controller did in its last step (published after every step)."""

    control_enabled: bool = False
    stop_reason: StopReason = StopReason.STOP_NONE
    detail: str = ""
    """why stopped / last peer error; empty if none"""
    setpoint: VelocitySetpoint = Field(default_factory=VelocitySetpoint)
    """applied (zeros once expired)"""
    setpoint_expired: bool = False
    setpoint_age_s: float = 0.0
    """infinite before the first set-point [s]"""
    feedback: Velocity = Field(default_factory=Velocity)
    """body velocity used (zeros when unavailable)"""
    surge: PidVariables = Field(default_factory=PidVariables)
    heave: PidVariables = Field(default_factory=PidVariables)
    pitch: PidVariables = Field(default_factory=PidVariables)
    yaw: PidVariables = Field(default_factory=PidVariables)
    rpm_x1: float = 0.0
    """[rpm]"""
    rpm_x2: float = 0.0
    """[rpm]"""
    rpm_z1: float = 0.0
    """[rpm]"""
    rpm_z2: float = 0.0
    """[rpm]"""
    stamp_s: float = 0.0
    """[s]"""


class _LowLevelController_set_setpoint_Args(IdlStruct):
    """Arguments of ``controllers::LowLevelController::set_setpoint``."""

    surge: float
    heave: float
    yaw: float


class _LowLevelController_set_setpoint_Reply(IdlStruct):
    """Reply of ``controllers::LowLevelController::set_setpoint``."""


class _LowLevelController_get_gains_Args(IdlStruct):
    """Arguments of ``controllers::LowLevelController::get_gains``."""

    dof: ControlDof


class _LowLevelController_get_gains_Reply(IdlStruct):
    """Reply of ``controllers::LowLevelController::get_gains``."""

    result: PidSettings


class _LowLevelController_set_gains_Args(IdlStruct):
    """Arguments of ``controllers::LowLevelController::set_gains``."""

    dof: ControlDof
    gains: PidSettings


class _LowLevelController_set_gains_Reply(IdlStruct):
    """Reply of ``controllers::LowLevelController::set_gains``."""


class _LowLevelController_set_setpoint_max_age_Args(IdlStruct):
    """Arguments of ``controllers::LowLevelController::set_setpoint_max_age``."""

    age_s: float


class _LowLevelController_set_setpoint_max_age_Reply(IdlStruct):
    """Reply of ``controllers::LowLevelController::set_setpoint_max_age``."""


class _LowLevelController_enable_control_Args(IdlStruct):
    """Arguments of ``controllers::LowLevelController::enable_control``."""


class _LowLevelController_enable_control_Reply(IdlStruct):
    """Reply of ``controllers::LowLevelController::enable_control``."""


class _LowLevelController_disable_control_Args(IdlStruct):
    """Arguments of ``controllers::LowLevelController::disable_control``."""


class _LowLevelController_disable_control_Reply(IdlStruct):
    """Reply of ``controllers::LowLevelController::disable_control``."""


class _LowLevelController_get_state_Args(IdlStruct):
    """Arguments of ``controllers::LowLevelController::_get_state``."""


class _LowLevelController_get_state_Reply(IdlStruct):
    """Reply of ``controllers::LowLevelController::_get_state``."""

    result: LowLevelState


_LOW_LEVEL_CONTROLLER_IDL = (
    "@period(value=0.1) @priority(value=40) interface controllers::LowLevelController {\n"
    "  @timeout(value=0.2) void set_setpoint(in double surge, in double heave, in double yaw) raises (controllers::InvalidSetpoint);\n"
    "  controllers::PidSettings get_gains(in controllers::ControlDof dof);\n"
    "  void set_gains(in controllers::ControlDof dof, in controllers::PidSettings gains) raises (controllers::InvalidGains);\n"
    "  void set_setpoint_max_age(in double age_s) raises (controllers::InvalidGains);\n"
    "  void enable_control();\n"
    "  void disable_control();\n"
    "  @published readonly attribute controllers::LowLevelState state;\n"
    "};\n"
    "struct common::Velocity {\n"
    '  @unit(value="m/s") double u;\n'
    '  @unit(value="m/s") double v;\n'
    '  @unit(value="m/s") double w;\n'
    '  @unit(value="rad/s") double p;\n'
    '  @unit(value="rad/s") double q;\n'
    '  @unit(value="rad/s") double r;\n'
    "};\n"
    "struct common::VelocitySetpoint {\n"
    '  @unit(value="m/s") double surge;\n'
    '  @unit(value="m/s") double heave;\n'
    '  @unit(value="rad/s") double yaw;\n'
    "};\n"
    "enum controllers::ControlDof { DOF_SURGE=0, DOF_HEAVE=1, DOF_PITCH=2, DOF_YAW=3 };\n"
    "exception controllers::InvalidGains {\n"
    "  string reason;\n"
    "};\n"
    "exception controllers::InvalidSetpoint {\n"
    "  string field;\n"
    "  double value;\n"
    "  double limit;\n"
    "};\n"
    "struct controllers::LowLevelState {\n"
    "  boolean control_enabled;\n"
    "  controllers::StopReason stop_reason;\n"
    "  string detail;\n"
    "  common::VelocitySetpoint setpoint;\n"
    "  boolean setpoint_expired;\n"
    '  @unit(value="s") double setpoint_age_s;\n'
    "  common::Velocity feedback;\n"
    "  controllers::PidVariables surge;\n"
    "  controllers::PidVariables heave;\n"
    "  controllers::PidVariables pitch;\n"
    "  controllers::PidVariables yaw;\n"
    '  @unit(value="rpm") double rpm_x1;\n'
    '  @unit(value="rpm") double rpm_x2;\n'
    '  @unit(value="rpm") double rpm_z1;\n'
    '  @unit(value="rpm") double rpm_z2;\n'
    '  @unit(value="s") double stamp_s;\n'
    "};\n"
    "struct controllers::PidSettings {\n"
    "  double kp;\n"
    "  double ki;\n"
    "  double kd;\n"
    "  double kff;\n"
    "  double u_max;\n"
    "  double i_max;\n"
    "};\n"
    "struct controllers::PidVariables {\n"
    "  double setpoint;\n"
    "  double measurement;\n"
    "  double error;\n"
    "  double p_term;\n"
    "  double integral;\n"
    "  double d_term;\n"
    "  double output;\n"
    "  boolean saturated;\n"
    "};\n"
    "enum controllers::StopReason { STOP_NONE=0, STOP_DISABLED=1, STOP_WATER_LEAK=2, STOP_LOCALIZATION_INVALID=3, STOP_LOCALIZATION_UNREACHABLE=4 };\n"
)

LOW_LEVEL_CONTROLLER_INTERFACE = InterfaceSpec(
    name="controllers::LowLevelController",
    idl_text=_LOW_LEVEL_CONTROLLER_IDL,
    version_hash="190236536eec37e0",
    operations={
        "set_setpoint": OperationSpec(
            name="set_setpoint",
            method="set_setpoint",
            kind="operation",
            parameters=(
                ParameterSpec("surge", "in", float),
                ParameterSpec("heave", "in", float),
                ParameterSpec("yaw", "in", float),
            ),
            args_model=_LowLevelController_set_setpoint_Args,
            reply_model=_LowLevelController_set_setpoint_Reply,
            has_result=False,
            raises=(InvalidSetpoint,),
            timeout_s=0.2,
            doc="New velocity set-points: surge [m/s] (+ forward), heave [m/s] (+ down), yaw [rad/s]\n(+ to starboard); pitch is always 0. They expire after setpoint_max_age_s.",
        ),
        "get_gains": OperationSpec(
            name="get_gains",
            method="get_gains",
            kind="operation",
            parameters=(ParameterSpec("dof", "in", ControlDof),),
            args_model=_LowLevelController_get_gains_Args,
            reply_model=_LowLevelController_get_gains_Reply,
            has_result=True,
            doc="Gains of one DOF (read online).",
        ),
        "set_gains": OperationSpec(
            name="set_gains",
            method="set_gains",
            kind="operation",
            parameters=(
                ParameterSpec("dof", "in", ControlDof),
                ParameterSpec("gains", "in", PidSettings),
            ),
            args_model=_LowLevelController_set_gains_Args,
            reply_model=_LowLevelController_set_gains_Reply,
            has_result=False,
            raises=(InvalidGains,),
            doc="Change the gains of one DOF online (the integral is kept, clamped to the new i_max).",
        ),
        "set_setpoint_max_age": OperationSpec(
            name="set_setpoint_max_age",
            method="set_setpoint_max_age",
            kind="operation",
            parameters=(ParameterSpec("age_s", "in", float),),
            args_model=_LowLevelController_set_setpoint_max_age_Args,
            reply_model=_LowLevelController_set_setpoint_max_age_Reply,
            has_result=False,
            raises=(InvalidGains,),
            doc="Maximum age of a set-point before it counts as zero [s] (default 1).",
        ),
        "enable_control": OperationSpec(
            name="enable_control",
            method="enable_control",
            kind="operation",
            parameters=(),
            args_model=_LowLevelController_enable_control_Args,
            reply_model=_LowLevelController_enable_control_Reply,
            has_result=False,
            doc="Start controlling again (PIDs reset; clears a latched leak stop once every sensor is dry).",
        ),
        "disable_control": OperationSpec(
            name="disable_control",
            method="disable_control",
            kind="operation",
            parameters=(),
            args_model=_LowLevelController_disable_control_Args,
            reply_model=_LowLevelController_disable_control_Reply,
            has_result=False,
            doc="Stop controlling: the thrusters are set to 0 once and then left alone.",
        ),
        "_get_state": OperationSpec(
            name="_get_state",
            method="state",
            kind="getter",
            parameters=(),
            args_model=_LowLevelController_get_state_Args,
            reply_model=_LowLevelController_get_state_Reply,
            has_result=True,
            allowed_when_disabled=True,
            doc="Internal variables of the last step.",
        ),
    },
    period_s=0.1,
    priority=40,
    published=("state",),
    exceptions={
        "controllers::InvalidGains": InvalidGains,
        "controllers::InvalidSetpoint": InvalidSetpoint,
    },
)


class LowLevelControllerSkeleton(Skeleton):
    """IDL interface ``controllers::LowLevelController``.

    Periodic thread: default period 0.1 s, priority 40.
    """

    interface = LOW_LEVEL_CONTROLLER_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def set_setpoint(self, surge: float, heave: float, yaw: float) -> None:
        """New velocity set-points: surge [m/s] (+ forward), heave [m/s] (+ down), yaw [rad/s]
        (+ to starboard); pitch is always 0. They expire after setpoint_max_age_s.

        Raises: InvalidSetpoint.
        """

    @abstractmethod
    def get_gains(self, dof: ControlDof) -> PidSettings:
        """Gains of one DOF (read online)."""

    @abstractmethod
    def set_gains(self, dof: ControlDof, gains: PidSettings) -> None:
        """Change the gains of one DOF online (the integral is kept, clamped to the new i_max).

        Raises: InvalidGains.
        """

    @abstractmethod
    def set_setpoint_max_age(self, age_s: float) -> None:
        """Maximum age of a set-point before it counts as zero [s] (default 1).

        Raises: InvalidGains.
        """

    @abstractmethod
    def enable_control(self) -> None:
        """Start controlling again (PIDs reset; clears a latched leak stop once every sensor is dry)."""

    @abstractmethod
    def disable_control(self) -> None:
        """Stop controlling: the thrusters are set to 0 once and then left alone."""

    @abstractmethod
    def state(self) -> LowLevelState:
        """Internal variables of the last step."""


class LowLevelControllerStub(Stub):
    """IDL interface ``controllers::LowLevelController``."""

    interface = LOW_LEVEL_CONTROLLER_INTERFACE

    def set_setpoint(
        self,
        surge: float,
        heave: float,
        yaw: float,
        *,
        timeout: float | None = None,
    ) -> None:
        """New velocity set-points: surge [m/s] (+ forward), heave [m/s] (+ down), yaw [rad/s]
        (+ to starboard); pitch is always 0. They expire after setpoint_max_age_s.

        Raises: InvalidSetpoint.
        """
        arguments = {"surge": surge, "heave": heave, "yaw": yaw}
        self._call["set_setpoint"](arguments, timeout)

    def get_gains(self, dof: ControlDof, *, timeout: float | None = None) -> PidSettings:
        """Gains of one DOF (read online)."""
        return self._call["get_gains"]({"dof": dof}, timeout).result

    def set_gains(
        self,
        dof: ControlDof,
        gains: PidSettings,
        *,
        timeout: float | None = None,
    ) -> None:
        """Change the gains of one DOF online (the integral is kept, clamped to the new i_max).

        Raises: InvalidGains.
        """
        self._call["set_gains"]({"dof": dof, "gains": gains}, timeout)

    def set_setpoint_max_age(self, age_s: float, *, timeout: float | None = None) -> None:
        """Maximum age of a set-point before it counts as zero [s] (default 1).

        Raises: InvalidGains.
        """
        self._call["set_setpoint_max_age"]({"age_s": age_s}, timeout)

    def enable_control(self, *, timeout: float | None = None) -> None:
        """Start controlling again (PIDs reset; clears a latched leak stop once every sensor is dry)."""
        self._call["enable_control"]({}, timeout)

    def disable_control(self, *, timeout: float | None = None) -> None:
        """Stop controlling: the thrusters are set to 0 once and then left alone."""
        self._call["disable_control"]({}, timeout)

    def state(self, *, timeout: float | None = None) -> LowLevelState:
        """Internal variables of the last step."""
        return self._call["_get_state"]({}, timeout).result
