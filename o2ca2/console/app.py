"""The supervision console app: four tabs and a global emergency-stop key.

Keys: ``1`` objects, ``2`` control, ``3`` teleoperation, ``4`` monitoring, ``x`` EMERGENCY STOP
(from any tab, even in a dialog), ``q`` quit. The UI redraws from the :class:`Backend`'s picture
on a timer and never waits on the network: calls run on the backend's worker threads.
"""

from __future__ import annotations

from typing import ClassVar

from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.css.query import NoMatches
from textual.widgets import DataTable, Footer, Header, Static, TabbedContent, TabPane

from o2ca2.console import control
from o2ca2.console.backend import Backend
from o2ca2.console.feeds import MonitorFeeds
from o2ca2.console.panels.common import in_background
from o2ca2.console.panels.control import ControlPanel
from o2ca2.console.panels.monitor import MonitorPanel
from o2ca2.console.panels.objects import ObjectsPanel
from o2ca2.console.panels.teleop import TeleopPanel
from o2ca2.console.telemetry import MonitorStore
from o2ca2.console.teleop import TeleopSender, TeleopState

__all__ = ["ConsoleApp"]

TABS = ("objects", "control", "teleop", "monitor")


class ConsoleApp(App[None]):
    """``o2ca2 console``: objects, architecture control, teleoperation and monitoring."""

    TITLE = "o2ca2 supervision console"
    CSS = """
    Screen { overflow: hidden; }
    #status-line { height: 1; padding: 0 1; background: $boost; }
    #tabs { height: 1fr; }
    #tabs TabPane { height: 1fr; padding: 0; }
    """
    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("x", "estop", "EMERGENCY STOP", priority=True),
        Binding("1", "show('objects')", "objects"),
        Binding("2", "show('control')", "control"),
        Binding("3", "show('teleop')", "teleop"),
        Binding("4", "show('monitor')", "monitor"),
        Binding("q", "quit", "quit"),
    ]

    def __init__(
        self,
        backend: Backend,
        *,
        refresh_s: float = 0.25,
        tank_radius_m: float = 2.25,
        teleop_step: float = 0.1,
        teleop_hold_s: float = 0.6,
        start_backend: bool = True,
    ) -> None:
        super().__init__()
        self.backend = backend
        self.refresh_s = refresh_s
        self.store = MonitorStore()
        self.feeds = MonitorFeeds(backend, self.store)
        self.teleop_state = TeleopState(step=teleop_step, hold_s=teleop_hold_s)
        self.teleop_sender = TeleopSender(backend, self.teleop_state)
        self.tank_radius_m = tank_radius_m
        self._start_backend = start_backend
        self.estop_results: list[control.ActionResult] = []

    def compose(self) -> ComposeResult:
        # Widgets are kept by reference: while a dialog is open, app.query_one() would search
        # the dialog's screen instead of the main one.
        self._status = Static("", id="status-line")
        self._panels = {
            "objects": ObjectsPanel(self.backend),
            "control": ControlPanel(self.backend, self.store),
            "teleop": TeleopPanel(self.teleop_state, self.teleop_sender),
            "monitor": MonitorPanel(self.store, self.tank_radius_m),
        }
        yield Header(show_clock=True)
        yield self._status
        with TabbedContent(initial="objects", id="tabs") as tabs:
            self._tabs = tabs
            for ident, label in (
                ("objects", "1 Objects"),
                ("control", "2 Control"),
                ("teleop", "3 Teleop"),
                ("monitor", "4 Monitor"),
            ):
                with TabPane(label, id=ident):
                    yield self._panels[ident]
        yield Footer()

    def on_mount(self) -> None:
        if self._start_backend:
            self.backend.start()
        self.feeds.start()
        self.teleop_sender.start()
        self.set_interval(self.refresh_s, self.update_views)
        self.update_views()

    def on_unmount(self) -> None:
        self.teleop_sender.stop()
        if self._start_backend:
            self.backend.close()

    # ------------------------------------------------------------------------------ drawing

    def update_views(self) -> None:
        """Redraw the status line and the visible panel."""
        rows = self.backend.rows()
        naming = {None: "…", True: "ok", False: "NOT ANSWERING (liveliness only)"}[
            self.backend.naming_ok
        ]
        unreachable = sum(1 for r in rows if r.state == "unreachable")
        gone = sum(1 for r in rows if r.state == "gone")
        line = f"objects: {len(rows) - gone}   name server: {naming}"
        if unreachable:
            line += f"   unreachable: {unreachable}"
        if gone:
            line += f"   gone: {gone}"
        if self.estop_results:
            failed = [r.name for r in self.estop_results if not r.ok]
            line += "   E-STOP: " + (
                f"FAILED {', '.join(failed)}" if failed else "thrusters disabled"
            )
        self._status.update(line)
        widget = self._panels.get(self._tabs.active)
        if widget is None or not widget.is_mounted:
            return
        try:
            if hasattr(widget, "update_view"):
                widget.update_view()
            else:
                widget.refresh()
        except NoMatches:  # the app is closing: its widgets are being removed
            pass

    # ------------------------------------------------------------------------------ actions

    def action_show(self, tab: str) -> None:
        """Switch to ``tab``; its main widget takes the keyboard focus."""
        self._tabs.active = tab
        self._focus_tab(tab)
        self.update_views()

    def _focus_tab(self, tab: str) -> None:
        panel = self._panels[tab]
        if tab == "teleop":
            panel.focus()
        elif tab in ("objects", "control"):
            panel.query_one(DataTable).focus()

    def on_tabbed_content_tab_activated(self, event: TabbedContent.TabActivated) -> None:
        if event.pane.id in self._panels:
            self._focus_tab(event.pane.id)

    def action_estop(self) -> None:
        """Emergency stop: stop teleoperation and disable every thruster, now."""
        self.teleop_state.press("space")
        self.notify("EMERGENCY STOP: disabling the thrusters", severity="error", timeout=5)
        in_background(self, self.backend, control.estop, self.backend, done=self._estop_done)

    def _estop_done(self, results: list[control.ActionResult]) -> None:
        self.estop_results = results
        failed = [r for r in results if not r.ok]
        if not results:
            self.notify("E-STOP: no thruster known!", severity="error", timeout=10)
        elif failed:
            self.notify(
                "E-STOP FAILED on " + ", ".join(r.name for r in failed),
                severity="error",
                timeout=10,
            )
        else:
            self.notify(f"E-STOP: {len(results)} objects disabled", severity="warning")
        self.update_views()
