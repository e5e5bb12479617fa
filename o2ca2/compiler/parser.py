"""IDL text → model: preprocessing, the Lark parser, include resolution and located errors.

Preprocessing (OMG IDL 4.2 §7.3) is done here, line by line, before parsing: ``#include "f.idl"``
(or ``<f.idl>``) is recorded and resolved relative to the including file, then to each include
directory, then to the outermost package folder of the including file (``idl/``); ``#pragma``
lines are ignored with a warning; include guards (``#ifndef X`` / ``#define X`` / ``#endif``) are
accepted and ignored (each file is read once anyway). Any other directive is an error. Directive
lines are blanked, so line numbers stay exact.
"""

from __future__ import annotations

import logging
import os
import re
import threading
from collections.abc import Sequence
from functools import cache
from pathlib import Path

from lark import Lark, Token
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from o2ca2.compiler.build import TreeBuilder
from o2ca2.compiler.comments import Comment, DocIndex, make_comment
from o2ca2.compiler.diagnostics import Diagnostics, error_at
from o2ca2.compiler.model import IdlFile, Include, Position

__all__ = ["Loader", "parse_text"]

_log = logging.getLogger("o2ca2.compiler")

_DIRECTIVE = re.compile(r"^\s*#\s*(\w+)\s*(.*?)\s*$")
_INCLUDE = re.compile(r'^(?:"([^"]+)"|<([^>]+)>)$')
_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.DOTALL)
_GUARDS = {"ifndef", "ifdef", "define", "endif"}

# Friendly names of terminals in syntax errors.
_TOKEN_NAMES = {
    "SEMICOLON": "';'",
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "LPAR": "'('",
    "RPAR": "')'",
    "LSQB": "'['",
    "RSQB": "']'",
    "COMMA": "','",
    "COLON": "':'",
    "LESSTHAN": "'<'",
    "MORETHAN": "'>'",
    "EQUAL": "'='",
    "AT": "an annotation",
    "IDENTIFIER": "an identifier",
    "INTEGER": "an integer",
    "FLOAT": "a number",
    "STRING": "a string",
    "$END": "end of file",
}


@cache
def _lark() -> Lark:
    """The IDL parser, built once."""
    return Lark.open(
        "grammar.lark",
        rel_to=__file__,
        parser="lalr",
        propagate_positions=True,
        maybe_placeholders=True,
        lexer_callbacks={"COMMENT": _collect_comment},
    )


_comments: list[Token] = []  # filled by the lexer callback during one parse
_parse_lock = threading.Lock()


def _collect_comment(token: Token) -> Token:
    _comments.append(token)
    return token


def preprocess(text: str, display_path: str, diagnostics: Diagnostics) -> tuple[str, list[Include]]:
    """Blank the directive lines of ``text``; return the remaining text and the includes."""
    lines = text.splitlines()
    includes: list[Include] = []
    out: list[str] = []
    for number, line in enumerate(lines, start=1):
        match = _DIRECTIVE.match(line)
        if not match:
            out.append(line)
            continue
        directive, argument = match.groups()
        column = line.index("#") + 1
        pos = Position(display_path, number, column)
        if directive == "include":
            target = _INCLUDE.match(argument)
            if not target:
                raise error_at(pos, f"bad #include: {argument!r}", line)
            includes.append(Include(target.group(1) or target.group(2), pos, line))
        elif directive == "pragma":
            diagnostics.warn(pos, f"#pragma ignored: {argument}")
        elif directive not in _GUARDS:
            raise error_at(pos, f"unsupported preprocessor directive '#{directive}'", line)
        out.append("")
    return "\n".join(out) + "\n", includes


def parse_text(text: str, display_path: str, diagnostics: Diagnostics) -> IdlFile:
    """Parse one IDL source text (includes are recorded, not followed)."""
    source, includes = preprocess(text, display_path, diagnostics)
    lines = text.splitlines()
    with _parse_lock:  # the comment collector is shared by every parse
        _comments.clear()
        try:
            tree = _lark().parse(source)
        except UnexpectedInput as exc:
            raise _syntax_error(exc, display_path, lines) from None
        comments: list[Comment] = [make_comment(t) for t in _comments]
        _comments.clear()
    docs = DocIndex(comments, lines)
    definitions = TreeBuilder(display_path, docs).transform(tree)
    idl = IdlFile(Path(display_path), display_path, definitions, includes, lines)
    idl.doc = docs.file_doc()
    diagnostics.sources[display_path] = lines
    return idl


def _syntax_error(exc: UnexpectedInput, path: str, lines: list[str]) -> Exception:
    """A located :class:`IdlError` for a Lark parse error, with what was expected."""
    line = getattr(exc, "line", 0) or len(lines)
    column = getattr(exc, "column", 0) or 1
    if isinstance(exc, UnexpectedCharacters):
        message = f"syntax error: unexpected character {exc.char!r}"
    elif isinstance(exc, UnexpectedToken):
        line, column, message = _unexpected_token(exc, lines, line, column)
    else:  # UnexpectedEOF
        message = "syntax error: unexpected end of file"
    source_line = lines[line - 1] if 0 < line <= len(lines) else ""
    return error_at(Position(path, line, column), message, source_line)


