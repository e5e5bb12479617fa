"""Architecture control panel: enable/disable actuators, controllers and behaviours."""

from __future__ import annotations

from typing import Any, ClassVar

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Vertical
from textual.widgets import DataTable, Static

from o2ca2.console import control
from o2ca2.console.backend import Backend, ObjectRow
from o2ca2.console.panels.common import in_background, sync_table
from o2ca2.console.panels.confirm import ConfirmScreen
from o2ca2.console.roles import MOVER_ROLES, behaviour_call
from o2ca2.console.telemetry import MonitorStore

__all__ = ["ControlPanel", "controllable"]

_CONTROL_ROLES = MOVER_ROLES | {"leak"}


def controllable(row: ObjectRow) -> bool:
    """Actuators and controllers (the objects architecture control switches)."""
    interface = row.interface.lower()
    return row.role in _CONTROL_ROLES or interface.startswith(("actuators::", "controllers::"))


class ControlPanel(Vertical):
    """A table of switchable objects and behaviours; ``e`` enables, ``d`` disables."""

    DEFAULT_CSS = """
    ControlPanel #control-table { height: 1fr; }
    ControlPanel #control-help { height: auto; padding: 0 1; }
    ControlPanel #control-last { dock: bottom; height: 2; padding: 0 1; color: $text-muted; }
    """
    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("e", "switch(True)", "enable"),
        Binding("d", "switch(False)", "disable"),
    ]

    def __init__(self, backend: Backend, store: MonitorStore) -> None:
        super().__init__(id="control-panel")
        self.backend, self.store = backend, store
        self.last_result = ""

    def compose(self) -> ComposeResult:
        yield Static(
            "[b]e[/b] enable  [b]d[/b] disable the selected row (objects that move the robot ask "
            "for confirmation)   [b reverse red] x [/b reverse red] EMERGENCY STOP from anywhere",
            id="control-help",
        )
        table: DataTable[Any] = DataTable(id="control-table", cursor_type="row")
        for key, label in (
            ("name", "NAME"),
            ("kind", "KIND"),
            ("state", "STATE"),
            ("enabled", "ENABLED"),
            ("moves", "MOVES ROBOT"),
        ):
            table.add_column(label, key=key)
        yield table
        yield Static("", id="control-last")

    def _entries(self) -> dict[str, list[Any]]:
        out: dict[str, list[Any]] = {}
        rows = self.backend.rows()
        for row in rows:
            if not controllable(row):
                continue
            enabled = row.enabled
            out[row.name] = [
                row.name,
                row.role,
                row.state,
                "-"
                if enabled is None
                else Text("yes" if enabled else "NO", "green" if enabled else "red"),
                "yes" if row.role in MOVER_ROLES else "",
            ]
        flags = self.store.behaviour_flags()
        for row in rows:
            if (
                row.role != "high_level"
                or behaviour_call(row.operations, row.idl_text, "b", True) is None
            ):
                continue
            for behaviour, enabled in flags.items():
                out[f"{row.name}/{behaviour}"] = [
                    f"  {row.name} › {behaviour}",
                    "behaviour",
                    "",
                    "-"
                    if enabled is None
                    else Text("yes" if enabled else "NO", "green" if enabled else "red"),
                    "yes",
                ]
        return out

    def update_view(self) -> None:
        """Redraw from the backend (called by the app's timer)."""
        sync_table(self.query_one("#control-table", DataTable), self._entries())
        self.query_one("#control-last", Static).update(self.last_result)

    def selected_key(self) -> str | None:
        table = self.query_one("#control-table", DataTable)
        if table.row_count == 0:
            return None
        return str(table.coordinate_to_cell_key(table.cursor_coordinate).row_key.value)

    def action_switch(self, enable: bool) -> None:
        key = self.selected_key()
        if key is None:
            return
        verb = "enable" if enable else "disable"
        name, _, behaviour = key.partition("/")
        row = self.backend.row(name)
        moves = bool(behaviour) or (enable and row is not None and row.role in MOVER_ROLES)
        what = f"behaviour {behaviour} of {name}" if behaviour else name

        def run(confirmed: bool | None = True) -> None:
            if not confirmed:
                self._show(f"{verb} {what}: cancelled")
                return
            self._show(f"{verb} {what}…")
            if behaviour:
                args = (control.set_behaviour, self.backend, name, behaviour, enable)
            else:
                args = (control.switch, self.backend, name, enable)
            in_background(self.app, self.backend, *args, done=self._done)

        if moves:
            self.app.push_screen(
                ConfirmScreen(f"[b]{verb.upper()}[/b] {what}?\nThis can make the robot move."), run
            )
        else:
            run(True)

    def _done(self, result: control.ActionResult) -> None:
        self._show(str(result))
        self.backend.refresh_now()

    def _show(self, message: str) -> None:
        self.last_result = message
        self.query_one("#control-last", Static).update(message)
