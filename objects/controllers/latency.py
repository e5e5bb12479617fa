"""Means and maxima of a few durations [s], written as one log line every ``every`` samples.

The deployed system's latency is measured stage by stage by the objects on the path (camera
frame → vision result → high-level step → set-point → low-level step → thrusters): each keeps
one :class:`LatencyLog` and logs a line like ::

    last 100 steps: pose mean 41 ms max 95 ms (n 100), target mean 38 ms max 92 ms (n 99)

which :func:`objects.supervision.deployed.latency_breakdown` reads back from the launch log.
"""

from __future__ import annotations

import logging
import math
import re
from collections.abc import Mapping

__all__ = ["LatencyLog", "parse_line"]

_ITEM = re.compile(
    r"(?P<key>[\w>.-]+) mean (?P<mean>-?\d+) ms max (?P<max>-?\d+) ms \(n (?P<n>\d+)\)"
)


class LatencyLog:
    """Collects named durations [s]; :meth:`add` returns the summary line every ``every``
    calls (``unit`` names what one call is: steps, frames, set-points)."""

    def __init__(self, every: int, unit: str = "steps") -> None:
        self._every = every
        self._unit = unit
        self._values: dict[str, list[float]] = {}
        self._count = 0

    def add(self, values: Mapping[str, float]) -> str:
        """Record one step's durations (non-finite ones are left out); every ``every`` calls,
        the summary line of the values since the last one (else "")."""
        for key, value in values.items():
            if math.isfinite(value):
                self._values.setdefault(key, []).append(value)
        self._count += 1
        if self._every <= 0 or self._count < self._every:
            return ""
        parts = [
            f"{key} mean {1e3 * sum(v) / len(v):.0f} ms max {1e3 * max(v):.0f} ms (n {len(v)})"
            for key, v in sorted(self._values.items())
        ]
        line = f"last {self._count} {self._unit}: " + ", ".join(parts)
        self._values, self._count = {}, 0
        return line

    def log(self, values: Mapping[str, float], logger: logging.Logger, name: str) -> None:
        """:meth:`add`, then write the summary line (if one is due) to ``logger`` as
        ``"<name>: <line>"``."""
        line = self.add(values)
        if line:
            logger.info("%s: %s", name, line)


def parse_line(text: str) -> dict[str, tuple[float, float, int]]:
    """The ``{key: (mean ms, max ms, n)}`` of one summary line (empty if it is not one)."""
    return {
        m.group("key"): (float(m.group("mean")), float(m.group("max")), int(m.group("n")))
        for m in _ITEM.finditer(text)
    }
