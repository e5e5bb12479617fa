"""The four behaviours of the target-following task (thesis §7.1), as pure state/response objects.

Every behaviour returns a :class:`~objects.controllers.coordination.Response` whose action has the
three components of :data:`DOFS` = (surge, heave, yaw), normalized to [-1, 1] (thesis: v_i =
(v_x, 0, v_yaw); heave is never commanded by the behaviours of this task). Sign conventions are
those of the URIS body frame (x forward, y starboard, z down): +surge is forward, +yaw turns to
starboard (clockwise seen from above). The target tracking variables follow thesis §6.2.2: f_x ∈
[-1, 1] grows with distance (−1 = target as large as it gets, +1 = as small as it gets) and f_y ∈
[-1, 1] is the horizontal image angle, positive when the target is to starboard (right).

Missing or invalid inputs make a behaviour inactive; they never raise.

Priorities (highest first, :data:`TASK_PRIORITIES`): wall avoidance > teleoperation > target
recovery > target following.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from objects.controllers.coordination import Response

__all__ = [
    "DOFS",
    "TASK_PRIORITIES",
    "Pose2D",
    "TargetFollowing",
    "TargetRecovery",
    "Teleoperation",
    "WallAvoidance",
]

DOFS: tuple[str, str, str] = ("surge", "heave", "yaw")
TASK_PRIORITIES: tuple[str, ...] = (
    "wall_avoidance",
    "teleoperation",
    "target_recovery",
    "target_following",
)
_INACTIVE = Response.inactive(len(DOFS))


@dataclass(frozen=True)
class Pose2D:
    """Horizontal pose in the tank frame: x, y [m], yaw [rad], and whether it is valid."""

    x_m: float
    y_m: float
    yaw_rad: float
    valid: bool = True

    @property
    def usable(self) -> bool:
        return self.valid and all(math.isfinite(v) for v in (self.x_m, self.y_m, self.yaw_rad))


@dataclass
class WallAvoidance:
    """Keeps the robot away from the circular tank wall (thesis §7.1, Fig. 7.2).

    d_w is the distance [m] from the robot's centre to the wall: ``tank_radius_m`` minus the
    distance from the tank centre (``centre_x_m``, ``centre_y_m`` in the localization frame).
    Activation: 0 when d_w ≥ t_max_m, 1 when d_w ≤ t_min_m, linear in between. Action: the unit
    vector from the robot towards the tank centre, expressed in the body frame and split by the
    yaw angle into surge = cos β and yaw = sin β, β being the bearing of the centre relative to the
    heading (so the robot backs off and turns towards the centre). Defaults: URIS tank Ø4.5 m;
    full activation 0.5 m from the wall (0.325 m between hull and wall), so that approaching a
    0.2 m target placed against the wall the robot is stopped before touching it (thesis §7.1.2),
    and inactive from 0.8 m, so that following that target at f_x = -0.25 (about 0.73 m) is not
    disturbed.
    """

    tank_radius_m: float = 2.25
    t_min_m: float = 0.5
    t_max_m: float = 0.8
    centre_x_m: float = 0.0
    centre_y_m: float = 0.0

    def __post_init__(self) -> None:
        if not (0.0 <= self.t_min_m < self.t_max_m <= self.tank_radius_m):
            raise ValueError(
                "WallAvoidance: need 0 <= t_min_m < t_max_m <= tank_radius_m, got "
                f"{self.t_min_m}, {self.t_max_m}, {self.tank_radius_m}"
            )

    def wall_distance_m(self, pose: Pose2D) -> float:
        """d_w [m]: distance from the robot centre to the wall (negative outside the tank)."""
        r = math.hypot(pose.x_m - self.centre_x_m, pose.y_m - self.centre_y_m)
        return self.tank_radius_m - r

    def activation(self, wall_distance_m: float) -> float:
        """a_w for a wall distance d_w [m]."""
        if wall_distance_m >= self.t_max_m:
            return 0.0
        if wall_distance_m <= self.t_min_m:
            return 1.0
        return (self.t_max_m - wall_distance_m) / (self.t_max_m - self.t_min_m)

    def response(self, pose: Pose2D | None) -> Response:
        """r_w for the current pose; inactive without a usable pose."""
        if pose is None or not pose.usable:
            return _INACTIVE
        a = self.activation(self.wall_distance_m(pose))
        if a == 0.0:
            return _INACTIVE
        dx, dy = self.centre_x_m - pose.x_m, self.centre_y_m - pose.y_m
        if math.hypot(dx, dy) < 1e-9:
            return _INACTIVE  # only reachable with t_max_m == tank_radius_m
        bearing = _wrap(math.atan2(dy, dx) - pose.yaw_rad)
        return Response.saturated(a, (math.cos(bearing), 0.0, math.sin(bearing)))


@dataclass
class Teleoperation:
    """Operator commands (thesis §7.1): active while commands are fresh.

    :meth:`command` stores surge and yaw in [-1, 1] (forward/backward and left/right of the
    joystick) and the time they arrived [s]; the behaviour is fully active (a_t = 1) for
    ``max_age_s`` [s] after each command, then inactive. A command with ``active=False`` (joystick
    released) makes it inactive at once.
    """

    max_age_s: float = 1.0
    _surge: float = 0.0
    _yaw: float = 0.0
    _stamp_s: float | None = None

    def command(self, surge: float, yaw: float, now_s: float, active: bool = True) -> None:
        if not (math.isfinite(surge) and math.isfinite(yaw)):
            raise ValueError(
                f"Teleoperation.command: surge and yaw must be finite, got {surge}, {yaw}"
            )
        if not (-1.0 <= surge <= 1.0 and -1.0 <= yaw <= 1.0):
            raise ValueError(
                f"Teleoperation.command: surge and yaw must be in [-1, 1], got {surge}, {yaw}"
            )
        self._surge, self._yaw = surge, yaw
        self._stamp_s = now_s if active else None

    def response(self, now_s: float) -> Response:
        if self._stamp_s is None or now_s - self._stamp_s > self.max_age_s:
            return _INACTIVE
        return Response.saturated(1.0, (self._surge, 0.0, self._yaw))


@dataclass
class TargetRecovery:
    """Turns towards where the target was last seen when it is lost (thesis §7.1).

    Active (a_r = 1) only while the target is not detected; the action is a constant yaw of
    ±``yaw_action`` (0.8) towards where the target was last detected.

    "Where" is remembered in the tank frame when a pose is available: at each detection the
    target's position is estimated from the robot pose, the bearing θ = atan(f_y · tan(½ FOV))
    and the range d = ``size_constant_px_m`` / size, the size being f_x mapped back through the
    tracker's linear size map (``size_min_px`` at f_x = +1, ``size_max_px`` at −1). While the
    target is lost, the spin goes to the side on which that point lies *now*, relative to the
    current pose. Without a pose (or before any pose) it uses the sign of the last detected f_y
    (starboard if never seen), as the thesis states it. Turning to where the target is, rather than
    to the side it left the image by, matters once another behaviour (wall avoidance) has turned the
    robot meanwhile: the two then cooperate instead of cancelling each other (the limit cycle of
    docs/controllers.md). Once the robot has faced that point (bearing within half the field of
    view) without finding the target, the point is stale (the target has moved): the spin keeps
    its direction until the target is seen, sweeping the whole tank as the thesis's constant spin
    does (re-deciding the side there would swing the robot about the empty point for ever).
    """

    yaw_action: float = 0.8
    half_fov_rad: float = math.radians(28.5)  # forward camera, 57° horizontal field of view
    size_min_px: float = 23.6  # tracker size map: f_x = +1
    size_max_px: float = 144.4  # tracker size map: f_x = -1
    size_constant_px_m: float = 71.0  # target size [px] × distance [m] (0.2 m sphere, 384 px)
    _last_side: float = 1.0
    _last_seen_xy: tuple[float, float] | None = None
    _side: float | None = None  # the spin's direction since the target was lost
    _stale: bool = False  # the last-seen point was faced without finding the target

    def observe(
        self,
        detected: bool,
        f_y: float | None,
        f_x: float | None = None,
        pose: Pose2D | None = None,
    ) -> None:
        """Remember where the target is while detected (side; tank-frame point with a pose)."""
        if not (detected and f_y is not None and math.isfinite(f_y)):
            return
        self._side, self._stale = None, False
        if f_y != 0.0:
            self._last_side = 1.0 if f_y > 0.0 else -1.0
        if pose is None or not pose.usable or f_x is None or not math.isfinite(f_x):
            self._last_seen_xy = None
            return
        fx = max(-1.0, min(1.0, f_x))
        size = self.size_min_px + (1.0 - fx) / 2.0 * (self.size_max_px - self.size_min_px)
        distance = self.size_constant_px_m / size
        heading = pose.yaw_rad + math.atan(f_y * math.tan(self.half_fov_rad))
        self._last_seen_xy = (
            pose.x_m + distance * math.cos(heading),
            pose.y_m + distance * math.sin(heading),
        )

    @property
    def last_side(self) -> float:
        """+1 if the target was last seen to starboard, -1 to port."""
        return self._last_side

    @property
    def last_seen_xy(self) -> tuple[float, float] | None:
        """Estimated tank-frame position [m] of the target at its last detection, if known."""
        return self._last_seen_xy

    def side(self, pose: Pose2D | None = None) -> float:
        """+1 (starboard) or -1 (port): the turn that faces the last-seen target soonest, kept
        once that point has been faced (stale)."""
        side = self._side if self._side is not None else self._last_side
        if self._stale:
            return side
        if pose is not None and pose.usable and self._last_seen_xy is not None:
            dx, dy = self._last_seen_xy[0] - pose.x_m, self._last_seen_xy[1] - pose.y_m
            if math.hypot(dx, dy) > 1e-6:
                bearing = _wrap(math.atan2(dy, dx) - pose.yaw_rad)
                if abs(bearing) < self.half_fov_rad and self._side is not None:
                    self._stale = True  # faced it, not there: keep turning
                elif bearing != 0.0:
                    side = 1.0 if bearing > 0.0 else -1.0
        self._side = side
        return side

    def response(self, detected: bool, pose: Pose2D | None = None) -> Response:
        if detected:
            return _INACTIVE
        return Response.saturated(1.0, (0.0, 0.0, self.side(pose) * self.yaw_action))


@dataclass
class TargetFollowing:
    """Follows the target with the two SONQL actions (thesis §7.1.1): a_f = 1 while detected."""

    def response(self, detected: bool, surge: float | None, yaw: float | None) -> Response:
        """r_f from the X-DOF action v_{f,x} and the yaw-DOF action v_{f,yaw}, each in [-1, 1]."""
        if not detected or surge is None or yaw is None:
            return _INACTIVE
        if not (math.isfinite(surge) and math.isfinite(yaw)):
            return _INACTIVE
        clip = lambda v: max(-1.0, min(1.0, v))  # noqa: E731
        return Response.saturated(1.0, (clip(surge), 0.0, clip(yaw)))


def _wrap(angle_rad: float) -> float:
    """Wrap an angle to (-π, π]."""
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))
