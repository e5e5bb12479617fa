# Generated from idl/devices/simulation.idl by o2ca2 0.1 — do not edit.
"""Control of the URIS simulator (the object 'simulator'): it steps the physics every 10 ms of the
o2ca2 clock (so it follows the system's time scale) and takes a camera snapshot every 80 ms,
which the camera device objects of its process render; it shares its world with the device
objects (motor drivers, cameras, water sensors, ground truth) of its process.
"""

from __future__ import annotations

import enum
from abc import abstractmethod

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct, Int32, UInt32, UInt64
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub, Tick

__all__ = [
    "SIMULATION_INTERFACE",
    "BadRequest",
    "BadRequestFields",
    "PropellerFault",
    "SimulationSkeleton",
    "SimulationStatus",
    "SimulationStub",
]


class BadRequestFields(IdlStruct):
    """Members of the IDL exception ``devices::BadRequest``."""

    reason: str = ""


class BadRequest(IdlException):
    """An argument that would put the world in an impossible state (named in the reason)."""

    idl_name = "devices::BadRequest"
    fields_model = BadRequestFields
    reason: str


class PropellerFault(enum.IntEnum):
    """IDL enum ``devices::PropellerFault``."""

    PROPELLER_OK = 0
    PROPELLER_BLOCKED = 1
    PROPELLER_LOST = 2


class SimulationStatus(IdlStruct):
    """IDL struct ``devices::SimulationStatus``."""

    sim_time_s: float = 0.0
    """simulation time since the last reset [s]"""
    real_time_factor: float = 0.0
    """simulated time / o2ca2 clock time, over the last ~2 s"""
    paused: bool = False
    sunlight: bool = False
    """direct-sunlight shadow mode of the downward camera"""
    scenario: str = ""
    physics_steps: UInt64 = 0
    frames: UInt64 = 0
    """camera frames rendered (both cameras)"""
    lagging_steps: UInt64 = 0
    """physics steps dropped because the host was too slow"""
    seed: UInt32 = 0


class _Simulation_reset_Args(IdlStruct):
    """Arguments of ``devices::Simulation::reset``."""

    seed: Int32
    x: float
    y: float
    z: float
    yaw: float


class _Simulation_reset_Reply(IdlStruct):
    """Reply of ``devices::Simulation::reset``."""


class _Simulation_set_scenario_Args(IdlStruct):
    """Arguments of ``devices::Simulation::set_scenario``."""

    name: str
    x: float
    y: float
    z: float
    speed: float


class _Simulation_set_scenario_Reply(IdlStruct):
    """Reply of ``devices::Simulation::set_scenario``."""


class _Simulation_move_target_Args(IdlStruct):
    """Arguments of ``devices::Simulation::move_target``."""

    x: float
    y: float
    z: float
    speed: float


class _Simulation_move_target_Reply(IdlStruct):
    """Reply of ``devices::Simulation::move_target``."""


class _Simulation_inject_fault_Args(IdlStruct):
    """Arguments of ``devices::Simulation::inject_fault``."""

    thruster: str
    fault: PropellerFault


class _Simulation_inject_fault_Reply(IdlStruct):
    """Reply of ``devices::Simulation::inject_fault``."""


class _Simulation_set_leak_Args(IdlStruct):
    """Arguments of ``devices::Simulation::set_leak``."""

    sensor: str
    wet: bool


class _Simulation_set_leak_Reply(IdlStruct):
    """Reply of ``devices::Simulation::set_leak``."""


class _Simulation_set_sunlight_Args(IdlStruct):
    """Arguments of ``devices::Simulation::set_sunlight``."""

    on: bool


class _Simulation_set_sunlight_Reply(IdlStruct):
    """Reply of ``devices::Simulation::set_sunlight``."""


class _Simulation_pause_Args(IdlStruct):
    """Arguments of ``devices::Simulation::pause``."""


