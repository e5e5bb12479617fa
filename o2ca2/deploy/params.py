"""Check each object's ``class`` and ``parameters`` against the object's own parameter model.

The parameter model is :func:`o2ca2.runtime.parameters.parameter_model`'s. Errors read like the
schema's: ``uris.yaml: hosts.onboard.objects[1].parameters.max_rpm: input should be a valid number,
got 'fast'``.
"""

from __future__ import annotations

import importlib

from pydantic import ValidationError

from o2ca2.deploy.loader import LoadedDeployment
from o2ca2.errors import ConfigError
from o2ca2.runtime.parameters import given_model, parameter_model

__all__ = ["check_parameters", "import_class", "parameter_model"]


def import_class(path: str) -> type:
    """The class named by ``package.module:ClassName`` (ImportError/AttributeError if absent)."""
    module_name, _, class_name = path.partition(":")
    module = importlib.import_module(module_name)
    return getattr(module, class_name)  # type: ignore[no-any-return]


def check_parameters(loaded: LoadedDeployment, hosts: list[str] | None = None) -> list[str]:
    """Problems with the classes and parameters of the objects on ``hosts`` (all by default)."""
    problems: list[str] = []
    for host, host_spec in loaded.spec.hosts.items():
        if hosts is not None and host not in hosts:
            continue
        for i, obj in enumerate(host_spec.objects):
            where = f"{loaded.label}: hosts.{host}.objects[{i}]"
            try:
                cls = import_class(obj.class_)
            except (ImportError, AttributeError) as exc:
                problems.append(f"{where}.class: cannot import {obj.class_!r}: {exc}")
                continue
            try:
                model = parameter_model(cls)
            except (TypeError, ValueError) as exc:
                problems.append(f"{where}.class: cannot read the parameters of {obj.class_}: {exc}")
                continue
            connected = {
                k for k, v in obj.parameters.items() if isinstance(v, dict) and "$connect" in v
            }
            values = {k: v for k, v in obj.parameters.items() if k not in connected}
            if model.model_config.get("extra") == "allow":
                # **kwargs takes the names the model does not declare; the declared ones are
                # validated as the host does, with unknown fields inside them refused
                values = {k: v for k, v in values.items() if k in model.model_fields}
                model = given_model(model, model.model_fields)
            try:
                model.model_validate(values)
            except ValidationError as exc:
                errors = exc.errors()
            else:
                errors = []
            for error in errors:
                if error["type"] == "missing" and error["loc"][0] in connected:
                    continue
                field = ".".join(str(p) for p in error["loc"])
                got = "" if error["type"] == "missing" else f", got {error.get('input')!r}"
                message = (
                    "unknown parameter"
                    if error["type"] in _UNKNOWN
                    else (str(error["msg"])[0].lower() + str(error["msg"])[1:])
                )
                problems.append(f"{where}.parameters.{field}: {message}{got}")
    return problems


_UNKNOWN = ("extra_forbidden", "unexpected_keyword_argument")  # a pydantic model's, a dataclass's


def require_valid_parameters(loaded: LoadedDeployment, hosts: list[str] | None = None) -> None:
    """Raise ConfigError listing every class or parameter problem."""
    problems = check_parameters(loaded, hosts)
    if problems:
        raise ConfigError("\n".join(problems))
