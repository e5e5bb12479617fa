"""Objects panel: the live table of every object, the selected one's detail, the feed."""

from __future__ import annotations

import json
import time
from typing import Any

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.widgets import DataTable, RichLog, Static

from o2ca2.console.backend import Backend, FeedEntry, ObjectRow
from o2ca2.console.panels.common import sync_table

__all__ = ["ObjectsPanel", "format_row"]

COLUMNS = (
    ("name", "NAME"),
    ("host", "HOST"),
    ("interface", "INTERFACE"),
    ("state", "STATE"),
    ("enabled", "ENABLED"),
    ("period", "PERIOD s"),
    ("overruns", "OVERRUNS"),
    ("late", "LATE p99 ms"),
    ("lat", "REQ p99 ms"),
)
_SEVERITY_STYLE = {"error": "bold red", "warning": "yellow", "info": ""}
_HIDDEN_ATTRIBUTES = ("frame", "image", "camera")


def _ms(summary: Any) -> str:
    if not isinstance(summary, dict) or not summary.get("count"):
        return "-"
    return f"{summary.get('p99_s', 0.0) * 1e3:.2f}"


def format_row(row: ObjectRow) -> list[Any]:
    """The table cells of one object."""
    s = row.status or {}
    state = row.state
    style = {
        "running": "green",
        "unreachable": "bold red",
        "stopped": "red",
        "gone": "bold red",
    }.get(state, "yellow")
    enabled = row.enabled
    period = s.get("period_s")
    overruns = int(s.get("overruns", 0) or 0)
    return [
        row.name,
        row.host or "-",
        row.interface or "-",
        Text(state, style=style),
        "-" if enabled is None else Text("yes" if enabled else "NO", "green" if enabled else "red"),
        "-" if period is None else f"{period:g}",
        Text(str(overruns), style="yellow" if overruns else ""),
        _ms(s.get("lateness")),
        _ms(s.get("request_latency")),
    ]


def format_entry(entry: FeedEntry) -> Text:
    """One feed line: time, object, kind, message."""
    stamp = time.strftime("%H:%M:%S", time.localtime(entry.wall_s))
    text = Text(f"{stamp} ", style="dim")
    text.append(f"{entry.object} ", style="bold")
    text.append(f"{entry.kind}: ", style=_SEVERITY_STYLE.get(entry.severity, ""))
    text.append(entry.message)
    return text


class ObjectsPanel(Vertical):
    """Objects table (top), the selected object's detail (bottom left), notifications feed."""

    DEFAULT_CSS = """
    ObjectsPanel #objects-table { height: 1fr; }
    ObjectsPanel #objects-bottom { height: 1fr; }
    ObjectsPanel #objects-detail { width: 1fr; border: round $primary; padding: 0 1; }
    ObjectsPanel #feed { width: 1fr; border: round $secondary; }
    """

    def __init__(self, backend: Backend) -> None:
        super().__init__(id="objects-panel")
        self.backend = backend
        self._feed_seq = 0
        self._selected: str | None = None
        self._attr_values: dict[str, Any] = {}
        self._attr_handles: list[Any] = []
        self._selected_described = False

    def compose(self) -> ComposeResult:
        table: DataTable[Any] = DataTable(id="objects-table", cursor_type="row")
        for key, label in COLUMNS:
            table.add_column(label, key=key)
        yield table
        with Horizontal(id="objects-bottom"):
            with VerticalScroll(id="objects-detail") as detail:
                detail.border_title = "detail"
                yield Static("select an object", id="objects-detail-text")
            feed = RichLog(id="feed", max_lines=500, wrap=True, markup=False)
            feed.border_title = "notifications"
            yield feed

    @property
    def selected(self) -> str | None:
        """The name of the object under the table cursor."""
        table = self.query_one("#objects-table", DataTable)
        if table.row_count == 0:
            return None
        try:
            return str(table.coordinate_to_cell_key(table.cursor_coordinate).row_key.value)
        except Exception:
            return None

    def update_view(self) -> None:
        """Redraw from the backend's current picture (called by the app's timer)."""
        rows = self.backend.rows()
        table = self.query_one("#objects-table", DataTable)
        table.border_title = "objects" + (
            "" if self.backend.naming_ok is not False else "  (name server unreachable)"
        )
        sync_table(table, {r.name: format_row(r) for r in rows})
        feed = self.query_one("#feed", RichLog)
        for entry in self.backend.feed(self._feed_seq):
            feed.write(format_entry(entry))
            self._feed_seq = entry.seq
        name = self.selected
        row = next((r for r in rows if r.name == name), None)
        described = row is not None and row.description is not None
        if name != self._selected or (described and not self._selected_described):
            self._select(name)
            self._selected_described = described
        self.query_one("#objects-detail-text", Static).update(self._detail(row))

    def _select(self, name: str | None) -> None:
        for handle in self._attr_handles:
            handle.undeclare()
        self._attr_handles, self._attr_values, self._selected = [], {}, name
        row = self.backend.row(name) if name else None
        if row is None:
            return
        for attr in row.published:
            if any(word in attr.lower() for word in _HIDDEN_ATTRIBUTES):
                continue
            self._attr_handles.append(
                self.backend.watch(name, attr, self._on_attribute)  # type: ignore[arg-type]
            )

    def _on_attribute(self, key: str, value: Any) -> None:
        self._attr_values[key.rsplit("/", 1)[-1]] = value

    def _detail(self, row: ObjectRow | None) -> Text:
        if row is None:
            return Text("select an object", style="dim")
        text = Text(f"{row.name}\n", style="bold")
        d, s = row.description or {}, row.status or {}
        facts = {
            "interface": row.interface,
            "host / pid": f"{row.host} / {row.pid}",
            "state": f"{row.state}, enabled: {row.enabled}",
            "period [s]": f"{s.get('period_s')}  priority: {s.get('priority')}",
            "steps": f"{s.get('steps')}  overruns: {s.get('overruns')}  "
            f"missed: {s.get('missed_periods')}  errors: {s.get('step_errors')}",
            "p99 ms": f"exec {_ms(s.get('execution'))}  late {_ms(s.get('lateness'))}  "
            f"request {_ms(s.get('request_latency'))}",
            "requests": f"{s.get('requests')}  errors: {s.get('request_errors')}  "
            f"queue: {s.get('queue_depth')}",
            "uptime [s]": None if "uptime_s" not in s else f"{s['uptime_s']:.1f}",
            "version": str(d.get("version_hash", ""))[:12],
            "operations": ", ".join(o for o in row.operations if not o.startswith("_")),
            "published": ", ".join(row.published),
        }
        for key, value in facts.items():
            text.append(f"{key:>11}: ", style="dim")
            text.append(f"{'-' if value in (None, '') else value}\n")
        if row.status_error:
            text.append(f"last error: {row.status_error}\n", style="red")
        for attr, value in sorted(self._attr_values.items()):
            text.append(f"\n{attr} ", style="bold cyan")
            text.append(json.dumps(value, indent=1, default=str)[:1500] + "\n")
        return text
