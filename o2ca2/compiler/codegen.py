"""Small helpers that write Python source already formatted the way ``ruff format`` would.

The emitters never depend on a formatter: calls and signatures go on one line when they fit in
:data:`LINE_LENGTH` columns, otherwise one argument per line with a trailing comma (which
``ruff format`` keeps as it is). Output is therefore stable whatever ruff version is installed.
"""

from __future__ import annotations

import keyword
from collections.abc import Sequence

__all__ = [
    "LINE_LENGTH",
    "call",
    "docstring",
    "field_line",
    "py_name",
    "python_literal",
    "signature",
    "string_lines",
    "tuple_text",
]

LINE_LENGTH = 100
INDENT = "    "


def call(head: str, args: Sequence[str], indent: int, tail: str = "") -> str:
    """``head(args)tail`` at ``indent`` levels: on one line if it fits, else exploded.

    ``head`` includes everything before the opening parenthesis (``x = Foo``); the result has no
    trailing newline and its first line is indented.
    """
    pad = INDENT * indent
    one_line = f"{pad}{head}({', '.join(args)}){tail}"
    if len(one_line) <= LINE_LENGTH and "\n" not in one_line:
        return one_line
    inner = INDENT * (indent + 1)
    body = "".join(f"{inner}{_reindent(arg, indent + 1)},\n" for arg in args)
    return f"{pad}{head}(\n{body}{pad}){tail}"


def _reindent(text: str, indent: int) -> str:
    """Continuation lines of a multi-line argument, shifted to ``indent``."""
    if "\n" not in text:
        return text
    first, *rest = text.split("\n")
    return "\n".join([first, *(INDENT * indent + line if line else line for line in rest)])


def signature(name: str, params: Sequence[str], returns: str, indent: int) -> str:
    """A ``def`` line (or exploded ``def``) ending with a colon."""
    return call(f"def {name}", params, indent, f" -> {returns}:")


def docstring(text: str, indent: int) -> str:
    """A triple-quoted docstring at ``indent`` levels (no trailing newline)."""
    pad = INDENT * indent
    text = text.strip().replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    if text.endswith('"'):
        text += " "
    lines = [line.rstrip() for line in text.splitlines()] or [""]
    if len(lines) == 1:  # ruff keeps a one-line docstring on one line, however long
        return f'{pad}"""{lines[0]}"""'
    body = "\n".join(pad + line if line else "" for line in lines)
    return f'{pad}"""{body.lstrip()}\n{pad}"""'


def string_lines(text: str, indent: int) -> str:
    """A long string as parenthesized implicit concatenation, one source line per text line."""
    pieces = text.splitlines(keepends=True)
    single = python_literal(text)
    if len(INDENT * indent) + len(single) <= LINE_LENGTH - 20 or len(pieces) <= 1:
        return single
    inner = INDENT * (indent + 1)
    body = "\n".join(inner + python_literal(piece) for piece in pieces)
    return f"(\n{body}\n{INDENT * indent})"


def py_name(name: str) -> str:
    """An IDL identifier as a Python name: a Python keyword gets a trailing ``_`` (``from_``)."""
    return f"{name}_" if keyword.iskeyword(name) else name


def field_line(name: str, annotation: str, default: str | None, alias: str | None) -> str:
    """A model field ``name: annotation = default`` (with ``Field(alias=...)`` when renamed)."""
    if alias is not None:
        if default is None:
            default = f'Field(alias="{alias}")'
        elif default.startswith("Field("):
            default = f'{default[:-1]}, alias="{alias}")'
        else:
            default = f'Field({default}, alias="{alias}")'
    text = f"{INDENT}{name}: {annotation}"
    if default is None:
        return text
    if default.startswith("Field(") and len(text) + len(default) > LINE_LENGTH - 3:
        return call(
            f"{name}: {annotation} = Field", [a.strip() for a in _split_args(default[6:-1])], 1
        )
    return f"{text} = {default}"


def _split_args(text: str) -> list[str]:
    """Top-level comma-separated parts of an argument list."""
    parts, depth, current = [], 0, ""
    for char in text:
        depth += char in "([{"
        depth -= char in ")]}"
        if char == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += char
    return [*parts, current]


def tuple_text(items: Sequence[str]) -> str:
    """A tuple display: ``()``, ``(a,)`` or ``(a, b)``."""
    if len(items) == 1:
        return f"({items[0]},)"
    return f"({', '.join(items)})"


def python_literal(value: object) -> str:
    """Source text of a constant value (str, int, float, bool, None)."""
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, float):
        if value != value:
            return 'float("nan")'
        if value in (float("inf"), float("-inf")):
            return 'float("inf")' if value > 0 else '-float("inf")'
    return repr(value)


def _string(value: str) -> str:
    """A double-quoted string literal (the quote style ruff prefers)."""
    text = repr(value)
    if text.startswith("'") and '"' not in value:
        text = '"' + text[1:-1].replace("\\'", "'") + '"'
    return text
