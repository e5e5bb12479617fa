"""Monitoring data: what the plots show, extracted from whatever the objects publish.

The console subscribes to the published attributes of the high-level controller (behaviour
responses and the coordinated response), the SONQL objects (rewards) and the simulator's ground
truth or localization (robot pose, target). Their exact shapes belong to those objects, so the
extractors here look for the documented field names anywhere in a sample (see docs/console.md):

* a *response* is a mapping with ``activation`` and an ``action`` (a list, or ``surge``/``yaw``);
  behaviour responses sit under ``behaviours`` (a mapping by name, or a list with ``name``) or
  directly at the top level by name (``controllers::HighLevelState``), the coordinated one under
  ``coordinated`` / ``final`` / ``output``;
* a *reward* is a number named ``reward`` or ``last_reward`` (with ``mean_reward_20`` when the
  object publishes it, else the console computes the mean of the last 20);
* a *pose* is a mapping with numbers ``x``, ``y`` (and ``yaw``), not under a ``target`` key; the
  *target* is a mapping with ``x``, ``y`` under a key containing ``target``.
"""

from __future__ import annotations

import math
import threading
from collections import deque
from collections.abc import Mapping
from typing import Any

__all__ = [
    "MonitorStore",
    "find_behaviour_flags",
    "find_pose",
    "find_responses",
    "find_reward",
    "find_target",
]

Response = tuple[float, tuple[float, ...]]
_FINAL_KEYS = ("coordinated", "final", "output", "coordination", "combined")
_BEHAVIOUR_KEYS = ("behaviours", "behaviors", "responses")


def _num(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value) if math.isfinite(value) else None


def _response(value: Any) -> Response | None:
    if not isinstance(value, Mapping) or _num(value.get("activation")) is None:
        return None
    action = value.get("action")
    if isinstance(action, Mapping):
        action = [action.get("surge", 0.0), action.get("yaw", 0.0)]
    elif isinstance(action, list | tuple):
        action = list(action)
        if len(action) == 3:  # (surge, heave, yaw): the task's DOFs
            action = [action[0], action[2]]
    else:
        action = [value.get("surge", 0.0), value.get("yaw", 0.0)]
    numbers = tuple(_num(a) or 0.0 for a in action)
    return float(value["activation"]), numbers


def find_responses(sample: Any) -> tuple[dict[str, Response], Response | None]:
    """Behaviour responses by name and the coordinated response found in ``sample``."""
    behaviours: dict[str, Response] = {}
    final: Response | None = None
    if not isinstance(sample, Mapping):
        return behaviours, final
    for key in _BEHAVIOUR_KEYS:
        group = sample.get(key)
        if isinstance(group, Mapping):
            for name, value in group.items():
                if (r := _response(value)) is not None:
                    behaviours[str(name)] = r
        elif isinstance(group, list):
            for value in group:
                if isinstance(value, Mapping) and (r := _response(value)) is not None:
                    behaviours[str(value.get("name", len(behaviours)))] = r
    for key in _FINAL_KEYS:
        if (r := _response(sample.get(key))) is not None:
            final = r
            break
    if not behaviours:  # one response per behaviour at the top level (controllers::HighLevelState)
        for key, value in sample.items():
            if key not in _FINAL_KEYS and (r := _response(value)) is not None:
                behaviours[str(key)] = r
    if not behaviours and final is None:
        for value in sample.values():
            if isinstance(value, Mapping) and (
                any(k in value for k in _BEHAVIOUR_KEYS) or any(k in value for k in _FINAL_KEYS)
            ):
                return find_responses(value)
    return behaviours, final


def find_behaviour_flags(sample: Any) -> dict[str, bool | None]:
    """Behaviour names and their ``enabled`` flag (None when not published) in ``sample``."""
    flags: dict[str, bool | None] = {}
    if not isinstance(sample, Mapping):
        return flags
    groups = [sample.get(key) for key in _BEHAVIOUR_KEYS if sample.get(key) is not None]
    if not groups:
        groups = [{k: v for k, v in sample.items() if k not in _FINAL_KEYS}]
    for group in groups:
        items = (
            list(group.items())
            if isinstance(group, Mapping)
            else [(v.get("name"), v) for v in group if isinstance(v, Mapping)]
            if isinstance(group, list)
            else []
        )
        for name, value in items:
            if isinstance(value, Mapping) and name is not None and "activation" in value:
                enabled = value.get("enabled")
                flags[str(name)] = enabled if isinstance(enabled, bool) else None
    return flags


def find_reward(sample: Any, depth: int = 3) -> float | None:
    """The reward in ``sample`` (``reward`` or ``last_reward``), searching nested mappings."""
    if _num(sample) is not None and depth == 3:
        return _num(sample)
    if not isinstance(sample, Mapping) or depth < 0:
        return None
    for key in ("reward", "last_reward"):
        if (n := _num(sample.get(key))) is not None:
            return n
    for value in sample.values():
        if isinstance(value, Mapping) and (n := find_reward(value, depth - 1)) is not None:
            return n
    return None


