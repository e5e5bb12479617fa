"""Lark parse tree → IDL model (``model.py``), with positions, and comments kept as docs.

Names, bounds and constant expressions stay unresolved here; ``analyze.py`` resolves them.
"""

from __future__ import annotations

import ast
from typing import Any

from lark import Token, Transformer, Tree, v_args

from o2ca2.compiler import model as m
from o2ca2.compiler.comments import DocIndex

__all__ = ["TreeBuilder"]

_BASIC_KINDS = {
    "t_short": "int16",
    "t_long": "int32",
    "t_long_long": "int64",
    "t_unsigned_short": "uint16",
    "t_unsigned_long": "uint32",
    "t_unsigned_long_long": "uint64",
    "t_int8": "int8",
    "t_uint8": "uint8",
    "t_int16": "int16",
    "t_uint16": "uint16",
    "t_int32": "int32",
    "t_uint32": "uint32",
    "t_int64": "int64",
    "t_uint64": "uint64",
    "t_float": "float",
    "t_double": "double",
    "t_long_double": "long double",
    "t_char": "char",
    "t_wchar": "wchar",
    "t_boolean": "boolean",
    "t_octet": "octet",
}

_BINARY_OPS = (
    "bit_or",
    "bit_xor",
    "bit_and",
    "shift_left",
    "shift_right",
    "add",
    "sub",
    "mul",
    "div",
    "mod",
)


def _ident(token: Token) -> str:
    """An IDL identifier; a leading underscore escapes a keyword and is dropped (§7.2.3.1)."""
    text = str(token)
    return text[1:] if text.startswith("_") and len(text) > 1 else text


def _unescape(literal: str) -> str:
    """The value of a C-style quoted literal (without an ``L`` prefix)."""
    if literal.startswith("L"):
        literal = literal[1:]
    return ast.literal_eval(literal)


