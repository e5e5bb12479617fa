"""Text plots for the terminal: strip charts and the top view of the tank (pure functions)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from rich.text import Text

__all__ = ["PALETTE", "gauge", "line_chart", "tank_view"]

PALETTE = ("green", "cyan", "magenta", "yellow", "red", "blue", "white")
_ARROWS = "↑↗→↘↓↙←↖"  # yaw 0 (+x, up), clockwise seen from above (z down)


def line_chart(
    series: Sequence[tuple[str, Sequence[float], str]],
    width: int,
    height: int,
    lo: float,
    hi: float,
    title: str = "",
) -> Text:
    """A strip chart of the last ``width - 7`` values of each ``(label, values, style)``."""
    width, height = max(width, 12), max(height, 3)
    plot_w = width - 7
    grid: list[list[tuple[str, str]]] = [[(" ", "")] * plot_w for _ in range(height)]
    zero_row = _row(0.0, lo, hi, height) if lo < 0.0 < hi else None
    if zero_row is not None:
        grid[zero_row] = [("·", "dim")] * plot_w
    for _, values, style in series:
        tail = list(values)[-plot_w:]
        offset = plot_w - len(tail)
        for i, value in enumerate(tail):
            if value is None or not math.isfinite(value):
                continue
            grid[_row(value, lo, hi, height)][offset + i] = ("•", style)
    text = Text()
    if title:
        text.append(title + "\n", style="bold")
    for r, cells in enumerate(grid):
        label = hi if r == 0 else lo if r == height - 1 else (0.0 if r == zero_row else None)
        text.append(f"{label:>6.2f}│" if label is not None else "      │", style="dim")
        for char, style in cells:
            text.append(char, style=style)
        text.append("\n")
    for label, values, style in series:
        last = f" {values[-1]:+.2f}" if len(values) else " -"
        text.append(f"• {label}{last}  ", style=style)
    return text


def _row(value: float, lo: float, hi: float, height: int) -> int:
    span = (hi - lo) or 1.0
    frac = (min(max(value, lo), hi) - lo) / span
    return round((1.0 - frac) * (height - 1))


def gauge(value: float, width: int = 21, label: str = "") -> Text:
    """A centred bar for ``value`` in [-1, 1]: ``[-----|####      ]``."""
    width = max(width, 5) | 1
    half = width // 2
    filled = round(abs(max(-1.0, min(1.0, value))) * half)
    cells = [" "] * width
    cells[half] = "│"
    for i in range(1, filled + 1):
        cells[half + (i if value > 0 else -i)] = "█"
    text = Text(f"{label:>6} " if label else "")
    text.append("[" + "".join(cells) + "]", style="bold green" if value else "dim")
    text.append(f" {value:+.2f}")
    return text


def tank_view(
    radius_m: float,
    pose: tuple[float, float, float | None] | None,
    trail: Sequence[tuple[float, float]],
    target: tuple[float, float] | None,
    width: int = 41,
    height: int = 21,
) -> Text:
    """Top view of the circular tank: +x up, +y right (z down), robot arrow, trail, target ✕."""
    width, height = max(width, 11), max(height, 7)
    # A terminal cell is about twice as tall as it is wide: keep the tank round.
    width, height = min(width, 2 * height + 1), min(height, width // 2 + 1)
    grid = [[(" ", "")] * width for _ in range(height)]

    def cell(x: float, y: float) -> tuple[int, int] | None:
        col = round((y + radius_m) / (2 * radius_m) * (width - 1))
        row = round((radius_m - x) / (2 * radius_m) * (height - 1))
        return (row, col) if 0 <= row < height and 0 <= col < width else None

    for i in range(4 * (width + height)):
        a = 2 * math.pi * i / (4 * (width + height))
        if (rc := cell(radius_m * math.cos(a), radius_m * math.sin(a))) is not None:
            grid[rc[0]][rc[1]] = ("·", "blue")
    if (rc := cell(0.0, 0.0)) is not None:
        grid[rc[0]][rc[1]] = ("+", "dim")
    for x, y in trail:
        if (rc := cell(x, y)) is not None:
            grid[rc[0]][rc[1]] = ("∙", "yellow")
    if target is not None and (rc := cell(*target)) is not None:
        grid[rc[0]][rc[1]] = ("✕", "bold red")
    if pose is not None and (rc := cell(pose[0], pose[1])) is not None:
        yaw = pose[2] or 0.0
        arrow = _ARROWS[round((yaw % (2 * math.pi)) / (math.pi / 4)) % 8]
        grid[rc[0]][rc[1]] = (arrow, "bold green")
    text = Text()
    for cells in grid:
        for char, style in cells:
            text.append(char, style=style)
        text.append("\n")
    if pose is not None:
        yaw_deg = "-" if pose[2] is None else f"{math.degrees(pose[2]):.0f}°"
        text.append(f"robot x={pose[0]:+.2f} y={pose[1]:+.2f} m yaw={yaw_deg}", style="green")
    else:
        text.append("robot: no pose", style="dim")
    if target is not None:
        text.append(f"\ntarget x={target[0]:+.2f} y={target[1]:+.2f} m", style="red")
    return text
