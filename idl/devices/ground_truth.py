# Generated from idl/devices/ground_truth.idl by o2ca2 0.1 — do not edit.
"""Ground truth of the simulated world, for evaluation, plots and the supervision console ONLY:
no control or sensor object may use it (it is what the real robot could never know).
"""

from __future__ import annotations

from abc import abstractmethod
from typing import Annotated

from pydantic import Field

from idl.common.types import Pose, Velocity
from o2ca2.generated_runtime import IdlStruct, MaxLen, UInt32
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub, Tick

__all__ = [
    "GROUND_TRUTH_INTERFACE",
    "Contacts",
    "GroundTruthSkeleton",
    "GroundTruthStub",
    "Point",
    "WorldState",
]


class Contacts(IdlStruct):
    """IDL struct ``devices::Contacts``."""

    wall: UInt32 = 0
    """hull-wall contacts since the last reset"""
    floor: UInt32 = 0
    surface: UInt32 = 0
    target: UInt32 = 0
    """hull-target contacts (the target is moved by hand, not pushed)"""


class Point(IdlStruct):
    """A point of the tank frame {T}."""

    x: float = 0.0
    """[m]"""
    y: float = 0.0
    """[m]"""
    z: float = 0.0
    """[m]"""


class WorldState(IdlStruct):
    """IDL struct ``devices::WorldState``."""

    time_s: float = 0.0
    """simulation time since the last reset [s]"""
    stamp_s: float = 0.0
    """o2ca2 clock time of this state [s]"""
    pose: Pose = Field(default_factory=Pose)
    """robot pose in {T}"""
    velocity: Velocity = Field(default_factory=Velocity)
    """robot velocity in {R}"""
    target: Point = Field(default_factory=Point)
    """target centre in {T}"""
    scenario: str = ""
    """'static', 'moved' or 'circle'"""
    thrust_n: Annotated[list[float], MaxLen(4)] = Field(default_factory=list)
    """X1, X2, Z1, Z2 [N]"""
    speed_rpm: Annotated[list[float], MaxLen(4)] = Field(default_factory=list)
    """true rotor speeds [rpm]"""
    contacts: Contacts = Field(default_factory=Contacts)


class _GroundTruth_state_Args(IdlStruct):
    """Arguments of ``devices::GroundTruth::state``."""


class _GroundTruth_state_Reply(IdlStruct):
    """Reply of ``devices::GroundTruth::state``."""

    result: WorldState


class _GroundTruth_get_world_Args(IdlStruct):
    """Arguments of ``devices::GroundTruth::_get_world``."""


class _GroundTruth_get_world_Reply(IdlStruct):
    """Reply of ``devices::GroundTruth::_get_world``."""

    result: WorldState


_GROUND_TRUTH_IDL = (
    "@period(value=0.1) @priority(value=10) interface devices::GroundTruth {\n"
    "  @timeout(value=0.2) devices::WorldState state();\n"
    "  @published readonly attribute devices::WorldState world;\n"
    "};\n"
    "struct common::Pose {\n"
    '  @unit(value="m") double x;\n'
    '  @unit(value="m") double y;\n'
    '  @unit(value="m") double z;\n'
    '  @unit(value="rad") double roll;\n'
    '  @unit(value="rad") double pitch;\n'
    '  @unit(value="rad") double yaw;\n'
    "};\n"
    "struct common::Velocity {\n"
    '  @unit(value="m/s") double u;\n'
    '  @unit(value="m/s") double v;\n'
    '  @unit(value="m/s") double w;\n'
    '  @unit(value="rad/s") double p;\n'
    '  @unit(value="rad/s") double q;\n'
    '  @unit(value="rad/s") double r;\n'
    "};\n"
    "struct devices::Contacts {\n"
    "  uint32 wall;\n"
    "  uint32 floor;\n"
    "  uint32 surface;\n"
    "  uint32 target;\n"
    "};\n"
    "struct devices::Point {\n"
    '  @unit(value="m") double x;\n'
    '  @unit(value="m") double y;\n'
    '  @unit(value="m") double z;\n'
    "};\n"
    "struct devices::WorldState {\n"
    '  @unit(value="s") double time_s;\n'
    '  @unit(value="s") double stamp_s;\n'
    "  common::Pose pose;\n"
    "  common::Velocity velocity;\n"
    "  devices::Point target;\n"
    "  string scenario;\n"
    "  sequence<double, 4> thrust_n;\n"
    "  sequence<double, 4> speed_rpm;\n"
    "  devices::Contacts contacts;\n"
    "};\n"
)

GROUND_TRUTH_INTERFACE = InterfaceSpec(
    name="devices::GroundTruth",
    idl_text=_GROUND_TRUTH_IDL,
    version_hash="3ccc9fcd0d51be82",
    operations={
        "state": OperationSpec(
            name="state",
            method="state",
            kind="operation",
            parameters=(),
            args_model=_GroundTruth_state_Args,
            reply_model=_GroundTruth_state_Reply,
            has_result=True,
            timeout_s=0.2,
        ),
        "_get_world": OperationSpec(
            name="_get_world",
            method="world",
            kind="getter",
            parameters=(),
            args_model=_GroundTruth_get_world_Args,
            reply_model=_GroundTruth_get_world_Reply,
            has_result=True,
            allowed_when_disabled=True,
            doc="10 Hz",
        ),
    },
    period_s=0.1,
    priority=10,
    published=("world",),
)


class GroundTruthSkeleton(Skeleton):
    """IDL interface ``devices::GroundTruth``.

    Periodic thread: default period 0.1 s, priority 10.
    """

    interface = GROUND_TRUTH_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def state(self) -> WorldState:
        """IDL ``@timeout(value=0.2) devices::WorldState state();``."""

    @abstractmethod
    def world(self) -> WorldState:
        """10 Hz"""


class GroundTruthStub(Stub):
    """IDL interface ``devices::GroundTruth``."""

    interface = GROUND_TRUTH_INTERFACE

    def state(self, *, timeout: float | None = None) -> WorldState:
        """IDL ``@timeout(value=0.2) devices::WorldState state();``."""
        return self._call["state"]({}, timeout).result

    def world(self, *, timeout: float | None = None) -> WorldState:
        """10 Hz"""
        return self._call["_get_world"]({}, timeout).result