class _Simulation_pause_Reply(IdlStruct):
    """Reply of ``devices::Simulation::pause``."""


class _Simulation_resume_Args(IdlStruct):
    """Arguments of ``devices::Simulation::resume``."""


class _Simulation_resume_Reply(IdlStruct):
    """Reply of ``devices::Simulation::resume``."""


class _Simulation_status_Args(IdlStruct):
    """Arguments of ``devices::Simulation::status``."""


class _Simulation_status_Reply(IdlStruct):
    """Reply of ``devices::Simulation::status``."""

    result: SimulationStatus


_SIMULATION_IDL = (
    "@period(value=0.01) @priority(value=45) interface devices::Simulation {\n"
    "  @timeout(value=1.0) void reset(in int32 seed, in double x, in double y, in double z, in double yaw) raises (devices::BadRequest);\n"
    "  @timeout(value=0.5) void set_scenario(in string name, in double x, in double y, in double z, in double speed) raises (devices::BadRequest);\n"
    "  @timeout(value=0.5) void move_target(in double x, in double y, in double z, in double speed) raises (devices::BadRequest);\n"
    "  @timeout(value=0.5) void inject_fault(in string thruster, in devices::PropellerFault fault) raises (devices::BadRequest);\n"
    "  @timeout(value=0.5) void set_leak(in string sensor, in boolean wet) raises (devices::BadRequest);\n"
    "  @timeout(value=0.5) void set_sunlight(in boolean on);\n"
    "  @timeout(value=0.5) void pause();\n"
    "  @timeout(value=0.5) void resume();\n"
    "  @timeout(value=0.5) devices::SimulationStatus status();\n"
    "};\n"
    "exception devices::BadRequest {\n"
    "  string reason;\n"
    "};\n"
    "enum devices::PropellerFault { PROPELLER_OK=0, PROPELLER_BLOCKED=1, PROPELLER_LOST=2 };\n"
    "struct devices::SimulationStatus {\n"
    '  @unit(value="s") double sim_time_s;\n'
    "  double real_time_factor;\n"
    "  boolean paused;\n"
    "  boolean sunlight;\n"
    "  string scenario;\n"
    "  uint64 physics_steps;\n"
    "  uint64 frames;\n"
    "  uint64 lagging_steps;\n"
    "  uint32 seed;\n"
    "};\n"
)

