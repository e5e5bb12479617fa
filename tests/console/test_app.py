"""The console UI through Textual's pilot, on an in-memory robot of stand-in objects:
keys pressed → services called, published values → widgets updated, and the main screens."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable

import pytest
from console_helpers import screen_text
from textual.widgets import DataTable

from o2ca2.console.app import ConsoleApp
from o2ca2.console.panels.confirm import ConfirmScreen
from o2ca2.console.panels.objects import ObjectsPanel

SIZE = (140, 42)


async def until(pilot, predicate: Callable[[], object], timeout_s: float = 5.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return
        await pilot.pause(0.05)
    raise AssertionError("condition not met in time")


def _select(app: ConsoleApp, table_id: str, key: str) -> None:
    table = app.query_one(table_id, DataTable)
    keys = [str(k.value) for k in table.rows]
    table.move_cursor(row=keys.index(key))


@pytest.mark.timeout(60)
def test_objects_panel_table_detail_and_feed(robot) -> None:
    async def run() -> None:
        app = ConsoleApp(robot.backend, refresh_s=0.1)
        async with app.run_test(size=SIZE) as pilot:
            table = app.query_one("#objects-table", DataTable)
            await until(pilot, lambda: table.row_count == 6)
            await until(pilot, lambda: screen_text(app).count("actuators::Thruster") == 2)
            await until(pilot, lambda: screen_text(app).count("yes") >= 6)
            _select(app, "#objects-table", "high_level")
            panel = app.query_one(ObjectsPanel)
            await until(pilot, lambda: "state" in panel._attr_values)  # published state
            await until(
                pilot,
                lambda: "controller_enabled" in str(panel._detail(robot.backend.row("high_level"))),
            )
            text = screen_text(app)
            for expected in (
                "1 Objects",
                "4 Monitor",
                "NAME",
                "INTERFACE",
                "OVERRUNS",
                "LATE p99 ms",
                "REQ p99 ms",
                "thruster_x1",
                "actuators::Thruster",
                "controllers::HighLevelController",
                "high_level appeared",
                "objects: 6   name server: ok",
            ):
                assert expected in text, expected
            assert "period [s]: 0.1" in text and "teleoperate" in text

    asyncio.run(run())


@pytest.mark.timeout(60)
def test_control_panel_switches_with_confirmation(robot) -> None:
    async def run() -> None:
        app = ConsoleApp(robot.backend, refresh_s=0.1)
        async with app.run_test(size=SIZE) as pilot:
            await pilot.press("2")
            table = app.query_one("#control-table", DataTable)
            keys = lambda: [str(k.value) for k in table.rows]  # noqa: E731
            await until(pilot, lambda: "high_level/teleoperation" in keys())
            assert "ground_truth" not in keys()  # only actuators and controllers
            _select(app, "#control-table", "thruster_x1")
            await pilot.press("d")  # disabling never asks
            await until(pilot, lambda: robot.thrusters["thruster_x1"].calls == ["disable"])
            await pilot.press("e")  # enabling a thruster moves the robot: confirm
            await until(pilot, lambda: isinstance(app.screen, ConfirmScreen))
            await pilot.press("n")
            await pilot.pause(0.3)
            assert robot.thrusters["thruster_x1"].calls == ["disable"]
            await pilot.press("e")
            await until(pilot, lambda: isinstance(app.screen, ConfirmScreen))
            await pilot.press("y")
            await until(pilot, lambda: robot.thrusters["thruster_x1"].calls[-1] == "enable")
            _select(app, "#control-table", "high_level/teleoperation")
            await pilot.press("d")
            await until(pilot, lambda: isinstance(app.screen, ConfirmScreen))
            assert "behaviour teleoperation of high_level" in screen_text(app)
            await pilot.press("y")
            await until(pilot, lambda: robot.hlc.enabled["teleoperation"] is False)
            done = "high_level: disable_behaviour(behaviour=1)"
            await until(pilot, lambda: done in screen_text(app))
            assert any(
                e.message == "behaviour teleoperation disabled" for e in robot.backend.feed()
            )

    asyncio.run(run())


@pytest.mark.timeout(60)
def test_teleop_panel_sends_while_keys_are_held(robot) -> None:
    async def run() -> None:
        app = ConsoleApp(robot.backend, refresh_s=0.1, teleop_hold_s=0.5)
        async with app.run_test(size=SIZE) as pilot:
            await until(pilot, lambda: robot.backend.row("high_level") is not None)
            await until(pilot, lambda: robot.backend.row("high_level").status or {})
            await pilot.press("3")
            assert "released: nothing is sent" in screen_text(app)
            for _ in range(3):
                await pilot.press("up")
            for i in range(12):  # hold w (and d for a while): auto-repeat
                await pilot.press(*(("w", "d") if i < 6 else ("w",)))
                await pilot.pause(0.05)
            deadline = time.monotonic() + 10.0
            while "SENDING to high_level every 0.1 s" not in screen_text(app):  # keep holding w
                assert time.monotonic() < deadline
                await pilot.press("w")
                await pilot.pause(0.05)
            text = screen_text(app)
            state = app.teleop_state
            assert state.surge > 0.0  # (the exact steps: test_logic)
            assert f"] {state.surge:+.2f}" in text and f"] {state.yaw:+.2f}" in text
            await until(pilot, lambda: robot.hlc.commands)
            await until(pilot, lambda: not app.teleop_state.held)
            await pilot.pause(0.2)
            count = len(robot.hlc.commands)
            assert count >= 3 and robot.hlc.commands[-1][1] > 0.0
            await pilot.pause(0.5)
            assert len(robot.hlc.commands) == count  # released: no more commands
            assert "released: nothing is sent" in screen_text(app)
            assert "+0.00" in screen_text(app)

    asyncio.run(run())


@pytest.mark.timeout(60)
def test_monitor_panel_plots_published_values(robot) -> None:
    async def run() -> None:
        app = ConsoleApp(robot.backend, refresh_s=0.1)
        async with app.run_test(size=SIZE) as pilot:
            await pilot.press("4")
            await until(pilot, lambda: "sonql_x mean20" in screen_text(app), 8.0)
            await until(pilot, lambda: "robot x=" in screen_text(app))
            robot.hlc.commands.append((robot.hlc.clock.now() + 100.0, 0.5, -0.2))
            await until(pilot, lambda: "surge +0.50" in screen_text(app))
            text = screen_text(app)
            for expected in (
                "behaviour activations",
                "wall_avoidance",
                "teleoperation +1.00",
                "coordinated +1.00",
                "yaw -0.20",
                "SONQL rewards",
                "target x=+1.50 y=-0.50 m",
                "source: truth ground_truth",
                "✕",
            ):
                assert expected in text, expected

    asyncio.run(run())


@pytest.mark.timeout(60)
def test_estop_from_anywhere_even_a_dialog(robot) -> None:
    async def run() -> None:
        app = ConsoleApp(robot.backend, refresh_s=0.1)
        async with app.run_test(size=SIZE) as pilot:
            await until(pilot, lambda: len(robot.backend.by_role("thruster")) == 2)
            await pilot.press("3")
            await pilot.press("w")
            await pilot.press("x")  # from the teleop panel, which takes every other key
            await until(
                pilot, lambda: all(t.calls == ["disable"] for t in robot.thrusters.values())
            )
            assert app.teleop_state.surge == 0.0
            await until(pilot, lambda: "E-STOP: thrusters disabled" in screen_text(app))
            await pilot.press("2")
            await until(pilot, lambda: app.query_one("#control-table", DataTable).row_count > 2)
            _select(app, "#control-table", "thruster_x2")
            await pilot.press("e")
            await until(pilot, lambda: isinstance(app.screen, ConfirmScreen))
            await pilot.press("x")  # inside the confirmation dialog
            await until(pilot, lambda: robot.thrusters["thruster_x2"].calls.count("disable") == 2)

    asyncio.run(run())


@pytest.mark.timeout(60)
def test_teleop_app_alone_drives_and_stops(robot) -> None:
    from o2ca2.console.teleop import TeleopSender, TeleopState
    from o2ca2.console.teleop_app import TeleopApp

    async def run() -> None:
        backend = robot.backend
        backend.refresh_once()
        state = TeleopState()
        app = TeleopApp(backend, state, TeleopSender(backend, state))
        async with app.run_test(size=(100, 20)) as pilot:
            deadline = time.monotonic() + 10.0
            while not robot.hlc.commands:  # hold w
                assert time.monotonic() < deadline
                await pilot.press("w")
                await pilot.pause(0.05)
            await pilot.press("x")
            thrusters = robot.thrusters.values()
            await until(pilot, lambda: all(t.calls == ["disable"] for t in thrusters))
            assert state.surge == 0.0

    asyncio.run(run())
