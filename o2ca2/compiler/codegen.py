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
    "class_line",
    "docstring",
    "field_line",
    "py_name",
    "python_literal",
    "signature",
    "split_subscript",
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
    """A ``def`` line (or exploded ``def``) ending with a colon; a return annotation too long
    for the closing line is split like a subscript, one element per line."""
    text = call(f"def {name}", params, indent, f" -> {returns}:")
    last = text.rsplit("\n", 1)[-1]
    opening = returns.find("[")
    if len(last) <= LINE_LENGTH or opening <= 0 or not returns.endswith("]"):
        return text
    pad = INDENT * indent
    items = _split_args(returns[opening + 1 : -1])
    body = "".join(f"{pad}{INDENT}{item.strip()},\n" for item in items)
    closing = f"{pad}) -> {returns[:opening]}[\n{body}{pad}]:"
    return text.rsplit("\n", 1)[0] + "\n" + closing


def docstring(text: str, indent: int) -> str:
    """A triple-quoted docstring at ``indent`` levels (no trailing newline)."""
    pad = INDENT * indent
    text = text.strip().replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    lines = [line.rstrip() for line in text.splitlines()] or [""]
    # a quote next to the delimiters would make four in a row; ruff format pads them the same way
    if lines[0].startswith('"'):
        lines[0] = " " + lines[0]
    if len(lines) == 1 and lines[0].endswith('"'):  # a longer one closes on its own line
        lines[0] += " "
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
    """A model field ``name: annotation = default`` (with ``Field(alias=...)`` when renamed),
    laid out as ``ruff format`` does when it is longer than a line."""
    if alias is not None:
        if default is None:
            default = f'Field(alias="{alias}")'
        elif default.startswith("Field("):
            default = f'{default[:-1]}, alias="{alias}")'
        else:
            default = f'Field({default}, alias="{alias}")'
    prefix = f"{INDENT}{name}: "
    line = prefix + annotation + (f" = {default}" if default is not None else "")
    if len(line) <= LINE_LENGTH:
        return line
    if default is None:
        return split_subscript(prefix, annotation, "", 1) or line
    if default.startswith("Field("):
        args = [a.strip() for a in _split_args(default[6:-1])]
        if len(f"{prefix}{annotation} = Field(") <= LINE_LENGTH:
            return call(f"{name}: {annotation} = Field", args, 1)
        head = split_subscript(prefix, annotation, " = Field(", 1) or _parenthesized(
            prefix, annotation, " = Field("
        )
        body = "".join(f"{INDENT * 2}{arg},\n" for arg in args)
        if head is not None:
            return f"{head}\n{body}{INDENT})"
        return call(f"{name}: {annotation} = Field", args, 1)
    split = split_subscript(prefix, annotation, f" = {default}", 1)
    if split is None and len(f"{prefix}{annotation} = (") > LINE_LENGTH:
        split = _parenthesized(prefix, annotation, f" = {default}")
    if split is not None:
        return split
    if "[" not in annotation and len(INDENT * 2 + default) <= LINE_LENGTH:
        head = f"{prefix}{annotation} = ("
        if len(head) <= LINE_LENGTH:
            return f"{head}\n{INDENT * 2}{default}\n{INDENT})"
    return line


def split_subscript(prefix: str, annotation: str, suffix: str, indent: int) -> str | None:
    """``prefix X[`` / ``inner`` / ``]suffix`` on three lines (ruff's split of a long subscript),
    or None when ``annotation`` is not ``X[...]`` or a part still does not fit."""
    opening = annotation.find("[")
    if opening <= 0 or not annotation.endswith("]") or "|" in annotation:
        return None
    outer, inner = annotation[:opening], annotation[opening + 1 : -1]
    lines = [
        f"{prefix}{outer}[",
        f"{INDENT * (indent + 1)}{inner}",
        f"{INDENT * indent}]{suffix}",
    ]
    if any(len(text) > LINE_LENGTH for text in lines):
        return None
    return "\n".join(lines)


def _parenthesized(prefix: str, annotation: str, suffix: str) -> str | None:
    """A long union annotation ``A | None`` inside parentheses, as ruff lays it out."""
    if " | " not in annotation:
        return None
    lines = [f"{prefix}(", f"{INDENT * 2}{annotation}", f"{INDENT})" + suffix]
    if any(len(text) > LINE_LENGTH for text in lines):
        return None
    return "\n".join(lines)


def class_line(name: str, bases: Sequence[str]) -> str:
    """``class name(bases):``, exploded (with a trailing comma) when it is too long."""
    return call(f"class {name}", bases, 0, ":")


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