SIMULATION_INTERFACE = InterfaceSpec(
    name="devices::Simulation",
    idl_text=_SIMULATION_IDL,
    version_hash="0e4befa9f4358218",
    operations={
        "reset": OperationSpec(
            name="reset",
            method="reset",
            kind="operation",
            parameters=(
                ParameterSpec("seed", "in", Int32),
                ParameterSpec("x", "in", float),
                ParameterSpec("y", "in", float),
                ParameterSpec("z", "in", float),
                ParameterSpec("yaw", "in", float),
            ),
            args_model=_Simulation_reset_Args,
            reply_model=_Simulation_reset_Reply,
            has_result=False,
            raises=(BadRequest,),
            timeout_s=1.0,
            doc="Back to the initial state; a new seed when seed >= 0; robot at x, y, z [m], yaw [rad].",
        ),
        "set_scenario": OperationSpec(
            name="set_scenario",
            method="set_scenario",
            kind="operation",
            parameters=(
                ParameterSpec("name", "in", str),
                ParameterSpec("x", "in", float),
                ParameterSpec("y", "in", float),
                ParameterSpec("z", "in", float),
                ParameterSpec("speed", "in", float),
            ),
            args_model=_Simulation_set_scenario_Args,
            reply_model=_Simulation_set_scenario_Reply,
            has_result=False,
            raises=(BadRequest,),
            timeout_s=0.5,
            doc="Target scenario: 'static' (x, y, z), 'moved' (to x, y, z at speed [m/s]; 0 = jump) or\n'circle' (radius = x [m], depth = z [m], speed [m/s]; y unused).",
        ),
        "move_target": OperationSpec(
            name="move_target",
            method="move_target",
            kind="operation",
            parameters=(
                ParameterSpec("x", "in", float),
                ParameterSpec("y", "in", float),
                ParameterSpec("z", "in", float),
                ParameterSpec("speed", "in", float),
            ),
            args_model=_Simulation_move_target_Args,
            reply_model=_Simulation_move_target_Reply,
            has_result=False,
            raises=(BadRequest,),
            timeout_s=0.5,
            doc="Move the target as a person would by hand ('moved' scenario).",
        ),
        "inject_fault": OperationSpec(
            name="inject_fault",
            method="inject_fault",
            kind="operation",
            parameters=(
                ParameterSpec("thruster", "in", str),
                ParameterSpec("fault", "in", PropellerFault),
            ),
            args_model=_Simulation_inject_fault_Args,
            reply_model=_Simulation_inject_fault_Reply,
            has_result=False,
            raises=(BadRequest,),
            timeout_s=0.5,
            doc="Propeller fault of thruster 'x1', 'x2', 'z1' or 'z2'.",
        ),
        "set_leak": OperationSpec(
            name="set_leak",
            method="set_leak",
            kind="operation",
            parameters=(ParameterSpec("sensor", "in", str), ParameterSpec("wet", "in", bool)),
            args_model=_Simulation_set_leak_Args,
            reply_model=_Simulation_set_leak_Reply,
            has_result=False,
            raises=(BadRequest,),
            timeout_s=0.5,
            doc="Water reaches a leak sensor (wet = true) or it is dried (false).",
        ),
        "set_sunlight": OperationSpec(
            name="set_sunlight",
            method="set_sunlight",
            kind="operation",
            parameters=(ParameterSpec("on", "in", bool),),
            args_model=_Simulation_set_sunlight_Args,
            reply_model=_Simulation_set_sunlight_Reply,
            has_result=False,
            timeout_s=0.5,
            doc="Direct-sunlight shadow mode of the downward camera.",
        ),
        "pause": OperationSpec(
            name="pause",
            method="pause",
            kind="operation",
            parameters=(),
            args_model=_Simulation_pause_Args,
            reply_model=_Simulation_pause_Reply,
            has_result=False,
            timeout_s=0.5,
        ),
        "resume": OperationSpec(
            name="resume",
            method="resume",
            kind="operation",
            parameters=(),
            args_model=_Simulation_resume_Args,
            reply_model=_Simulation_resume_Reply,
            has_result=False,
            timeout_s=0.5,
        ),
        "status": OperationSpec(
            name="status",
            method="status",
            kind="operation",
            parameters=(),
            args_model=_Simulation_status_Args,
            reply_model=_Simulation_status_Reply,
            has_result=True,
            timeout_s=0.5,
        ),
    },
    period_s=0.01,
    priority=45,
    exceptions={
        "devices::BadRequest": BadRequest,
    },
)


