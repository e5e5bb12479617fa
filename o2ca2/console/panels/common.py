"""Helpers shared by the panels."""

from __future__ import annotations

import contextlib
from collections.abc import Mapping, Sequence
from typing import Any

from textual.widgets import DataTable

__all__ = ["in_background", "sync_table"]


def in_background(app: Any, backend: Any, fn: Any, *args: Any, done: Any) -> None:
    """Run ``fn(*args)`` on the backend's worker pool, then ``done(result)`` on the UI thread."""

    def work() -> None:
        result = fn(*args)
        with contextlib.suppress(RuntimeError):  # the app has stopped
            app.call_from_thread(done, result)

    backend.submit(work)


def sync_table(table: DataTable[Any], rows: Mapping[str, Sequence[Any]]) -> None:
    """Make ``table`` show ``rows`` (key → cells) in order, keeping the cursor where it is.

    Rows are updated cell by cell; a change in the set or order of keys rebuilds the table.
    """
    current = [str(k.value) for k in table.rows]
    columns = list(table.columns)
    if current != list(rows):
        selected = None
        if table.row_count:
            try:
                selected = table.coordinate_to_cell_key(table.cursor_coordinate).row_key.value
            except Exception:
                selected = None
        table.clear()
        for key, cells in rows.items():
            table.add_row(*cells, key=key)
        if selected in rows:
            table.move_cursor(row=list(rows).index(selected))
        return
    for key, cells in rows.items():
        for column, cell in zip(columns, cells, strict=False):
            if table.get_cell(key, column) != cell:
                table.update_cell(key, column, cell)
