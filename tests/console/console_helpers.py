"""Helpers of the console tests."""

from __future__ import annotations

import io
from typing import Any

__all__ = ["screen_text"]


def screen_text(app: Any) -> str:
    """The current screen as plain text (what a snapshot compares)."""
    from rich.console import Console

    width, height = app.size
    console = Console(width=width, height=height, file=io.StringIO(), record=True)
    console.print(app.screen._compositor.render_update(full=True))
    return console.export_text()
