"""The set-up and the criterion of the thesis's learning experiments (§7.1.2, Fig. 7.4 and 7.7).

Shared by the in-process experiments (:mod:`.experiments`) and the deployed scenario
(:mod:`.scenario`), so both start, test and judge the same way:

* the start: robot at the tank centre, the target static next to the wall (x = 2.1 m); for the
  X DOF the robot faces it, for the yaw DOF the target starts 20° to starboard (r = −1);
* the teleoperation test after learning: a command held for a while, then released;
* the following (Fig. 7.11–7.12): the robot at the tank centre with the target at the learnt
  distance in front of it, then moved by hand to a circle about the tank axis and round it;
* the coordination test (Fig. 7.13): the robot with its back to the wall follows the target,
  which is then pushed towards it;
* the task (following, Fig. 7.11–7.12, and the coordination test): both learners exploit what
  they learnt, ε = :data:`TASK_EPSILON`; they go on learning, in the coordination test as
  :data:`PUSH_LEARNING`;
* the criterion (:func:`iterations_to_learn`): the first iteration at which the mean of the last
  20 rewards reaches 0.9 — "near 1" — during learning, with ε = 0.3; the thesis's figures are
  :data:`THESIS_ITERATIONS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from objects.supervision.plots import running_mean_20

__all__ = [
    "CIRCLE_RADIUS_M",
    "CIRCLE_SPEED_MPS",
    "FAR_END_STATE",
    "FOLLOW_ROBOT_START",
    "FOLLOW_TARGET_START_M",
    "LEARNER_SEED_BASE",
    "NEAR_END_STATE",
    "PUSH_LEARNING",
    "PUSH_ROBOT_START",
    "PUSH_TARGET_END_M",
    "PUSH_TARGET_START_M",
    "START_YAW_RAD",
    "TARGET_NEAR_WALL_M",
    "TASK_EPSILON",
    "TASK_WALL_BAND_M",
    "TELEOP",
    "THESIS_ITERATIONS",
    "greedy_surge",
    "iterations_to_learn",
    "move_out_s",
]

TARGET_NEAR_WALL_M = (2.1, 0.0, 0.6)  # [m] the thesis's start: target next to the wall
START_YAW_RAD = {"x": 0.0, "yaw": -0.35}  # robot heading per DOF: yaw starts with r = -1
TELEOP = {"x": (-1.0, 0.0, 4.0), "yaw": (0.0, 1.0, 1.5)}  # surge, yaw, duration [s] per DOF
# the following's start: the robot at the tank centre (over the coded mark at (0, 0)), facing +x,
# the target at the learnt distance in front of it (0.95 m, as the push's). From the learning's
# start instead (the target 2.1 m away, f_x ≈ 0.73) the greedy X policy backs off in about half
# the deployed seeds (the far end, docs/results/target-following-deployed.md §13), and the circle
# then measured the far end again rather than the following
FOLLOW_ROBOT_START = (0.0, 0.0, 0.6, 0.0)  # x, y, z [m], yaw [rad]
FOLLOW_TARGET_START_M = (0.95, 0.0, 0.6)
# the target's circle about the tank axis: a follower 0.95 m behind it runs on an inner circle
# of about 1.0 m, out of wall avoidance (tank 2.25 m, t_max 0.8 m); on a 1.6 m circle it came
# within wall avoidance and lost the target (docs/results/target-following-deployed.md §14)
CIRCLE_RADIUS_M = 1.4
# the target's speed on its circle [m/s]. Turning while it moves, the follower slides outward
# (sway is unactuated) and in 16 of 40 fast runs it reached wall avoidance; at 0.03 m/s it slid
# less (7 of 40) but followed about as often (34 against 32 of 40): kept (docs/controllers.md,
# thirteenth round)
CIRCLE_SPEED_MPS = 0.05


def move_out_s(radius_m: float, speed_m_s: float) -> float:
    """How long the target takes, moved at ``speed_m_s``, from the following's start
    (:data:`FOLLOW_TARGET_START_M`) out to the start of its circle of ``radius_m`` [s]."""
    return abs(radius_m - FOLLOW_TARGET_START_M[0]) / speed_m_s


# the push's robot start: back to the wall, facing +x, its downward camera over the floor's
# coded mark at (-1.2, 0): after the simulator's reset (a jump) the localization finds its global
# position again only from a mark, and the low-level controller drives no thruster until it does
PUSH_ROBOT_START = (-1.2, 0.0, 0.6, 0.0)  # x, y, z [m], yaw [rad]
PUSH_TARGET_START_M = (-0.25, 0.0, 0.6)  # 0.95 m ahead of the robot: the learnt distance
# the push ends 0.2 m short of the robot's start: to keep its learnt distance (0.95 m) the robot
# would back off to x = -1.95 m, and wall avoidance stops it at about -1.5 m, 0.5 m from the
# target (Fig. 7.13). The target is solid and moved by hand (simulator.tank), so a push beyond
# where wall avoidance holds the robot (the earlier -1.65 m) ends with the target shoving the
# robot towards the wall, not with the behaviours stopping it
PUSH_TARGET_END_M = (-1.0, 0.0, 0.6)
LEARNER_SEED_BASE = {"x": 1000, "yaw": 2000}  # run seed N seeds the learners base + N (both modes)
THESIS_ITERATIONS = {"x": 370, "yaw": 200}  # iterations to learn, thesis §7.1.2 (110 s, 60 s)
# ε of both learners while they do the task after learning (following and the push). SONQL is
# off-policy (§7.1.4), so learning goes on while the greedy actions are taken (in the circle;
# the push: PUSH_LEARNING); with the learning ε (0.3) every third action is random, and in the
# fast mode the robot lost a target moving at 0.05 m/s or lagged it (docs/controllers.md,
# "Seventh round")
TASK_EPSILON = 0.0
# whether both learners go on learning in the coordination test (SonqlParameters.learning):
# not. Held at the wall with the target within 0.70 m, the X learner's state is saturated
# (f_x = -1) and r = -1 whatever it does: learning there levels Q over the actions at about -10,
# and the greedy surge turned forward into the target. The circle learns on: frozen, a policy
# that settles outside the r = 1 band stays there (docs/controllers.md, seventeenth round)
PUSH_LEARNING = False
# (f_x, fv_x) where the push's contacts came from: the target at the near end of the f range and
# approaching. A learnt X surge forward there drives the robot at the target (about a quarter of
# learners, deployed and fast alike: docs/controllers.md, eighteenth round); both modes report it
NEAR_END_STATE = (-1.0, -1.0)
# (f_x, fv_x) where the X teleoperation test leaves the robot: 4 s full astern from the learnt
# distance ends at f_x 0.64-0.78 (about 1.8 m from the target), the robot slowing. Far in the
# r = -1 band every action's value is within the network's error of -1/(1 - gamma), and a learner
# that backs off (< 0) there does not come back (docs/controllers.md, tenth round); the deployed
# scenario saves the X learner as the operator releases it and reports its surge here
FAR_END_STATE = (0.7, 0.0)
# wall avoidance's band (t_min, t_max [m] from the wall; thesis §7.1: "obtained experimentally")
# during the task. Learning keeps the controller's 0.5 / 0.8 m: its target sits against the wall,
# and with the narrower band X learnt from there reached the criterion in 14 of 20 fast runs
# instead of 19. In the task the target is away from the wall, and the follower's settled circle
# (1.45 m from the axis at 0.05 m/s, objects.supervision.pursuit) lies where 0.8 m begins; with
# this band the same learners followed the 300 s circle as often (14 of 20 over its last 60 s)
# and went through the push without touching the target in 19 of 20 (11 of 20), no wall contact
# (docs/controllers.md, fourteenth and fifteenth rounds)
TASK_WALL_BAND_M = (0.35, 0.6)


def greedy_surge(learner: Any, state: tuple[float, float]) -> float:
    """The X learner's (a ``SonqlBehaviour``'s) greedy surge at ``state`` = (f_x, fv_x): at
    :data:`NEAR_END_STATE` backward (< 0) keeps the robot off a target pushed at it, at
    :data:`FAR_END_STATE` forward (> 0) brings it back."""
    f_x, fv_x = state
    actions, _ = learner.policy_map(f_x, f_x, 1, fv_x, fv_x, 1)
    return actions[0]


def iterations_to_learn(rewards: Sequence[float], threshold: float = 0.9) -> int | None:
    """First iteration (1-based) whose mean of the last 20 rewards (20 full) is ≥ threshold."""
    m = running_mean_20(rewards)
    for i in range(19, len(m)):
        if m[i] >= threshold:
            return i + 1
    return None
