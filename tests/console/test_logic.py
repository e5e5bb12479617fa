"""Console logic without a system: roles, calls, teleop state, extractors, plots."""

from __future__ import annotations

import math

from o2ca2.console.plotting import gauge, line_chart, tank_view
from o2ca2.console.roles import Call, behaviour_call, idl_params, role_of, switch_calls, teleop_call
from o2ca2.console.telemetry import (
    MonitorStore,
    find_behaviour_flags,
    find_pose,
    find_responses,
    find_reward,
    find_target,
)
from o2ca2.console.teleop import TeleopState

HLC_IDL = """interface HighLevelController {
    @timeout(0.2) void teleoperation_command(in double surge, in double yaw, in boolean active);
    void set_behaviour_enabled(in string behaviour, in boolean enabled);
};"""


def test_roles_from_interface_then_name() -> None:
    assert role_of("thruster_x1", "actuators::Thruster") == "thruster"
    assert role_of("llc", "controllers::LowLevelController") == "low_level"
    assert role_of("high_level", "") == "high_level"
    assert role_of("sonql_yaw", "controllers::SonqlBehaviour") == "sonql"
    assert role_of("sim", "devices::Simulator") == "simulator"
    assert role_of("localization", "sensors::Localization") == "localization"
    assert role_of("water_leakage", "sensors::WaterLeakage") == "leak"
    assert role_of("naming", "naming::NamingServer") == "naming"
    assert role_of("whatever", "demo::Counter") == "other"


def test_switch_calls_prefer_the_objects_own_operations() -> None:
    thruster = ["enable", "disable", "read", "set_velocity"]
    assert switch_calls("thruster", thruster, True) == [Call("meta/enable", {}), Call("enable", {})]
    assert switch_calls("thruster", thruster, False) == [Call("disable", {})]
    llc = ["enable_control", "disable_control", "set_setpoint"]
    assert switch_calls("low_level", llc, False) == [Call("disable_control", {})]
    assert switch_calls("other", ["add"], False) == [Call("meta/disable", {})]
    assert switch_calls("other", ["add"], True) == [Call("meta/enable", {})]


def test_idl_params_and_teleop_call_follow_the_idl() -> None:
    assert idl_params(HLC_IDL, "teleoperation_command") == [
        ("in", "double", "surge"),
        ("in", "double", "yaw"),
        ("in", "boolean", "active"),
    ]
    assert idl_params(HLC_IDL, "missing") is None
    ops = ["teleoperation_command", "set_behaviour_enabled"]
    call = teleop_call(ops, HLC_IDL, 0.3, -0.2)
    assert call == Call("teleoperation_command", {"surge": 0.3, "yaw": -0.2, "active": True})
    assert teleop_call(["enable"], "", 0.0, 0.0) is None
    assert behaviour_call(ops, HLC_IDL, "teleoperation", False) == Call(
        "set_behaviour_enabled", {"behaviour": "teleoperation", "enabled": False}
    )
    assert behaviour_call(
        ["disable_behaviour"], "void disable_behaviour(in string name);", "x", False
    ) == Call("disable_behaviour", {"name": "x"})
    assert behaviour_call(["enable"], "", "x", True) is None


def test_teleop_state_steps_clips_and_releases() -> None:
    now = [0.0]
    state = TeleopState(step=0.25, hold_s=0.5, clock=lambda: now[0], step_interval_s=0.1)
    assert state.command() is None
    for _ in range(6):
        state.press("w")
        now[0] += 0.15
    assert state.surge == 1.0  # clipped
    state.press("right")
    assert (state.surge, state.yaw) == (1.0, 0.25)
    assert state.held and state.command() == (1.0, 0.25)
    for _ in range(5):  # auto-repeat faster than step_interval_s: one step only
        state.press("w" if _ % 2 else "down")
        now[0] += 0.01
    assert state.surge == 0.75
    now[0] += 0.15
    state.press("a")
    now[0] += 0.15
    state.press("left")
    assert state.yaw == -0.25
    assert state.command() == (0.75, -0.25)
    now[0] += 1.0  # no press for 1 s: released
    assert not state.held
    assert state.command() is None
    assert (state.surge, state.yaw) == (0.0, 0.0)
    state.press("s")  # after a release the first press steps at once
    assert state.command() == (-0.25, 0.0)
    state.press("space")
    assert state.command() is None
    assert not state.press("q")


