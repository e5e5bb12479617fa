"""Monitoring panel: behaviour activations, coordinated action, SONQL rewards, tank top view."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Grid
from textual.widgets import Static

from o2ca2.console.plotting import PALETTE, line_chart, tank_view
from o2ca2.console.telemetry import MonitorStore

__all__ = ["MonitorPanel"]


class MonitorPanel(Grid):
    """Four live plots, redrawn by the app's timer from :class:`MonitorStore`."""

    DEFAULT_CSS = """
    MonitorPanel { grid-size: 2 2; grid-columns: 3fr 2fr; }
    MonitorPanel > Static { border: round $primary; padding: 0 1; height: 1fr; }
    """

    def __init__(self, store: MonitorStore, tank_radius_m: float = 2.25) -> None:
        super().__init__(id="monitor-panel")
        self.store, self.tank_radius_m = store, tank_radius_m

    def compose(self) -> ComposeResult:
        for ident, title in (
            ("plot-activations", "behaviour activations"),
            ("plot-tank", "tank (top view)"),
            ("plot-actions", "coordinated action"),
            ("plot-rewards", "SONQL rewards (dots) and mean of last 20"),
        ):
            widget = Static("", id=ident)
            widget.border_title = title
            yield widget

    def _plot_size(self, ident: str) -> tuple[int, int]:
        widget = self.query_one(f"#{ident}", Static)
        return max(20, widget.size.width), max(5, widget.size.height - 1)

    def update_view(self) -> None:
        snap = self.store.snapshot()
        w, h = self._plot_size("plot-activations")
        series = [
            (name, values, PALETTE[i % len(PALETTE)])
            for i, (name, values) in enumerate(snap["activations"].items())
        ]
        series.append(("coordinated", snap["final_activation"], "bold white"))
        self.query_one("#plot-activations", Static).update(
            line_chart(series, w, h - 1, 0.0, 1.0)
            if snap["final_activation"] or series[:-1]
            else "waiting for the high-level controller's published responses…"
        )
        w, h = self._plot_size("plot-actions")
        actions = snap["actions"]
        self.query_one("#plot-actions", Static).update(
            line_chart(
                [("surge", actions["surge"], "green"), ("yaw", actions["yaw"], "cyan")],
                w,
                h - 1,
                -1.0,
                1.0,
            )
            if actions["surge"]
            else "waiting for the coordinated response…"
        )
        w, h = self._plot_size("plot-rewards")
        rewards = []
        for i, (name, values) in enumerate(snap["rewards"].items()):
            color = PALETTE[i % len(PALETTE)]
            rewards.append((f"{name} r", values, f"dim {color}"))
            rewards.append((f"{name} mean20", snap["reward_means"][name], f"bold {color}"))
        self.query_one("#plot-rewards", Static).update(
            line_chart(rewards, w, h - 1, -1.0, 1.0) if rewards else "waiting for SONQL rewards…"
        )
        w, h = self._plot_size("plot-tank")
        tank = tank_view(
            self.tank_radius_m, snap["pose"], snap["trail"], snap["target"], w - 2, h - 3
        )
        if snap["pose_source"]:
            tank.append(f"\nsource: {snap['pose_source']}", style="dim")
        self.query_one("#plot-tank", Static).update(tank)
