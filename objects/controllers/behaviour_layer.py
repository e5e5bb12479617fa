"""The behaviour-based layer of the target-following task (thesis §7.1, Fig. 7.1), without I/O.

One :meth:`BehaviourLayer.step` per high-level period (0.3 s): the four behaviours of
:mod:`objects.controllers.behaviours` turn the latest observations into responses, three HHCNs
(k = 2) coordinate them by priority (wall avoidance > teleoperation > target recovery > target
following), and the coordinated normalized action is rescaled to velocity set-points for the
low-level controller:

* surge [m/s] = v_x · ``surge_max_mps``; yaw [rad/s] = v_yaw · ``yaw_max_radps``;
* heave [m/s] holds an intermediate depth (thesis §7.1: "the low-level controller maintained the
  robot at an intermediate depth"): w = clip(``depth_gain`` · (``depth_m`` − z), ±``heave_max_mps``)
  from the localization depth z [m, down], 0 without a valid pose.

The SONQL actions of the target-following behaviour are obtained by the caller (they need remote
calls) and passed in; the layer remembers the last coordinated action, which is the action the
SONQL learners must be told was executed (off-policy, thesis §5.5).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from objects.controllers.behaviours import (
    TASK_PRIORITIES,
    Pose2D,
    TargetFollowing,
    TargetRecovery,
    Teleoperation,
    WallAvoidance,
)
from objects.controllers.coordination import Coordinator, Response

__all__ = ["BehaviourLayer", "LayerConfig", "LayerStep", "TargetObservation"]


@dataclass(frozen=True)
class TargetObservation:
    """Target tracking output (thesis §6.2.2): normalized position f and its rate fv [1/s]."""

    detected: bool
    f_x: float = 0.0
    f_y: float = 0.0
    fv_x: float = 0.0
    fv_y: float = 0.0

    @property
    def usable(self) -> bool:
        values = (self.f_x, self.f_y, self.fv_x, self.fv_y)
        return self.detected and all(math.isfinite(v) for v in values)


@dataclass(frozen=True)
class LayerConfig:
    """Rescaling, depth hold and behaviour parameters (defaults: URIS in its Ø4.5 m tank)."""

    surge_max_mps: float = 0.3
    yaw_max_radps: float = 0.3
    heave_max_mps: float = 0.1
    depth_m: float = 0.6
    depth_gain: float = 0.5  # [1/s]
    k: int = 2
    tank_radius_m: float = 2.25
    wall_t_min_m: float = 0.5
    wall_t_max_m: float = 0.8
    teleoperation_max_age_s: float = 1.0
    recovery_yaw: float = 0.8


@dataclass(frozen=True)
class LayerStep:
    """Everything one step produced: responses by behaviour name, final response, set-points."""

    responses: Mapping[str, Response]
    final: Response
    surge_mps: float
    heave_mps: float
    yaw_radps: float
    wall_distance_m: float | None
    enabled: Mapping[str, bool] = field(default_factory=dict)


class BehaviourLayer:
    """Behaviours + hybrid coordinator + rescaling for the target-following task."""

    def __init__(self, config: LayerConfig | None = None) -> None:
        self.config = config or LayerConfig()
        c = self.config
        self.wall = WallAvoidance(c.tank_radius_m, c.wall_t_min_m, c.wall_t_max_m)
        self.teleoperation = Teleoperation(c.teleoperation_max_age_s)
        self.recovery = TargetRecovery(c.recovery_yaw)
        self.following = TargetFollowing()
        self.coordinator = Coordinator(TASK_PRIORITIES, dims=3, k=c.k)
        self.enabled: dict[str, bool] = dict.fromkeys(TASK_PRIORITIES, True)
        self.last_action: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self.following_dofs: tuple[bool, bool] = (True, True)  # surge, yaw of target following

    def set_enabled(self, behaviour: str, enabled: bool) -> None:
        if behaviour not in self.enabled:
            raise ValueError(f"unknown behaviour {behaviour!r}, expected one of {TASK_PRIORITIES}")
        self.enabled[behaviour] = enabled

    def set_wall_band(self, t_min_m: float, t_max_m: float) -> None:
        """Wall avoidance's thresholds [m] from now on (ValueError if not 0 ≤ t_min_m < t_max_m
        ≤ the tank's radius)."""
        self.wall = WallAvoidance(self.config.tank_radius_m, t_min_m, t_max_m)

    def step(
        self,
        now_s: float,
        pose: Pose2D | None,
        depth_m: float | None,
        target: TargetObservation | None,
        sonql_actions: tuple[float, float] | None,
    ) -> LayerStep:
        """One coordination step. ``target`` None: tracking unavailable (recovery and following
        are inactive: nothing is known about the target); ``sonql_actions`` (v_x, v_yaw) None:
        the learners did not answer (following inactive)."""
        detected = target is not None and target.usable
        if sonql_actions is not None:
            sonql_actions = (
                sonql_actions[0] if self.following_dofs[0] else 0.0,
                sonql_actions[1] if self.following_dofs[1] else 0.0,
            )
        if target is not None and detected:
            self.recovery.observe(True, target.f_y, target.f_x, pose)
        inactive = Response.inactive(3)
        responses = {
            "wall_avoidance": self.wall.response(pose),
            "teleoperation": self.teleoperation.response(now_s),
            "target_recovery": self.recovery.response(detected, pose)
            if target is not None
            else inactive,
            "target_following": self.following.response(
                detected,
                *(sonql_actions if sonql_actions is not None else (None, None)),
            ),
        }
        responses = {name: (r if self.enabled[name] else inactive) for name, r in responses.items()}
        final = self.coordinator.coordinate(responses).final
        surge, _, yaw = final.action
        self.last_action = (surge, 0.0, yaw)
        c = self.config
        heave = 0.0
        if pose is not None and pose.usable and depth_m is not None and math.isfinite(depth_m):
            heave = max(
                -c.heave_max_mps, min(c.heave_max_mps, c.depth_gain * (c.depth_m - depth_m))
            )
        usable_pose = pose is not None and pose.usable
        return LayerStep(
            responses=responses,
            final=final,
            surge_mps=surge * c.surge_max_mps,
            heave_mps=heave,
            yaw_radps=yaw * c.yaw_max_radps,
            wall_distance_m=self.wall.wall_distance_m(pose) if usable_pose and pose else None,
            enabled=dict(self.enabled),
        )