def _unexpected_token(
    exc: UnexpectedToken, lines: list[str], line: int, column: int
) -> tuple[int, int, str]:
    token = exc.token
    expected = sorted({_TOKEN_NAMES.get(t, _keyword(t)) for t in exc.expected})
    if token.type == "$END":
        line, column = (len(lines), len(lines[-1]) + 1) if lines else (1, 1)
    previous = _previous_character(_without_comments(lines), line, column)
    if (
        expected == ["';'"]
        and previous is not None
        and (previous[0] < line or token.type == "$END")
    ):
        # A missing ';' is best shown right after the token that needs it.
        p_line, p_column = previous
        return (
            p_line,
            p_column + 1,
            f"syntax error: missing ';' after '{lines[p_line - 1][p_column - 1]}'",
        )
    found = "end of file" if token.type == "$END" else repr(str(token))
    message = f"syntax error: unexpected {found}"
    if 0 < len(expected) <= 6:
        message += f", expected {' or '.join(expected)}"
    elif "INTEGER" in exc.expected:
        message += ", expected a constant expression"
    before = lines[line - 1][: column - 1] if 0 < line <= len(lines) else ""
    if "'>'" in expected and ">>" in before:
        message += " (write '> >' to close two templates after a bound)"
    return line, column, message


def _without_comments(lines: list[str]) -> list[str]:
    """``lines`` with every comment blanked (same line and column numbers)."""
    text = "\n".join(lines)
    blank = _COMMENT.sub(lambda found: re.sub(r"[^\n]", " ", found.group()), text)
    return blank.split("\n")


def _previous_character(lines: list[str], line: int, column: int) -> tuple[int, int] | None:
    """Line and column of the last non-blank character before a position (None if none)."""
    text = lines[line - 1][: column - 1] if 0 < line <= len(lines) else ""
    while True:
        stripped = text.rstrip()
        if stripped:
            return line, len(stripped)
        line -= 1
        if line < 1:
            return None
        text = lines[line - 1]


def _keyword(terminal: str) -> str:
    return f"'{terminal.lower()}'" if terminal.isupper() else terminal


class Loader:
    """Reads IDL files and follows their includes, once per file; detects cycles."""

    def __init__(self, include_dirs: Sequence[Path] = (), diagnostics: Diagnostics | None = None):
        self.include_dirs = [Path(d).resolve() for d in include_dirs]
        self.diagnostics = diagnostics or Diagnostics()
        self._files: dict[Path, IdlFile] = {}
        self._stack: list[Path] = []

    def load(self, path: Path, module_name: str | None = None) -> IdlFile:
        """The parsed file at ``path`` with its includes loaded (recursively)."""
        path = Path(path).resolve()
        if path in self._files:
            return self._files[path]
        display = display_path(path)
        try:
            text = path.read_text(encoding="utf-8-sig")
        except OSError as exc:
            raise error_at(
                Position(display, 0, 0), f"cannot read IDL file: {exc.strerror}"
            ) from None
        idl = parse_text(text, display, self.diagnostics)
        idl.path = path
        idl.module_name = module_name or python_module_name(path, None)
        self._stack.append(path)
        try:
            for include in idl.includes:
                found, root = self._resolve(include, path)
                if found in self._stack:
                    chain = [display_path(p) for p in self._stack[self._stack.index(found) :]]
                    chain.append(display_path(found))
                    raise error_at(
                        include.pos, "include cycle: " + " -> ".join(chain), include.source_line
                    )
                idl.included_files.append(self.load(found, python_module_name(found, root)))
        finally:
            self._stack.pop()
        self._files[path] = idl
        return idl

    def _resolve(self, include: Include, including: Path) -> tuple[Path, Path]:
        """The file an include names, and the directory it was found relative to."""
        roots = [including.parent, *self.include_dirs]
        top = package_root(including)
        if top is not None and top not in roots:
            roots.append(top)
        for root in roots:
            candidate = (root / include.name).resolve()
            if candidate.is_file():
                return candidate, root
        searched = ", ".join(display_path(r) or "." for r in roots)
        raise error_at(
            include.pos,
            f"include file '{include.name}' not found (searched: {searched})",
            include.source_line,
        )


def display_path(path: Path) -> str:
    """``path`` relative to the working directory when it is below it, else absolute."""
    try:
        return os.path.relpath(path) if Path.cwd() in path.parents else str(path)
    except ValueError:  # pragma: no cover - other drive on Windows
        return str(path)


def package_root(path: Path) -> Path | None:
    """The outermost package folder holding ``path`` (``idl/`` for ``idl/common/types.idl``)."""
    top = None
    folder = path.parent
    while (folder / "__init__.py").is_file():
        top = folder
        folder = folder.parent
    return top


def python_module_name(path: Path, root: Path | None) -> str:
    """The dotted Python module generated from the IDL file at ``path``.

    Inside a package (folders with ``__init__.py``) it is the package path, e.g.
    ``idl/common/types.idl`` → ``idl.common.types``; otherwise the path relative to ``root``
    (the include directory it was found in), or the bare file name.
    """
    parts = [path.stem]
    folder = path.parent
    while (folder / "__init__.py").is_file():
        parts.insert(0, folder.name)
        folder = folder.parent
    if len(parts) == 1 and root is not None:
        try:
            relative = path.relative_to(root.resolve()).with_suffix("")
            parts = list(relative.parts)
        except ValueError:
            pass
    return ".".join(parts)
