# Generated from idl/supervision/target_following_scenario.idl by o2ca2 0.1 — do not edit.
"""The fixed target-following scenario of the headless main job (thesis §7.1.2-7.1.3): it sets the
simulated world, runs the experiment phases against the high-level controller, records what
happens and writes the report. Evaluation only: it may read the simulator's ground truth.
"""

from __future__ import annotations

from abc import abstractmethod

from o2ca2.generated_runtime import IdlStruct, UInt32
from o2ca2.interface import InterfaceSpec, OperationSpec, Skeleton, Stub, Tick

__all__ = [
    "TARGET_FOLLOWING_SCENARIO_INTERFACE",
    "ScenarioProgress",
    "TargetFollowingScenarioSkeleton",
    "TargetFollowingScenarioStub",
]


class ScenarioProgress(IdlStruct):
    """Where the scenario is."""

    phase: str = ""
    """'starting', 'learning_yaw', ..., 'report', 'finished'"""
    elapsed_s: float = 0.0
    """o2ca2 clock time since the scenario started [s]"""
    phase_elapsed_s: float = 0.0
    """[s]"""
    iterations: UInt32 = 0
    """high-level steps recorded"""
    mean_reward_x_20: float = 0.0
    """mean of the last 20 rewards, X DOF"""
    mean_reward_yaw_20: float = 0.0
    """mean of the last 20 rewards, yaw DOF"""
    wall_contacts: UInt32 = 0
    finished: bool = False
    report_dir: str = ""
    """where the report is written (at the end)"""


class _TargetFollowingScenario_progress_Args(IdlStruct):
    """Arguments of ``supervision::TargetFollowingScenario::progress``."""


class _TargetFollowingScenario_progress_Reply(IdlStruct):
    """Reply of ``supervision::TargetFollowingScenario::progress``."""

    result: ScenarioProgress


_TARGET_FOLLOWING_SCENARIO_IDL = (
    "@period(value=0.3) @priority(value=5) interface supervision::TargetFollowingScenario {\n"
    "  @timeout(value=0.5) supervision::ScenarioProgress progress();\n"
    "};\n"
    "struct supervision::ScenarioProgress {\n"
    "  string phase;\n"
    '  @unit(value="s") double elapsed_s;\n'
    '  @unit(value="s") double phase_elapsed_s;\n'
    "  uint32 iterations;\n"
    "  double mean_reward_x_20;\n"
    "  double mean_reward_yaw_20;\n"
    "  uint32 wall_contacts;\n"
    "  boolean finished;\n"
    "  string report_dir;\n"
    "};\n"
)

TARGET_FOLLOWING_SCENARIO_INTERFACE = InterfaceSpec(
    name="supervision::TargetFollowingScenario",
    idl_text=_TARGET_FOLLOWING_SCENARIO_IDL,
    version_hash="5c68b93ac4564f6b",
    operations={
        "progress": OperationSpec(
            name="progress",
            method="progress",
            kind="operation",
            parameters=(),
            args_model=_TargetFollowingScenario_progress_Args,
            reply_model=_TargetFollowingScenario_progress_Reply,
            has_result=True,
            timeout_s=0.5,
        ),
    },
    period_s=0.3,
    priority=5,
)


class TargetFollowingScenarioSkeleton(Skeleton):
    """IDL interface ``supervision::TargetFollowingScenario``.

    Periodic thread: default period 0.3 s, priority 5.
    """

    interface = TARGET_FOLLOWING_SCENARIO_INTERFACE

    @abstractmethod
    def step(self, tick: Tick) -> None:
        """One step of the periodic thread, every period (see ``tick``)."""

    @abstractmethod
    def progress(self) -> ScenarioProgress:
        """IDL ``@timeout(value=0.5) supervision::ScenarioProgress progress();``."""


class TargetFollowingScenarioStub(Stub):
    """IDL interface ``supervision::TargetFollowingScenario``."""

    interface = TARGET_FOLLOWING_SCENARIO_INTERFACE

    def progress(self, *, timeout: float | None = None) -> ScenarioProgress:
        """IDL ``@timeout(value=0.5) supervision::ScenarioProgress progress();``."""
        return self._call["progress"]({}, timeout).result
