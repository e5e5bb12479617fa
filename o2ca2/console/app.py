"""The supervision console app: four tabs and a global emergency-stop key.

Keys: ``1`` objects, ``2`` control, ``3`` teleoperation, ``4`` monitoring, ``x`` EMERGENCY STOP
(from any tab, even in a dialog), ``q`` quit. The UI redraws from the :class:`Backend`'s picture
on a timer and never waits on the network: calls run on the backend's worker threads.
"""

from __future__ import annotations

from typing import ClassVar

from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.widgets import Footer, Header, Static, TabbedContent, TabPane

from o2ca2.console import control
from o2ca2.console.backend import Backend
from o2ca2.console.feeds import MonitorFeeds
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
    #status-line { height: 1; padding: 0 1; background: $boost; }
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
        yield Header(show_clock=True)
        yield Static("", id="status-line")
        with TabbedContent(initial="objects", id="tabs"):
            with TabPane("1 Objects", id="objects"):
                yield ObjectsPanel(self.backend)
            with TabPane("2 Control", id="control"):
                yield ControlPanel(self.backend, self.store)
            with TabPane("3 Teleop", id="teleop"):
                yield TeleopPanel(self.teleop_state, self.teleop_sender)
            with TabPane("4 Monitor", id="monitor"):
                yield MonitorPanel(self.store, self.tank_radius_m)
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
        line = f"objects: {len(rows)}   name server: {naming}"
        if unreachable:
            line += f"   unreachable: {unreachable}"
        if self.estop_results:
            failed = [r.name for r in self.estop_results if not r.ok]
            line += "   E-STOP: " + (
                f"FAILED {', '.join(failed)}" if failed else "thrusters disabled"
            )
        self.query_one("#status-line", Static).update(line)
        active = self.query_one("#tabs", TabbedContent).active
        panel = {
            "objects": ObjectsPanel,
            "control": ControlPanel,
            "teleop": TeleopPanel,
            "monitor": MonitorPanel,
        }.get(active)
        if panel is None:
            return
        widget = self.query_one(panel)
        if hasattr(widget, "update_view"):
            widget.update_view()
        else:
            widget.refresh()

    # ------------------------------------------------------------------------------ actions

    def action_show(self, tab: str) -> None:
        """Switch to ``tab``; the teleoperation tab takes the keyboard focus."""
        self.query_one("#tabs", TabbedContent).active = tab
        if tab == "teleop":
            self.query_one(TeleopPanel).focus()
        elif tab == "objects":
            self.query_one("#objects-table").focus()
        elif tab == "control":
            self.query_one("#control-table").focus()
        self.update_views()

    def on_tabbed_content_tab_activated(self, event: TabbedContent.TabActivated) -> None:
        if event.pane.id == "teleop":
            self.query_one(TeleopPanel).focus()

    def action_estop(self) -> None:
        """Emergency stop: stop teleoperation and disable every thruster, now."""
        self.teleop_state.press("space")
        self.notify("EMERGENCY STOP: disabling the thrusters", severity="error", timeout=5)
        future = self.backend.submit(control.estop, self.backend)

        def done(f: object) -> None:
            try:
                results = future.result()
            except Exception as exc:  # pragma: no cover - estop never raises by design
                self.call_from_thread(self.notify, f"E-STOP failed: {exc}", severity="error")
                return
            self.call_from_thread(self._estop_done, results)

        future.add_done_callback(done)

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
