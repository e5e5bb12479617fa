"""The per-process object host: ``python -m o2ca2.runtime.host --config FILE_OR_JSON``.

It imports each object's class (``module:Class``), constructs it with its parameters (validated by
the class's parameter model, :mod:`o2ca2.runtime.parameters`, so each arrives as its annotation
says), serves it on one system, and returns when every object has stopped (e.g. through the
``shutdown`` meta-service), or on SIGTERM / SIGINT, after stopping every object and closing the
Zenoh session. A host still stopping after ``STOP_REPORT_AFTER_S`` prints the Python stack of
every thread (``faulthandler``), so that a stop that hangs says where, before the launcher's
SIGKILL (its default grace is 5 s).
A parameter written ``{"$connect": "name", "stub": "module:Stub"}`` is replaced by a connected stub.
Once everything is served the host prints one line ``o2ca2-host ready: name1 name2`` on stdout.

Config (JSON)::

    {"system": {...SystemConfig...},
     "naming_server": false,            # also serve a name server in this process
     "objects": [{"name": "x1", "class": "pkg.mod:Class", "params": {}, "period_s": null,
                  "priority": null, "overrun": "skip", "enabled": true}]}
"""

from __future__ import annotations

import argparse
import faulthandler
import importlib
import json
import logging
import signal
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from o2ca2.config import SystemConfig
from o2ca2.errors import ConfigError
from o2ca2.runtime.parameters import validated_parameters
from o2ca2.runtime.system import System

__all__ = ["STOP_REPORT_AFTER_S", "HostConfig", "ObjectSpec", "load_class", "main", "run_objects"]

_log = logging.getLogger("o2ca2.host")

STOP_REPORT_AFTER_S = 3.0  # [s, wall] a stop that takes longer prints every thread's stack


class ObjectSpec(BaseModel):
    """One object to host."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)

    name: str
    class_path: str = Field(alias="class")  # "package.module:Class"
    params: dict[str, Any] = Field(default_factory=dict)
    period_s: float | None = None
    priority: int | None = None
    overrun: Literal["skip", "catch_up"] = "skip"
    enabled: bool = True


class HostConfig(BaseModel):
    """What one host process runs."""

    model_config = ConfigDict(extra="forbid")

    system: SystemConfig = SystemConfig()
    naming_server: bool = False
    objects: list[ObjectSpec] = Field(default_factory=list)


def load_class(path: str) -> Any:
    """Import ``module:Name`` (or ``module.Name``)."""
    module_name, sep, attr = path.partition(":")
    if not sep:
        module_name, _, attr = path.rpartition(".")
    try:
        return getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError, ValueError) as exc:
        raise ConfigError(f"cannot import {path!r}: {exc}") from None


def _resolve_params(system: System, spec: ObjectSpec, cls: type) -> dict[str, Any]:
    """The constructor arguments of ``spec``: validated values, and connected stubs."""
    connected = {k: v for k, v in spec.params.items() if isinstance(v, dict) and "$connect" in v}
    values = {k: v for k, v in spec.params.items() if k not in connected}
    out = validated_parameters(cls, values, f"object {spec.name!r} ({spec.class_path})")
    for key, value in connected.items():
        stub_cls = load_class(value["stub"])
        out[key] = system.connect(value["$connect"], stub_cls, value.get("timeout_s", 10.0))
    return out


def run_objects(
    specs: Sequence[ObjectSpec],
    system_config: SystemConfig,
    *,
    naming_server: bool = False,
    stop: threading.Event | None = None,
) -> int:
    """Serve ``specs`` until they all stop or ``stop`` is set (SIGTERM/SIGINT set it too)."""
    stop = stop or threading.Event()
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, lambda *_: stop.set())
    with System(system_config) as system:
        handles = []
        if naming_server:
            from naming_server import serve_naming

            handles.append(serve_naming(system))
        for spec in specs:
            cls = load_class(spec.class_path)
            obj = cls(**_resolve_params(system, spec, cls))
            handles.append(
                system.serve(
                    obj,
                    spec.name,
                    period_s=spec.period_s,
                    priority=spec.priority,
                    overrun=spec.overrun,
                    enabled=spec.enabled,
                    start_periodic=False,
                )
            )
        # Every object reachable before any periodic thread runs: declaring an object's
        # queryable held the interpreter lock for up to 65 ms (docs/performance.md, "Start-up").
        for handle in handles:
            handle.start_periodic()
        print("o2ca2-host ready:", " ".join(h.name for h in handles), flush=True)
        while not stop.wait(0.1):
            if handles and all(h.stopped for h in handles):
                break
        faulthandler.dump_traceback_later(STOP_REPORT_AFTER_S)
        try:
            ok = system.close()
        finally:
            faulthandler.cancel_dump_traceback_later()
    _log.info("host stopped (%s)", "clean" if ok else "some threads did not join")
    return 0 if ok else 1


def load_host_config(text_or_path: str) -> HostConfig:
    """A :class:`HostConfig` from inline JSON or a JSON file."""
    source = "--config"
    if not text_or_path.lstrip().startswith("{"):
        source = text_or_path
        try:
            text_or_path = Path(text_or_path).read_text()
        except OSError as exc:
            raise ConfigError(f"{source}: {exc}") from None
    try:
        return HostConfig.model_validate(json.loads(text_or_path))
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"{source}: {exc}") from None


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m o2ca2.runtime.host", description=__doc__)
    parser.add_argument("--config", required=True, help="JSON file or inline JSON")
    parser.add_argument("--log-level", default="WARNING")
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=args.log_level.upper(), format="%(asctime)s %(levelname)s %(name)s: %(message)s"
    )
    cfg = load_host_config(args.config)
    return run_objects(cfg.objects, cfg.system, naming_server=cfg.naming_server)


if __name__ == "__main__":
    sys.exit(main())