def test_extractors_find_documented_fields() -> None:
    sample = {
        "behaviours": [
            {"name": "wall_avoidance", "activation": 0.2, "action": [0.1, 0.0, 0.3]},
            {
                "name": "teleoperation",
                "activation": 1.0,
                "action": {"surge": 0.5, "yaw": 0.1},
                "enabled": False,
            },
        ],
        "coordinated": {"activation": 1.0, "action": [0.5, 0.0, 0.2]},
    }
    behaviours, final = find_responses(sample)
    assert behaviours == {"wall_avoidance": (0.2, (0.1, 0.3)), "teleoperation": (1.0, (0.5, 0.1))}
    assert final == (1.0, (0.5, 0.2))
    assert find_behaviour_flags(sample) == {"wall_avoidance": None, "teleoperation": False}
    assert find_responses({"state": sample})[1] == (1.0, (0.5, 0.2))
    assert find_responses({"nothing": 1}) == ({}, None)
    assert find_reward({"stats": {"last_reward": -1}}) == -1.0
    assert find_reward({"reward": float("nan")}) is None
    truth = {"robot": {"pose": {"x": 1.0, "y": -0.5, "yaw": 0.3}}, "target": {"x": 2.0, "y": 0.1}}
    assert find_pose(truth) == (1.0, -0.5, 0.3)
    assert find_target(truth) == (2.0, 0.1)
    assert find_pose({"target_position": {"x": 1, "y": 1}}) is None
    assert find_pose({"stamp": {"time_s": 1}, "pose": {"x": 0, "y": 0, "z": 1}}) == (0.0, 0.0, None)


def test_monitor_store_mean_of_last_20_and_truth_wins() -> None:
    store = MonitorStore()
    for i in range(30):
        store.on_reward("sonql_x", {"reward": -1.0 if i < 10 else 1.0})
    snap = store.snapshot()
    assert snap["rewards"]["sonql_x"][-1] == 1.0
    assert snap["reward_means"]["sonql_x"][-1] == 1.0  # the last 20 are all 1
    assert math.isclose(snap["reward_means"]["sonql_x"][19], 0.0)  # 10 × -1 and 10 × 1
    store.on_pose("localization", {"pose": {"x": 0.1, "y": 0.2, "yaw": 0.0}}, truth=False)
    store.on_pose("simulator", {"robot": {"x": 1.0, "y": 1.0}, "target": {"x": 0, "y": 1}}, True)
    store.on_pose("localization", {"pose": {"x": 9.0, "y": 9.0, "yaw": 0.0}}, truth=False)
    snap = store.snapshot()
    assert snap["pose"][:2] == (1.0, 1.0) and snap["target"] == (0.0, 1.0)
    assert snap["pose_source"] == "truth simulator" and len(snap["trail"]) == 2


def test_plots_draw_series_gauges_and_the_tank() -> None:
    chart = line_chart([("a", [0.0, 0.5, 1.0], "green")], 30, 5, 0.0, 1.0).plain
    lines = chart.splitlines()
    assert lines[0].startswith("  1.00│") and lines[0].endswith("•")
    assert lines[4].startswith("  0.00│") and "• a +1.00" in chart
    assert "█" * 5 in gauge(0.5, 21).plain and "+0.50" in gauge(0.5, 21).plain
    assert "█" not in gauge(0.0, 21).plain
    view = tank_view(2.0, (0.0, 1.0, math.pi / 2), [(0.0, 0.0), (0.0, 0.5)], (1.9, 0.0), 40, 11)
    rows = view.plain.splitlines()
    assert len(rows[0]) == 23  # kept round: 2 columns per row
    assert rows[5].index("→") > 11  # x = 0 (middle row), y = +1 m (right of
    # the centre), yaw 90° → pointing right
    assert "✕" in rows[0] + rows[1]  # target near +x (top)
    assert "robot x=+0.00 y=+1.00 m yaw=90°" in view.plain