@v_args(meta=True)
class TreeBuilder(Transformer):
    """Transforms a parse tree of one file into a list of model declarations."""

    def __init__(self, display_path: str, docs: DocIndex) -> None:
        super().__init__(visit_tokens=False)
        self._path = display_path
        self._docs = docs

    # -- helpers ---------------------------------------------------------------------------
    def _pos(self, meta_or_token: Any) -> m.Position:
        return m.Position(self._path, meta_or_token.line, meta_or_token.column)

    def _document(self, decl: m.Decl, meta: Any, name_token: Token | None = None) -> None:
        if not decl.doc:
            last = name_token.line if name_token is not None else meta.line
            decl.doc = self._docs.doc_for(meta.line, meta.column, last)

    # -- top level ---------------------------------------------------------------------------
    def start(self, meta: Any, children: list[Any]) -> list[m.Decl]:
        return [decl for group in children for decl in group]

    def definition(self, meta: Any, children: list[Any]) -> list[m.Decl]:
        annotations, body = children
        decls = body if isinstance(body, list) else [body]
        for decl in decls:
            decl.annotations = annotations + decl.annotations
            if not decl.doc:
                decl.doc = self._docs.doc_for(meta.line, meta.column, decl.pos.line)
        return decls

    export = definition

    def module_dcl(self, meta: Any, children: list[Any]) -> m.Module:
        name, *groups = children
        return m.Module(
            name=_ident(name),
            pos=self._pos(name),
            definitions=[d for group in groups for d in group],
        )

    # -- names and expressions ---------------------------------------------------------------
    def relative_name(self, meta: Any, children: list[Token]) -> m.NamedType:
        return m.NamedType(tuple(_ident(t) for t in children), False, self._pos(meta))

    def absolute_name(self, meta: Any, children: list[Token]) -> m.NamedType:
        return m.NamedType(tuple(_ident(t) for t in children), True, self._pos(meta))

    def name_expr(self, meta: Any, children: list[m.NamedType]) -> m.Expr:
        named = children[0]
        return m.Expr("name", named.pos, (named.name, named.absolute))

    def integer_literal(self, meta: Any, children: list[Token]) -> m.Expr:
        text = str(children[0])
        if text.lower().startswith("0x"):
            value = int(text, 16)
        elif len(text) > 1 and text.startswith("0"):
            value = int(text, 8)
        else:
            value = int(text)
        return m.Expr("int", self._pos(children[0]), value)

    def float_literal(self, meta: Any, children: list[Token]) -> m.Expr:
        return m.Expr("float", self._pos(children[0]), float(str(children[0]).rstrip("dD")))

    def string_literal(self, meta: Any, children: list[Token]) -> m.Expr:
        value = "".join(_unescape(str(t)) for t in children)
        return m.Expr("string", self._pos(children[0]), value)

    def char_literal(self, meta: Any, children: list[Token]) -> m.Expr:
        return m.Expr("char", self._pos(children[0]), _unescape(str(children[0])))

    def true_literal(self, meta: Any, children: list[Any]) -> m.Expr:
        return m.Expr("bool", self._pos(meta), True)

    def false_literal(self, meta: Any, children: list[Any]) -> m.Expr:
        return m.Expr("bool", self._pos(meta), False)

    def _unary(self, op: str, meta: Any, children: list[m.Expr]) -> m.Expr:
        return m.Expr(op, self._pos(meta), None, (children[0],))

    def neg(self, meta: Any, children: list[m.Expr]) -> m.Expr:
        return self._unary("neg", meta, children)

    def pos(self, meta: Any, children: list[m.Expr]) -> m.Expr:
        return self._unary("pos", meta, children)

    def invert(self, meta: Any, children: list[m.Expr]) -> m.Expr:
        return self._unary("invert", meta, children)

    def __default__(self, data: str, children: list[Any], meta: Any) -> Any:
        if data in _BINARY_OPS:
            return m.Expr(data, self._pos(meta), None, tuple(children))
        if data in _BASIC_KINDS:
            return m.BasicType(_BASIC_KINDS[data], self._pos(meta))
        return Tree(data, children, meta)

    # -- types -------------------------------------------------------------------------------
    def sequence_type(self, meta: Any, children: list[Any]) -> m.SequenceType:
        element, bound = children
        return m.SequenceType(element, self._pos(meta), bound)

    def string_type(self, meta: Any, children: list[Any]) -> m.StringType:
        return m.StringType(False, self._pos(meta), children[0])

    def wide_string_type(self, meta: Any, children: list[Any]) -> m.StringType:
        return m.StringType(True, self._pos(meta), children[0])

    def declarators(self, meta: Any, children: list[Any]) -> list[tuple[Token, list[m.Expr]]]:
        return children

    def declarator(self, meta: Any, children: list[Any]) -> tuple[Token, list[m.Expr]]:
        return children[0], children[1:]

    def fixed_array_size(self, meta: Any, children: list[m.Expr]) -> m.Expr:
        return children[0]

    def member(self, meta: Any, children: list[Any]) -> list[m.Member]:
        annotations, type_, declarators = children
        members = []
        for name, dims in declarators:
            member = m.Member(
                name=_ident(name),
                pos=self._pos(name),
                annotations=list(annotations),
                type=type_,
                dim_exprs=dims,
            )
            self._document(member, meta, name)
            members.append(member)
        return members

    def struct_dcl(self, meta: Any, children: list[Any]) -> m.Struct:
        name, base, *groups = children
        return m.Struct(
            name=_ident(name),
            pos=self._pos(name),
            base=base,
            members=[member for group in groups for member in group],
        )

    def struct_forward_dcl(self, meta: Any, children: list[Token]) -> m.Struct:
        return m.Struct(name=_ident(children[0]), pos=self._pos(children[0]), forward=True)

    def union_dcl(self, meta: Any, children: list[Any]) -> m.Union_:
        name, _switch_annotations, switch, *cases = children
        return m.Union_(name=_ident(name), pos=self._pos(name), switch=switch, cases=cases)

    def union_forward_dcl(self, meta: Any, children: list[Token]) -> m.Union_:
        return m.Union_(name=_ident(children[0]), pos=self._pos(children[0]), forward=True)

    def case(self, meta: Any, children: list[Any]) -> m.Case:
        *labels, member = children
        return m.Case(label_exprs=labels, member=member)

    def case_label(self, meta: Any, children: list[m.Expr]) -> m.Expr:
        return children[0]

    def default_label(self, meta: Any, children: list[Any]) -> None:
        return None

    def element_spec(self, meta: Any, children: list[Any]) -> m.Member:
        annotations, type_, (name, dims) = children
        member = m.Member(
            name=_ident(name),
            pos=self._pos(name),
            annotations=list(annotations),
            type=type_,
            dim_exprs=dims,
        )
        self._document(member, meta, name)
        return member

    def enum_dcl(self, meta: Any, children: list[Any]) -> m.Enum:
        name, *enumerators = children
        return m.Enum(
            name=_ident(name),
            pos=self._pos(name),
            enumerators=[e for e in enumerators if e is not None],
        )

    def enumerator(self, meta: Any, children: list[Any]) -> m.Enumerator:
        annotations, name = children
        enumerator = m.Enumerator(name=_ident(name), pos=self._pos(name), annotations=annotations)
        self._document(enumerator, meta, name)
        return enumerator

    def typedef_dcl(self, meta: Any, children: list[Any]) -> list[m.Typedef]:
        type_, declarators = children
        return [
            m.Typedef(name=_ident(name), pos=self._pos(name), type=type_, dim_exprs=dims)
            for name, dims in declarators
        ]

    def const_dcl(self, meta: Any, children: list[Any]) -> m.Const:
        type_, name, expr = children
        return m.Const(name=_ident(name), pos=self._pos(name), type=type_, expr=expr)

    def except_dcl(self, meta: Any, children: list[Any]) -> m.ExceptionDef:
        name, *groups = children
        return m.ExceptionDef(
            name=_ident(name),
            pos=self._pos(name),
            members=[member for group in groups for member in group],
        )

    # -- interfaces --------------------------------------------------------------------------
    def interface_dcl(self, meta: Any, children: list[Any]) -> m.Interface:
        name = children[0]
        bases = [c for c in children[1:] if isinstance(c, m.NamedType)]
        body = [d for c in children[1:] if isinstance(c, list) for d in c]
        return m.Interface(name=_ident(name), pos=self._pos(name), bases=bases, body=body)

    def interface_forward_dcl(self, meta: Any, children: list[Token]) -> m.Interface:
        return m.Interface(name=_ident(children[0]), pos=self._pos(children[0]), forward=True)

    def void_type(self, meta: Any, children: list[Any]) -> None:
        return None

    def oneway(self, meta: Any, children: list[Any]) -> bool:
        return True

    def readonly(self, meta: Any, children: list[Any]) -> bool:
        return True

    def op_dcl(self, meta: Any, children: list[Any]) -> m.Operation:
        oneway, result, name, parameters, raises = children
        return m.Operation(
            name=_ident(name),
            pos=self._pos(name),
            result=result,
            parameters=parameters or [],
            raises=raises or [],
            oneway=bool(oneway),
        )

    def parameters(self, meta: Any, children: list[m.Parameter]) -> list[m.Parameter]:
        return children

    def parameter(self, meta: Any, children: list[Any]) -> m.Parameter:
        annotations, direction, type_, name = children
        return m.Parameter(
            name=_ident(name),
            pos=self._pos(name),
            annotations=annotations,
            direction=direction,
            type=type_,
        )

    def dir_in(self, meta: Any, children: list[Any]) -> str:
        return "in"

    def dir_out(self, meta: Any, children: list[Any]) -> str:
        return "out"

    def dir_inout(self, meta: Any, children: list[Any]) -> str:
        return "inout"

    def raises_expr(self, meta: Any, children: list[m.NamedType]) -> list[m.NamedType]:
        return children

    def attr_dcl(self, meta: Any, children: list[Any]) -> list[m.Attribute]:
        readonly, type_, *names = children
        return [
            m.Attribute(name=_ident(n), pos=self._pos(n), type=type_, readonly=bool(readonly))
            for n in names
        ]

    # -- annotations -------------------------------------------------------------------------
    def annotations(self, meta: Any, children: list[m.Annotation]) -> list[m.Annotation]:
        return children

    def annotation_appl(self, meta: Any, children: list[Any]) -> m.Annotation:
        name, params = children
        return m.Annotation(name=name, pos=self._pos(meta), params=params or {})

    def annotation_name(self, meta: Any, children: list[m.NamedType]) -> str:
        return "::".join(children[0].name)

    def default_annotation_name(self, meta: Any, children: list[Any]) -> str:
        return "default"

    def single_annotation_param(self, meta: Any, children: list[m.Expr]) -> dict[str, m.Expr]:
        return {"value": children[0]}

    def annotation_params(self, meta: Any, children: list[Any]) -> dict[str, m.Expr]:
        return dict(children)

    def annotation_param(self, meta: Any, children: list[Any]) -> tuple[str, m.Expr]:
        return str(children[0]), children[1]
