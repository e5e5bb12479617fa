"""Load and check a deployment file; each error names the file, the field path and the expectation.

>>> load_deployment("deployments/uris.yaml")            # doctest: +SKIP
ConfigError: uris.yaml: hosts.vision.objects[2].period: must be > 0, got -0.1
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_args, get_origin

import yaml
from pydantic import BaseModel, ValidationError

from o2ca2.deploy.schema import Deployment
from o2ca2.errors import ConfigError

__all__ = ["LoadedDeployment", "format_location", "load_deployment", "parse_deployment"]


@dataclass(frozen=True)
class LoadedDeployment:
    """A validated deployment and where it came from (relative paths resolve against ``root``)."""

    spec: Deployment
    path: Path

    @property
    def root(self) -> Path:
        """The directory of the deployment file."""
        return self.path.parent

    @property
    def label(self) -> str:
        """The file name used in messages."""
        return self.path.name

    def certs_dir(self) -> Path:
        """Where the certificates, keys and password dictionary of this deployment live."""
        return (self.root / self.spec.security.certs_dir).resolve()


def format_location(loc: Sequence[str | int]) -> str:
    """``("hosts", "vision", "objects", 2, "period")`` → ``hosts.vision.objects[2].period``."""
    text = ""
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text or "<top>"


def _num(value: Any) -> str:
    """``0.0`` → ``0``, ``0.5`` → ``0.5``: bounds as a person would write them."""
    return f"{value:g}" if isinstance(value, float) else str(value)


_EXPECTATIONS = {
    "greater_than": lambda c: f"must be > {_num(c['gt'])}",
    "greater_than_equal": lambda c: f"must be >= {_num(c['ge'])}",
    "less_than": lambda c: f"must be < {_num(c['lt'])}",
    "less_than_equal": lambda c: f"must be <= {_num(c['le'])}",
    "missing": lambda c: "is required",
    "string_pattern_mismatch": lambda c: f"must match {c['pattern']}",
    "too_short": lambda c: f"must have at least {c['min_length']} item(s)",
    "literal_error": lambda c: f"must be one of {c['expected']}",
}


def _describe(error: dict[str, Any], known_fields: Iterable[str]) -> str:
    kind = error["type"]
    if kind == "extra_forbidden":
        field = str(error["loc"][-1])
        close = difflib.get_close_matches(field, list(known_fields), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        return f"unknown field{hint}"
    if kind == "value_error":
        return str(error["msg"]).removeprefix("Value error, ")
    make = _EXPECTATIONS.get(kind)
    text = make(error.get("ctx", {})) if make else str(error["msg"]).lower()
    if kind != "missing":
        text += f", got {error['input']!r}"
    return text


def _inner_model(annotation: Any) -> tuple[type[BaseModel] | None, bool]:
    """The pydantic model inside ``annotation`` and whether it sits in a dict (keyed by name)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation, False
    keyed = get_origin(annotation) is dict
    for arg in get_args(annotation):
        model, _ = _inner_model(arg)
        if model is not None:
            return model, keyed
    return None, False


def _known_fields(loc: Sequence[str | int]) -> list[str]:
    """Field names valid beside the last element of ``loc`` (for "did you mean")."""
    model: type[BaseModel] | None = Deployment
    skip_key = False
    for part in loc[:-1]:
        if isinstance(part, int) or model is None:
            continue
        if skip_key:
            skip_key = False
            continue
        field = model.model_fields.get(part) or next(
            (f for f in model.model_fields.values() if f.alias == part), None
        )
        if field is None:
            return []
        model, skip_key = _inner_model(field.annotation)
    if model is None:
        return []
    return [f.alias or name for name, f in model.model_fields.items()]


def parse_deployment(data: Any, label: str) -> Deployment:
    """Validate already-parsed YAML ``data``; ``label`` (the file name) prefixes every error."""
    if not isinstance(data, dict):
        raise ConfigError(f"{label}: the file must hold a mapping, got {type(data).__name__}")
    try:
        spec = Deployment.model_validate(data)
    except ValidationError as exc:
        lines = [
            f"{label}: {format_location(e['loc'])}: {_describe(e, _known_fields(e['loc']))}"
            for e in exc.errors()
        ]
        raise ConfigError("\n".join(lines)) from None
    _check_references(spec, label)
    return spec


def load_deployment(path: str | Path) -> LoadedDeployment:
    """Read, parse and check the deployment file at ``path``."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read the deployment file: {exc.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f":{mark.line + 1}:{mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"{path.name}{where}: invalid YAML: {problem}") from None
    return LoadedDeployment(parse_deployment(data, path.name), path.resolve())


def _check_references(spec: Deployment, label: str) -> None:
    """Cross-field checks: unique names, known hosts and dependencies, acyclic dependencies."""
    problems: list[str] = []
    seen: dict[str, str] = {}
    for host, host_spec in spec.hosts.items():
        for i, obj in enumerate(host_spec.objects):
            where = f"hosts.{host}.objects[{i}]"
            if obj.name in seen:
                problems.append(f"{where}.name: {obj.name!r} is already used on {seen[obj.name]}")
            seen.setdefault(obj.name, f"hosts.{host}")
            if obj.name in spec.hosts:
                problems.append(f"{where}.name: {obj.name!r} is also a host name")
    names = [obj.name for _, obj in spec.objects()]
    for host, host_spec in spec.hosts.items():
        for i, obj in enumerate(host_spec.objects):
            for j, dep in enumerate(obj.depends_on):
                if dep not in seen:
                    close = difflib.get_close_matches(dep, names, n=1)
                    hint = f" (did you mean {close[0]!r}?)" if close else ""
                    problems.append(
                        f"hosts.{host}.objects[{i}].depends_on[{j}]: unknown object {dep!r}{hint}"
                    )
                elif dep == obj.name:
                    problems.append(f"hosts.{host}.objects[{i}].depends_on[{j}]: depends on itself")
            for key, value in obj.parameters.items():
                if not (isinstance(value, dict) and "$connect" in value):
                    continue
                target = value["$connect"]
                where = f"hosts.{host}.objects[{i}].parameters.{key}"
                if target not in seen and target != "naming":
                    close = difflib.get_close_matches(str(target), names, n=1)
                    hint = f" (did you mean {close[0]!r}?)" if close else ""
                    problems.append(f"{where}.$connect: unknown object {target!r}{hint}")
                if not isinstance(value.get("stub"), str) or ":" not in value["stub"]:
                    problems.append(f"{where}.stub: must be 'package.module:StubClass'")
    for i, host in enumerate(spec.system.name_servers):
        if host not in spec.hosts:
            problems.append(
                f"system.name_servers[{i}]: unknown host {host!r},"
                f" expected one of {list(spec.hosts)}"
            )
    ports: dict[int, str] = {}
    for host, host_spec in spec.hosts.items():
        if host_spec.local_port is None:
            continue
        if host_spec.local_port in ports:
            problems.append(
                f"hosts.{host}.local_port: {host_spec.local_port} is already used by"
                f" {ports[host_spec.local_port]}"
            )
        ports[host_spec.local_port] = host
    if problems:
        raise ConfigError("\n".join(f"{label}: {p}" for p in problems))
    from o2ca2.deploy.plan import dependency_order

    try:
        dependency_order(spec)
    except ConfigError as exc:
        raise ConfigError(f"{label}: {exc}") from None