def _xy(value: Any) -> tuple[float, float, float | None] | None:
    if not isinstance(value, Mapping):
        return None
    x, y = _num(value.get("x", value.get("x_m"))), _num(value.get("y", value.get("y_m")))
    if x is None or y is None:
        return None
    yaw = _num(value.get("yaw", value.get("yaw_rad", value.get("psi"))))
    return x, y, yaw


def find_pose(sample: Any, depth: int = 3) -> tuple[float, float, float | None] | None:
    """Robot ``(x, y, yaw)`` [m, m, rad] in ``sample`` (never under a ``target`` key)."""
    if (p := _xy(sample)) is not None:
        return p
    if not isinstance(sample, Mapping) or depth <= 0:
        return None
    preferred = [k for k in ("pose", "robot", "robot_pose", "odometry", "truth") if k in sample]
    others = [k for k in sample if k not in preferred and "target" not in str(k).lower()]
    for key in preferred + others:
        if (p := find_pose(sample[key], depth - 1)) is not None:
            return p
    return None


def find_target(sample: Any, depth: int = 3) -> tuple[float, float] | None:
    """Target ``(x, y)`` [m] in ``sample``: under a key containing ``target``."""
    if not isinstance(sample, Mapping) or depth <= 0:
        return None
    for key, value in sample.items():
        if "target" in str(key).lower():
            if (p := _xy(value)) is not None:
                return p[0], p[1]
            if (p := find_pose(value, 2)) is not None:
                return p[0], p[1]
    for value in sample.values():
        if isinstance(value, Mapping) and (t := find_target(value, depth - 1)) is not None:
            return t
    return None


class MonitorStore:
    """Bounded histories for the plots, fed from subscription callbacks (thread-safe)."""

    def __init__(self, history: int = 200, trail: int = 400) -> None:
        self.history = history
        self._lock = threading.Lock()
        self.activations: dict[str, deque[float]] = {}
        self.actions: dict[str, deque[float]] = {"surge": deque(maxlen=history)}
        self.actions["yaw"] = deque(maxlen=history)
        self.final_activation: deque[float] = deque(maxlen=history)
        self.rewards: dict[str, deque[float]] = {}
        self.reward_means: dict[str, deque[float]] = {}
        self._reward_window: dict[str, deque[float]] = {}
        self.trail: deque[tuple[float, float]] = deque(maxlen=trail)
        self.pose: tuple[float, float, float | None] | None = None
        self.target: tuple[float, float] | None = None
        self.pose_source = ""
        self.updates = 0
        self._flags: dict[str, bool | None] = {}

    def behaviour_flags(self) -> dict[str, bool | None]:
        """The high-level controller's behaviours (in published order) and enabled flags."""
        with self._lock:
            return dict(self._flags)

    def on_controller(self, sample: Any) -> None:
        """A high-level controller sample: behaviour activations and the coordinated action."""
        behaviours, final = find_responses(sample)
        if not behaviours and final is None:
            return
        flags = find_behaviour_flags(sample) or {name: None for name in behaviours}
        with self._lock:
            self._flags = flags
            for name, (activation, _) in behaviours.items():
                self.activations.setdefault(name, deque(maxlen=self.history)).append(activation)
            if final is not None:
                self.final_activation.append(final[0])
                action = final[1] + (0.0, 0.0)
                self.actions["surge"].append(action[0])
                self.actions["yaw"].append(action[1])
            self.updates += 1

    def on_reward(self, source: str, sample: Any) -> None:
        """A SONQL sample: its reward, and the mean of the last 20 rewards."""
        reward = find_reward(sample)
        if reward is None:
            return
        published = _num(sample.get("mean_reward_20")) if isinstance(sample, Mapping) else None
        with self._lock:
            window = self._reward_window.setdefault(source, deque(maxlen=20))
            window.append(reward)
            self.rewards.setdefault(source, deque(maxlen=self.history)).append(reward)
            means = self.reward_means.setdefault(source, deque(maxlen=self.history))
            means.append(published if published is not None else sum(window) / len(window))
            self.updates += 1

    def on_pose(self, source: str, sample: Any, truth: bool) -> None:
        """A ground-truth (``truth``) or localization sample: robot pose and target."""
        if not truth and self.pose_source.startswith("truth"):
            return  # ground truth, when present, wins
        pose, target = find_pose(sample), find_target(sample)
        with self._lock:
            if pose is not None:
                self.pose = pose
                self.trail.append((pose[0], pose[1]))
                self.pose_source = ("truth " if truth else "") + source
            if target is not None:
                self.target = target
            self.updates += 1

    def snapshot(self) -> dict[str, Any]:
        """Copies of every series (lists) for drawing."""
        with self._lock:
            return {
                "activations": {k: list(v) for k, v in self.activations.items()},
                "final_activation": list(self.final_activation),
                "actions": {k: list(v) for k, v in self.actions.items()},
                "rewards": {k: list(v) for k, v in self.rewards.items()},
                "reward_means": {k: list(v) for k, v in self.reward_means.items()},
                "trail": list(self.trail),
                "pose": self.pose,
                "target": self.target,
                "pose_source": self.pose_source,
            }
