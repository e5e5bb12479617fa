"""An object class's constructor parameters: their pydantic model, and the validated values.

The parameter model of a class is its ``Parameters`` attribute when it is a pydantic model, else a
model made from the signature of its ``__init__`` (annotations and defaults). ``o2ca2 deploy``
checks a deployment's parameters against it; the host constructs each object from the values it
validated, so a parameter arrives as its annotation says: a mapping written for a dataclass or
pydantic parameter arrives as that class, a list written for a tuple as a tuple, ``3`` written for
a float as ``3.0``.
"""

from __future__ import annotations

import inspect
import typing
from collections.abc import Iterable, Mapping
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError, create_model

from o2ca2.errors import ConfigError

__all__ = ["given_model", "parameter_model", "validated_parameters"]


def parameter_model(cls: type) -> type[BaseModel]:
    """The pydantic model of ``cls``'s constructor parameters."""
    declared = getattr(cls, "Parameters", None)
    if isinstance(declared, type) and issubclass(declared, BaseModel):
        return declared
    try:
        hints = typing.get_type_hints(cls.__init__, include_extras=True)
    except Exception:  # an annotation that does not resolve here: check names and presence only
        hints = {}
    fields: dict[str, Any] = {}
    extra = "forbid"
    for name, param in inspect.signature(cls.__init__).parameters.items():
        if name == "self" or param.kind is param.VAR_POSITIONAL:
            continue
        if param.kind is param.VAR_KEYWORD:
            extra = "allow"
            continue
        annotation = hints.get(name, Any)
        default = ... if param.default is inspect.Parameter.empty else param.default
        fields[name] = (annotation, default)
    config = ConfigDict(extra=extra, arbitrary_types_allowed=True)  # type: ignore[typeddict-item]
    try:
        return create_model(f"{cls.__name__}Parameters", __config__=config, **fields)
    except Exception:  # a type pydantic cannot build a schema for
        loose = {k: (Any, d) for k, (_, d) in fields.items()}
        return create_model(f"{cls.__name__}Parameters", __config__=config, **loose)


def given_model(model: type[BaseModel], names: Iterable[str]) -> type[BaseModel]:
    """``model``'s fields ``names`` (the parameters given) under its config with extra fields
    forbidden: an unknown field of a nested dataclass is refused even when the class takes
    ``**kwargs`` (whose model allows extra names)."""
    fields = model.model_fields
    return create_model(
        f"{model.__name__}Given",
        __config__=ConfigDict(**{**model.model_config, "extra": "forbid"}),  # type: ignore[typeddict-item]
        **{name: (fields[name].annotation, fields[name]) for name in names},
    )


def validated_parameters(cls: type, values: Mapping[str, Any], where: str) -> dict[str, Any]:
    """``values`` (the parameters given, no defaults added) as ``cls``'s parameter model validates
    them; a name the model does not declare passes unchanged (``**kwargs`` or a connected stub).
    ConfigError naming ``where`` and every parameter whose value does not validate."""
    if not isinstance(cls, type):  # a factory function: nothing declares its parameters' types
        return dict(values)
    model = parameter_model(cls)
    declared = [name for name in values if name in model.model_fields]
    given = given_model(model, declared)
    try:
        checked = given.model_validate({name: values[name] for name in declared})
    except ValidationError as exc:
        problems = [
            f"parameter {'.'.join(str(p) for p in e['loc'])}: {e['msg'][:1].lower()}"
            f"{e['msg'][1:]}, got {e.get('input')!r}"
            for e in exc.errors()
        ]
        raise ConfigError(f"{where}: " + "; ".join(problems)) from None
    return {name: getattr(checked, name) if name in declared else v for name, v in values.items()}
