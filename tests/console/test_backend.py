"""The console backend, control and teleoperation sender on an in-memory system."""

from __future__ import annotations

import time
from collections.abc import Callable

import pytest
from console_fakes import FakeThruster

from o2ca2.console import control
from o2ca2.console.teleop import TeleopSender, TeleopState, find_target


def wait_for(predicate: Callable[[], object], timeout_s: float = 5.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.02)
    raise AssertionError("condition not met in time")


@pytest.mark.timeout(30)
def test_rows_statuses_and_descriptions(robot) -> None:
    with robot.backend as backend:
        wait_for(
            lambda: (
                len(backend.rows()) == 6 and all(r.description and r.status for r in backend.rows())
            )
        )
        rows = {r.name: r for r in backend.rows()}
        assert set(rows) == {
            "naming",
            "high_level",
            "thruster_x1",
            "thruster_x2",
            "sonql_x",
            "ground_truth",
        }
        assert backend.naming_ok is True
        assert rows["thruster_x1"].role == "thruster"
        assert rows["high_level"].state == "running" and rows["high_level"].enabled is True
        assert rows["high_level"].status["period_s"] == pytest.approx(0.1)
        assert "teleoperate" in rows["high_level"].operations
        assert [r.name for r in backend.by_role("thruster")] == ["thruster_x1", "thruster_x2"]


@pytest.mark.timeout(30)
def test_feed_shows_appearing_disappearing_and_notifications(robot) -> None:
    with robot.backend as backend:
        wait_for(lambda: len(backend.rows()) == 6)
        handle = robot.harness.serve(FakeThruster(), "thruster_z1")
        wait_for(lambda: backend.row("thruster_z1") is not None)
        handle.disable()  # the servant notifies "disabled"
        wait_for(lambda: any(e.kind == "disabled" for e in backend.feed()))
        handle.stop()
        wait_for(lambda: backend.row("thruster_z1").state == "gone")
        kinds = [(e.object, e.kind, e.severity) for e in backend.feed()]
        assert ("thruster_z1", "appeared", "info") in kinds
        assert ("thruster_z1", "disabled", "warning") in kinds
        assert ("thruster_z1", "gone", "warning") in kinds
        after = backend.feed()[-1].seq
        assert backend.feed(after) == []


@pytest.mark.timeout(30)
def test_switch_uses_own_operations_and_meta(robot) -> None:
    with robot.backend as backend:
        wait_for(lambda: all(r.description for r in backend.rows()) and len(backend.rows()) == 6)
        result = control.switch(backend, "thruster_x1", False)
        assert result.ok and result.calls == ["disable()"]
        assert robot.thrusters["thruster_x1"].calls == ["disable"]
        result = control.switch(backend, "thruster_x1", True)
        assert result.ok and result.calls == ["meta/enable()", "enable()"]
        assert robot.hlc.control
        assert control.switch(backend, "high_level", False).calls == ["disable_controller()"]
        assert not robot.hlc.control
        result = control.switch(backend, "sonql_x", False)  # no own operation: the servant
        assert result.calls == ["meta/disable()"]
        wait_for(lambda: backend.row("sonql_x").enabled is False)
        result = control.set_behaviour(backend, "high_level", "teleoperation", False)
        assert result.ok and robot.hlc.enabled["teleoperation"] is False
        assert not control.set_behaviour(backend, "sonql_x", "x", False).ok
        missing = control.switch(backend, "nobody", False)
        assert not missing.ok and "nobody" in missing.error
        assert any(e.kind == "operator" for e in backend.feed())


@pytest.mark.timeout(30)
def test_estop_disables_every_thruster(robot) -> None:
    with robot.backend as backend:
        wait_for(lambda: len(backend.by_role("thruster")) == 2)
        results = control.estop(backend)
        assert [r.name for r in results] == ["thruster_x1", "thruster_x2"]
        assert all(r.ok for r in results)
        assert all(t.calls == ["disable"] for t in robot.thrusters.values())
        assert backend.feed()[-1].kind == "estop"


@pytest.mark.timeout(30)
def test_teleop_sends_at_the_controller_rate_only_while_held(robot) -> None:
    with robot.backend as backend:
        wait_for(lambda: find_target(backend) is not None and backend.row("high_level").status)
        target = find_target(backend)
        assert target.name == "high_level" and target.period_s == pytest.approx(0.1)
        state = TeleopState(step=0.1, hold_s=0.3)
        sender = TeleopSender(backend, state).start()
        try:
            time.sleep(0.3)
            assert robot.hlc.commands == []  # nothing is sent before a key is pressed
            t0 = time.monotonic()
            while time.monotonic() - t0 < 1.0:  # "hold" w: auto-repeat every 50 ms
                state.press("w")
                time.sleep(0.05)
            held_for = time.monotonic() - t0
            wait_for(lambda: not state.held)
            count = len(robot.hlc.commands)
            assert 0.3 * held_for / 0.1 <= count <= held_for / 0.1 + 4  # at most one per period
            assert robot.hlc.commands[-1][1] >= 0.5 and robot.hlc.commands[-1][2] == 0.0
            time.sleep(0.5)
            assert len(robot.hlc.commands) == count  # released: nothing more is sent
            assert sender.sent == count and sender.last_error == ""
            state.press("space")  # stop now: the joystick is released at once
            wait_for(lambda: robot.hlc.releases == 1)
        finally:
            sender.stop()
