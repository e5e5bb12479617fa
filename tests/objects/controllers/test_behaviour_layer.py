"""The behaviour layer of the target-following task (Fig. 7.1) on crafted inputs."""

from __future__ import annotations

import pytest

from objects.controllers.behaviour_layer import BehaviourLayer, LayerConfig, TargetObservation
from objects.controllers.behaviours import Pose2D
from objects.controllers.coordination import hhcn

CENTRE = Pose2D(0.0, 0.0, 0.0)
SEEN = TargetObservation(True, f_x=0.3, f_y=-0.2)


def test_following_alone_is_rescaled_to_velocities() -> None:
    layer = BehaviourLayer(LayerConfig(surge_max_mps=0.3, yaw_max_radps=0.3))
    step = layer.step(0.0, CENTRE, 0.6, SEEN, (0.5, -1.0))
    assert step.final.activation == 1.0
    assert step.surge_mps == pytest.approx(0.5 / 1.118 * 0.3, rel=1e-3)  # |(0.5, 0, -1)| -> 1
    assert step.yaw_radps < 0.0 and step.heave_mps == 0.0
    assert layer.last_action == pytest.approx(step.final.action)


def test_wall_and_following_merge_cooperatively() -> None:
    layer = BehaviourLayer()
    pose = Pose2D(1.6, 0.0, 0.0)  # 0.65 m from the wall: a_w = 0.5, facing it
    step = layer.step(0.0, pose, 0.6, SEEN, (1.0, 0.0))
    wall = step.responses["wall_avoidance"]
    assert wall.activation == pytest.approx(0.5)
    expected = hhcn(wall, step.responses["target_following"], 2)
    assert step.final.action == pytest.approx(expected.action)
    assert step.final.action[0] < 0.0  # wall avoidance dominates: backs off
    assert step.wall_distance_m == pytest.approx(0.65)


def test_teleoperation_beats_recovery_and_following() -> None:
    layer = BehaviourLayer()
    layer.teleoperation.command(-0.5, 0.0, now_s=0.0)
    step = layer.step(0.5, CENTRE, 0.6, TargetObservation(False), None)
    assert step.responses["target_recovery"].activation == 1.0
    assert step.final.action == pytest.approx((-0.5, 0.0, 0.0))


def test_unknown_inputs_make_behaviours_inactive() -> None:
    layer = BehaviourLayer()
    step = layer.step(0.0, None, None, None, None)
    assert all(r.activation == 0.0 for r in step.responses.values())
    assert step.final.activation == 0.0 and step.surge_mps == 0.0 and step.heave_mps == 0.0
    assert step.wall_distance_m is None


def test_disabled_behaviour_and_depth_hold() -> None:
    layer = BehaviourLayer(LayerConfig(depth_m=0.6, depth_gain=0.5, heave_max_mps=0.1))
    layer.set_enabled("target_following", False)
    step = layer.step(0.0, CENTRE, 0.5, SEEN, (1.0, 1.0))
    assert step.responses["target_following"].activation == 0.0
    assert not step.enabled["target_following"]
    assert step.heave_mps == pytest.approx(0.05)  # 0.1 m too shallow: go down
    with pytest.raises(ValueError, match="unknown behaviour"):
        layer.set_enabled("dance", True)


def test_following_dofs_zero_the_disabled_dof() -> None:
    layer = BehaviourLayer()
    layer.following_dofs = (True, False)  # learning X alone (thesis §7.1.2)
    step = layer.step(0.0, CENTRE, 0.6, SEEN, (0.5, -1.0))
    assert step.final.action[2] == 0.0 and step.final.action[0] == pytest.approx(0.5)
    layer.following_dofs = (False, True)
    step = layer.step(0.3, CENTRE, 0.6, SEEN, (0.5, -1.0))
    assert step.final.action[0] == 0.0 and step.final.action[2] == pytest.approx(-1.0)
