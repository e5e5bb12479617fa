"""Source comments as documentation: which comment documents which declaration.

A comment block right above a declaration (each comment starting its own line, no blank line in
between) documents it; otherwise a comment after it on the same line does. ``///`` and ``/** */``
are treated like ``//`` and ``/* */``.
"""

from __future__ import annotations

from dataclasses import dataclass

from lark import Token

__all__ = ["Comment", "DocIndex", "clean_comment", "make_comment"]


@dataclass(frozen=True)
class Comment:
    """One source comment: its first and last line, column and cleaned text."""

    line: int
    end_line: int
    column: int
    text: str


def clean_comment(raw: str) -> str:
    """The text of a ``//`` or ``/* */`` comment without its markers and leading stars."""
    if raw.startswith("//"):
        return raw.lstrip("/").strip()
    body = raw[2:-2]
    lines = [line.strip() for line in body.splitlines()]
    lines = [line[1:].strip() if line.startswith("*") else line for line in lines]
    while lines and not lines[0]:
        lines.pop(0)
    while lines and not lines[-1]:
        lines.pop()
    return "\n".join(lines)


class DocIndex:
    """Finds the comment that documents a declaration: the block right above it, or a comment
    on the same line after it."""

    def __init__(self, comments: list[Comment], lines: list[str]) -> None:
        self._by_end = {c.end_line: c for c in comments if _starts_line(c, lines)}
        self._trailing = {c.line: c for c in comments if not _starts_line(c, lines)}
        self._ends = sorted(self._by_end)
        self._lines = lines

    def doc_for(self, first_line: int, column: int, last_line: int | None = None) -> str:
        """The documentation of a declaration starting at ``first_line``:``column`` (its name
        on ``last_line``). Only a declaration that starts its line has one, so the members of a
        one-line ``enum E { A, B };`` do not take the enum's comment."""
        text = self._lines[first_line - 1] if 0 < first_line <= len(self._lines) else ""
        if text[: column - 1].strip():
            return ""
        block: list[str] = []
        line = first_line - 1
        while line in self._by_end:
            comment = self._by_end[line]
            block.insert(0, comment.text)
            line = comment.line - 1
        if block:
            return "\n".join(block).strip()
        trailing = self._trailing.get(last_line or first_line) or self._trailing.get(first_line)
        return trailing.text if trailing else ""

    def file_doc(self) -> str:
        """The comment block that starts on line 1 of the file, if any."""
        block: list[str] = []
        expected = 1
        for end in self._ends:
            comment = self._by_end[end]
            if comment.line != expected:
                break
            block.append(comment.text)
            expected = comment.end_line + 1
        return "\n".join(block).strip()


def _starts_line(comment: Comment, lines: list[str]) -> bool:
    line = lines[comment.line - 1] if 0 < comment.line <= len(lines) else ""
    return not line[: comment.column - 1].strip()


def comment_end(comment_token: Token) -> int:
    """The last line of a comment token."""
    return comment_token.line + str(comment_token).count("\n")


def make_comment(token: Token) -> Comment:
    """A :class:`Comment` from a lexed ``COMMENT`` token."""
    return Comment(token.line, comment_end(token), token.column, clean_comment(str(token)))
