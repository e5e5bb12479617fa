"""Name resolution and evaluation: fills the resolved fields of a loaded model.

For every file (includes first, each once) it registers declarations under their fully scoped
names, resolves each type name (IDL scoping: the current scope, then each enclosing scope),
evaluates constants, bounds, array sizes, enumerator values, union labels and annotation values.
Errors found on the way: unknown name (with "did you mean"), name not a type, duplicate
definition, bound or size not a positive integer constant, constant out of range.
"""

from __future__ import annotations

from typing import Any

from o2ca2.compiler import model as m
from o2ca2.compiler.annotations import check_annotations
from o2ca2.compiler.constants import ConstantEvaluator, underlying
from o2ca2.compiler.diagnostics import Diagnostics, did_you_mean

__all__ = ["Analyzer"]

_TYPE_DECLS = (m.Struct, m.Union_, m.Enum, m.Typedef)


class Analyzer:
    """Resolves names across every file it is given (one instance per compilation)."""

    def __init__(self, diagnostics: Diagnostics) -> None:
        self.diag = diagnostics
        self.symbols: dict[str, m.Decl] = {}
        self.modules: dict[str, m.Module] = {}
        self._done: set[int] = set()
        self._visible: set[Any] = set()  # source paths visible from the file being analyzed
        self._file: m.IdlFile | None = None
        self._forwards: list[m.NamedType] = []
        self._eval = ConstantEvaluator(self._lookup_value, diagnostics)

    # -- files -------------------------------------------------------------------------------
    def analyze(self, idl: m.IdlFile) -> m.IdlFile:
        """Analyze ``idl`` and (first) everything it includes."""
        if id(idl) in self._done:
            return idl
        self._done.add(id(idl))
        for included in idl.included_files:
            self.analyze(included)
        previous = (self._file, self._visible)
        self._file = idl
        self._visible = {f.path for f in closure(idl)}
        try:
            for decl in idl.definitions:
                self._definition(decl, ())
            self._finish_forwards()
            for named in self._forwards:
                raise self.diag.error(
                    named.pos, f"'{named.text}' is declared (forward) but never defined"
                )
        finally:
            self._file, self._visible = previous
        return idl

    # -- registration ------------------------------------------------------------------------
    def _register(self, decl: m.Decl, scope: tuple[str, ...], key: str | None = None) -> None:
        assert self._file is not None
        decl.scope = scope
        decl.source = self._file.path
        key = key or decl.scoped_name
        existing = self.symbols.get(key)
        if existing is not None:
            forward = getattr(existing, "forward", False)
            if forward and type(existing) is type(decl):
                existing.definition = decl  # type: ignore[attr-defined]
                if not getattr(decl, "forward", False):
                    self.symbols[key] = decl
                return
            if getattr(decl, "forward", False) and type(existing) is type(decl):
                return
            raise self.diag.error(
                decl.pos, f"duplicate definition of '{key}' (first defined at {existing.pos})"
            )
        if key in self.modules:
            raise self.diag.error(decl.pos, f"'{key}' is already a module")
        self.symbols[key] = decl

    def _definition(self, decl: m.Decl, scope: tuple[str, ...]) -> None:
        check_annotations(decl, self.diag)
        if isinstance(decl, m.Module):
            self._module(decl, scope)
        elif isinstance(decl, m.Const):
            self._const(decl, scope)
        elif isinstance(decl, m.Struct):
            self._struct(decl, scope)
        elif isinstance(decl, m.Union_):
            self._union(decl, scope)
        elif isinstance(decl, m.Enum):
            self._enum(decl, scope)
        elif isinstance(decl, m.Typedef):
            self._register(decl, scope)
            self._type(decl.type, scope)
            decl.dims = [self._positive(e, scope, "array size") for e in decl.dim_exprs]
        elif isinstance(decl, m.ExceptionDef):
            self._register(decl, scope)
            self._members(decl.members, (*scope, decl.name), scope)
        elif isinstance(decl, m.Interface):
            self._interface(decl, scope)
        self._annotation_values(decl, scope)

    def _module(self, module: m.Module, scope: tuple[str, ...]) -> None:
        module.scope = scope
        assert self._file is not None
        module.source = self._file.path
        key = module.scoped_name
        if key in self.symbols:
            raise self.diag.error(
                module.pos,
                f"duplicate definition of '{key}' (first defined at {self.symbols[key].pos})",
            )
        self.modules.setdefault(key, module)
        for decl in module.definitions:
            self._definition(decl, (*scope, module.name))

    def _const(self, const: m.Const, scope: tuple[str, ...]) -> None:
        self._type(const.type, scope)
        assert const.expr is not None
        value = self._evaluate(const.expr, scope)
        const.value = self._eval.convert(
            value, const.type, const.expr.pos, f"constant '{const.name}'"
        )
        self._register(const, scope)

    def _struct(self, struct: m.Struct, scope: tuple[str, ...]) -> None:
        self._register(struct, scope)
        if struct.forward:
            return
        if struct.base is not None:
            self._type(struct.base, scope)
            base = underlying(struct.base)
            if not isinstance(base, m.Struct):
                raise self.diag.error(
                    struct.base.pos, f"base of struct '{struct.name}' must be a struct"
                )
        self._members(struct.members, (*scope, struct.name), scope)

    def _members(
        self, members: list[m.Member], owner: tuple[str, ...], scope: tuple[str, ...]
    ) -> None:
        for member in members:
            check_annotations(member, self.diag)
            member.scope = owner
            self._type(member.type, scope)
            member.dims = [self._positive(e, scope, "array size") for e in member.dim_exprs]
            self._annotation_values(member, scope, member.type if not member.dims else None)

    def _union(self, union: m.Union_, scope: tuple[str, ...]) -> None:
        self._register(union, scope)
        if union.forward:
            return
        self._type(union.switch, scope)
        switch = underlying(union.switch)
        if not (
            isinstance(switch, m.Enum)
            or (isinstance(switch, m.BasicType) and switch.kind not in m.FLOAT_KINDS)
        ):
            assert union.switch is not None
            raise self.diag.error(
                union.switch.pos,
                "union discriminator must be an integer, char, boolean or enum type",
            )
        self._members([case.member for case in union.cases], (*scope, union.name), scope)
        for case in union.cases:
            case.labels = []
            for expr in case.label_exprs:
                if expr is None:
                    case.is_default = True
                    continue
                value = self._evaluate(expr, scope)
                case.labels.append(
                    self._eval.convert(
                        value, union.switch, expr.pos, f"case label of '{union.name}'"
                    )
                )

    def _enum(self, enum: m.Enum, scope: tuple[str, ...]) -> None:
        self._register(enum, scope)
        seen: dict[str, m.Enumerator] = {}
        for enumerator in enum.enumerators:
            if enumerator.name in seen:
                raise self.diag.error(
                    enumerator.pos,
                    f"duplicate enumerator '{enumerator.name}' in enum '{enum.name}'",
                )
            seen[enumerator.name] = enumerator
        next_value = 0
        for enumerator in enum.enumerators:
            check_annotations(enumerator, self.diag)
            enumerator.enum = enum
            self._annotation_values(enumerator, scope)
            explicit = enumerator.annotation("value")
            if explicit is not None:
                next_value = explicit.values.get("value")
                if isinstance(next_value, bool) or not isinstance(next_value, int):
                    raise self.diag.error(
                        enumerator.pos, "@value of an enumerator must be an integer"
                    )
            enumerator.value = next_value
            next_value += 1
            # IDL puts enumerators in the enclosing scope; o2ca2 also accepts Enum::NAME.
            self._register(enumerator, scope)
            self.symbols.setdefault(f"{enum.scoped_name}::{enumerator.name}", enumerator)

    def _interface(self, interface: m.Interface, scope: tuple[str, ...]) -> None:
        self._register(interface, scope)
        if interface.forward:
            return
        for base in interface.bases:
            self._resolve(base, scope, kinds=(m.Interface,), what="interface")
        inner = (*scope, interface.name)
        for item in interface.body:
            check_annotations(item, self.diag)
            if isinstance(item, m.Operation):
                item.scope, item.source = inner, interface.source
                self._type(item.result, inner)
                for parameter in item.parameters:
                    check_annotations(parameter, self.diag)
                    parameter.scope = (*inner, item.name)
                    self._type(parameter.type, inner)
                    self._annotation_values(parameter, inner)
                for raised in item.raises:
                    self._resolve(raised, inner, kinds=(m.ExceptionDef,), what="exception")
                self._annotation_values(item, inner)
            elif isinstance(item, m.Attribute):
                item.scope, item.source = inner, interface.source
                self._type(item.type, inner)
                self._annotation_values(item, inner)
            else:
                self._definition(item, inner)

    # -- types and names ---------------------------------------------------------------------
    def _type(self, type_: m.TypeNode | None, scope: tuple[str, ...]) -> None:
        if isinstance(type_, m.StringType) and type_.bound_expr is not None:
            type_.bound = self._positive(type_.bound_expr, scope, "string bound")
        elif isinstance(type_, m.SequenceType):
            self._type(type_.element, scope)
            if type_.bound_expr is not None:
                type_.bound = self._positive(type_.bound_expr, scope, "sequence bound")
        elif isinstance(type_, m.NamedType):
            self._resolve(type_, scope, kinds=_TYPE_DECLS, what="type")

    def _positive(self, expr: m.Expr, scope: tuple[str, ...], what: str) -> int:
        self._scope = scope
        return self._eval.positive_integer(expr, what)

    def _resolve(
        self, named: m.NamedType, scope: tuple[str, ...], kinds: tuple[type, ...], what: str
    ) -> m.Decl:
        decl = self._find(named.name, named.absolute, scope)
        if decl is None:
            raise self._unknown(named.text, named.pos, what, kinds)
        if not isinstance(decl, kinds):
            kind = type(decl).__name__.rstrip("_").lower().replace("exceptiondef", "exception")
            article = "an" if kind[0] in "aeiou" else "a"
            raise self.diag.error(
                named.pos, f"'{named.text}' is {article} {kind}, not {_article(what)} {what}"
            )
        named.target = decl
        if getattr(decl, "forward", False):
            self._forwards.append(named)
        return decl

    def _find(self, name: tuple[str, ...], absolute: bool, scope: tuple[str, ...]) -> m.Decl | None:
        starts = [()] if absolute else [scope[:i] for i in range(len(scope), -1, -1)]
        for start in starts:
            decl = self.symbols.get("::".join((*start, *name)))
            if decl is not None and decl.source in self._visible:
                return decl
        return None

    def _unknown(self, text: str, pos: m.Position, what: str, kinds: tuple[type, ...]) -> Exception:
        hidden = [
            d for k, d in self.symbols.items() if k.endswith(text) and d.source not in self._visible
        ]
        if hidden:
            return self.diag.error(
                pos, f"unknown {what} '{text}' (it is declared in a file that is not included)"
            )
        candidates = [
            name
            for key, decl in self.symbols.items()
            if isinstance(decl, kinds) and decl.source in self._visible
            for name in (key, key.split("::")[-1])
        ]
        return self.diag.error(pos, f"unknown {what} '{text}'{did_you_mean(text, candidates)}")

    def _finish_forwards(self) -> None:
        for named in self._forwards:
            definition = getattr(named.target, "definition", None)
            if definition is not None and not getattr(definition, "forward", False):
                named.target = definition
                named.before_definition = True
        self._forwards = [n for n in self._forwards if getattr(n.target, "forward", False)]

    # -- values ------------------------------------------------------------------------------
    _scope: tuple[str, ...] = ()

    def _evaluate(self, expr: m.Expr, scope: tuple[str, ...]) -> Any:
        self._scope = scope
        return self._eval.evaluate(expr)

    def _lookup_value(self, expr: m.Expr) -> Any:
        name, absolute = expr.value
        decl = self._find(name, absolute, self._scope)
        text = ("::" if absolute else "") + "::".join(name)
        if decl is None:
            raise self._unknown(text, expr.pos, "constant", (m.Const, m.Enumerator))
        if isinstance(decl, m.Const):
            return decl.value
        if isinstance(decl, m.Enumerator):
            assert decl.enum is not None
            return m.EnumValue(decl.enum, decl)
        raise self.diag.error(expr.pos, f"'{text}' is not a constant")

    def _annotation_values(
        self, decl: m.Decl, scope: tuple[str, ...], value_type: m.TypeNode | None = None
    ) -> None:
        for annotation in decl.annotations:
            for key, expr in annotation.params.items():
                value = self._evaluate(expr, scope)
                if annotation.name == "default" and value_type is not None:
                    value = self._eval.convert(
                        value, value_type, expr.pos, f"@default of '{decl.name}'"
                    )
                annotation.values[key] = value


def _article(word: str) -> str:
    return "an" if word[0] in "aeiou" else "a"


def closure(idl: m.IdlFile) -> list[m.IdlFile]:
    """``idl`` and every file it includes, transitively (each once, includes first)."""
    seen: dict[int, m.IdlFile] = {}

    def visit(f: m.IdlFile) -> None:
        if id(f) in seen:
            return
        for included in f.included_files:
            visit(included)
        seen[id(f)] = f

    visit(idl)
    return list(seen.values())