class SimulationSkeleton(Skeleton):
    """IDL interface ``devices::Simulation``.

    Periodic thread: default period 0.01 s, priority 45.
    """

    interface = SIMULATION_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def reset(self, seed: Int32, x: float, y: float, z: float, yaw: float) -> None:
        """Back to the initial state; a new seed when seed >= 0; robot at x, y, z [m], yaw [rad].

        Raises: BadRequest.
        """

    @abstractmethod
    def set_scenario(self, name: str, x: float, y: float, z: float, speed: float) -> None:
        """Target scenario: 'static' (x, y, z), 'moved' (to x, y, z at speed [m/s]; 0 = jump) or
        'circle' (radius = x [m], depth = z [m], speed [m/s]; y unused).

        Raises: BadRequest.
        """

    @abstractmethod
    def move_target(self, x: float, y: float, z: float, speed: float) -> None:
        """Move the target as a person would by hand ('moved' scenario).

        Raises: BadRequest.
        """

    @abstractmethod
    def inject_fault(self, thruster: str, fault: PropellerFault) -> None:
        """Propeller fault of thruster 'x1', 'x2', 'z1' or 'z2'.

        Raises: BadRequest.
        """

    @abstractmethod
    def set_leak(self, sensor: str, wet: bool) -> None:
        """Water reaches a leak sensor (wet = true) or it is dried (false).

        Raises: BadRequest.
        """

    @abstractmethod
    def set_sunlight(self, on: bool) -> None:
        """Direct-sunlight shadow mode of the downward camera."""

    @abstractmethod
    def pause(self) -> None:
        """IDL ``@timeout(value=0.5) void pause();``."""

    @abstractmethod
    def resume(self) -> None:
        """IDL ``@timeout(value=0.5) void resume();``."""

    @abstractmethod
    def status(self) -> SimulationStatus:
        """IDL ``@timeout(value=0.5) devices::SimulationStatus status();``."""


class SimulationStub(Stub):
    """IDL interface ``devices::Simulation``."""

    interface = SIMULATION_INTERFACE

    def reset(
        self,
        seed: Int32,
        x: float,
        y: float,
        z: float,
        yaw: float,
        *,
        timeout: float | None = None,
    ) -> None:
        """Back to the initial state; a new seed when seed >= 0; robot at x, y, z [m], yaw [rad].

        Raises: BadRequest.
        """
        arguments = {"seed": seed, "x": x, "y": y, "z": z, "yaw": yaw}
        self._call["reset"](arguments, timeout)

    def set_scenario(
        self,
        name: str,
        x: float,
        y: float,
        z: float,
        speed: float,
        *,
        timeout: float | None = None,
    ) -> None:
        """Target scenario: 'static' (x, y, z), 'moved' (to x, y, z at speed [m/s]; 0 = jump) or
        'circle' (radius = x [m], depth = z [m], speed [m/s]; y unused).

        Raises: BadRequest.
        """
        arguments = {"name": name, "x": x, "y": y, "z": z, "speed": speed}
        self._call["set_scenario"](arguments, timeout)

    def move_target(
        self,
        x: float,
        y: float,
        z: float,
        speed: float,
        *,
        timeout: float | None = None,
    ) -> None:
        """Move the target as a person would by hand ('moved' scenario).

        Raises: BadRequest.
        """
        self._call["move_target"]({"x": x, "y": y, "z": z, "speed": speed}, timeout)

    def inject_fault(
        self,
        thruster: str,
        fault: PropellerFault,
        *,
        timeout: float | None = None,
    ) -> None:
        """Propeller fault of thruster 'x1', 'x2', 'z1' or 'z2'.

        Raises: BadRequest.
        """
        self._call["inject_fault"]({"thruster": thruster, "fault": fault}, timeout)

    def set_leak(self, sensor: str, wet: bool, *, timeout: float | None = None) -> None:
        """Water reaches a leak sensor (wet = true) or it is dried (false).

        Raises: BadRequest.
        """
        self._call["set_leak"]({"sensor": sensor, "wet": wet}, timeout)

    def set_sunlight(self, on: bool, *, timeout: float | None = None) -> None:
        """Direct-sunlight shadow mode of the downward camera."""
        self._call["set_sunlight"]({"on": on}, timeout)

    def pause(self, *, timeout: float | None = None) -> None:
        """IDL ``@timeout(value=0.5) void pause();``."""
        self._call["pause"]({}, timeout)

    def resume(self, *, timeout: float | None = None) -> None:
        """IDL ``@timeout(value=0.5) void resume();``."""
        self._call["resume"]({}, timeout)

    def status(self, *, timeout: float | None = None) -> SimulationStatus:
        """IDL ``@timeout(value=0.5) devices::SimulationStatus status();``."""
        return self._call["status"]({}, timeout).result
