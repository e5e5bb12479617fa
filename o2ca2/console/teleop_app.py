"""``o2ca2 teleop``: the teleoperation panel alone, with the emergency-stop key."""

from __future__ import annotations

from typing import ClassVar

from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.widgets import Footer, Header

from o2ca2.console import control
from o2ca2.console.backend import Backend
from o2ca2.console.panels.common import in_background
from o2ca2.console.panels.teleop import TeleopPanel
from o2ca2.console.teleop import TeleopSender, TeleopState

__all__ = ["TeleopApp"]


class TeleopApp(App[None]):
    """Minimal keyboard teleoperation: WASD/arrows while held, space stops, x = E-STOP."""

    TITLE = "o2ca2 teleop"
    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("x", "estop", "EMERGENCY STOP", priority=True),
        Binding("q", "quit", "quit"),
    ]

    def __init__(self, backend: Backend, state: TeleopState, sender: TeleopSender) -> None:
        super().__init__()
        self.backend, self.state, self.sender = backend, state, sender

    def compose(self) -> ComposeResult:
        yield Header()
        yield TeleopPanel(self.state, self.sender)
        yield Footer()

    def on_mount(self) -> None:
        self.sender.start()
        self.query_one(TeleopPanel).focus()
        self.set_interval(0.1, self.query_one(TeleopPanel).refresh)

    def on_unmount(self) -> None:
        self.sender.stop()

    def action_estop(self) -> None:
        self.state.press("space")

        def run() -> list[control.ActionResult]:
            self.backend.refresh_once()
            return control.estop(self.backend)

        in_background(self, self.backend, run, done=self._estop_done)

    def _estop_done(self, results: list[control.ActionResult]) -> None:
        failed = [r.name for r in results if not r.ok]
        if not results:
            message = "no thruster known"
        elif failed:
            message = "FAILED on " + ", ".join(failed)
        else:
            message = "thrusters disabled"
        self.notify(f"E-STOP: {message}", severity="error")
