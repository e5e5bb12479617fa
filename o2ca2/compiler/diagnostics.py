"""Compiler messages: located errors (:class:`~o2ca2.errors.IdlError`) and warnings."""

from __future__ import annotations

import difflib
import logging
from collections.abc import Iterable
from dataclasses import dataclass, field

from o2ca2.compiler.model import Position
from o2ca2.errors import IdlError

__all__ = ["Diagnostics", "Warning_", "did_you_mean", "error_at"]

_log = logging.getLogger("o2ca2.compiler")


def error_at(pos: Position, message: str, source_line: str = "") -> IdlError:
    """An :class:`IdlError` at ``pos`` (not raised)."""
    return IdlError(message, pos.path, pos.line, pos.column, source_line)


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest candidate, or an empty string."""
    close = difflib.get_close_matches(name, sorted(set(candidates)), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


@dataclass(frozen=True)
class Warning_:
    """A compiler warning at a position."""

    pos: Position
    message: str

    def __str__(self) -> str:
        return f"{self.pos}: warning: {self.message}"


@dataclass
class Diagnostics:
    """Collects warnings and knows the source lines of every file read (for carets)."""

    warnings: list[Warning_] = field(default_factory=list)
    sources: dict[str, list[str]] = field(default_factory=dict)

    def warn(self, pos: Position, message: str) -> None:
        """Record (and log) a warning."""
        warning = Warning_(pos, message)
        if warning not in self.warnings:
            self.warnings.append(warning)
            _log.warning("%s", warning)

    def error(self, pos: Position, message: str) -> IdlError:
        """An :class:`IdlError` at ``pos`` with its source line (raise it)."""
        lines = self.sources.get(pos.path, [])
        line = lines[pos.line - 1] if 0 < pos.line <= len(lines) else ""
        return error_at(pos, message, line)
