"""Teleoperation panel: WASD / arrows step surge and yaw; commands flow only while keys are held."""

from __future__ import annotations

from rich.text import Text
from textual import events
from textual.widget import Widget

from o2ca2.console.plotting import gauge
from o2ca2.console.teleop import KEYS, TeleopSender, TeleopState

__all__ = ["TeleopPanel"]


class TeleopPanel(Widget, can_focus=True):
    """Shows the surge/yaw gauges and what is being sent; takes the teleop keys when focused."""

    DEFAULT_CSS = """
    TeleopPanel { height: 1fr; border: round $primary; padding: 1 2; }
    TeleopPanel:focus { border: round $accent; }
    """

    def __init__(self, state: TeleopState, sender: TeleopSender) -> None:
        super().__init__(id="teleop-panel")
        self.state, self.sender = state, sender

    def on_key(self, event: events.Key) -> None:
        if event.key in KEYS or event.key in ("space", "0"):
            self.state.press(event.key)
            event.stop()
            event.prevent_default()
            self.refresh()

    def render(self) -> Text:
        text = Text()
        text.append("Teleoperation", style="bold")
        text.append(
            "   w/↑ faster  s/↓ slower  a/← left  d/→ right  space stop   (hold the keys)\n\n",
            style="dim",
        )
        text.append(gauge(self.state.surge, 41, "surge"))
        text.append("\n")
        text.append(gauge(self.state.yaw, 41, "yaw"))
        text.append("\n\n")
        target = self.sender.target
        if self.state.held:
            text.append("● SENDING", style="bold green")
            if target is not None:
                text.append(f" to {target.name} every {target.period_s:g} s")
        else:
            text.append("○ released: nothing is sent", style="dim")
        text.append(f"\ncommands sent: {self.sender.sent}")
        if self.sender.last_error:
            text.append(f"\nlast error: {self.sender.last_error}", style="red")
        if not self.has_focus:
            text.append("\n\n(click or press 3 to give this panel the keys)", style="yellow")
        return text
