"""How the console and its commands join a system: a deployment file, a config or an endpoint.

Order: ``--config`` (SystemConfig JSON file or inline JSON), else ``$O2CA2_CONFIG``, else the
deployment file's supervision host (a Zenoh client of that host's router, with the deployment's
security settings), else a Zenoh client of ``--connect`` (default ``tcp/127.0.0.1:7447``).
"""

from __future__ import annotations

import argparse
import json
import os
import time

from o2ca2.config import SystemConfig, ZenohConfig
from o2ca2.errors import ConfigError

__all__ = ["add_connection_arguments", "config_from_args", "config_from_deployment"]

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"


def add_connection_arguments(p: argparse.ArgumentParser, deployment: bool = False) -> None:
    """``[DEPLOYMENT] --connect --config --host --real-hosts`` on ``p``."""
    if deployment:
        p.add_argument("deployment", nargs="?", help="deployment file (e.g. deployments/uris.yaml)")
    else:
        p.add_argument("--deployment", help="deployment file (joins its supervision host)")
    p.add_argument("--connect", default=None, help=f"router endpoint (default {DEFAULT_ENDPOINT})")
    p.add_argument("--config", help="SystemConfig JSON file or inline JSON (else $O2CA2_CONFIG)")
    p.add_argument(
        "--host", default=None, help="the deployment host to join as (default: supervision)"
    )
    p.add_argument(
        "--base-port",
        type=int,
        default=None,
        help="as given to `o2ca2 launch --base-port` (local mode: routers on N + host index)",
    )
    p.add_argument(
        "--real-hosts",
        action="store_true",
        help="use the deployment's real host addresses (default: all hosts on this machine)",
    )


def config_from_deployment(
    path: str, host: str | None = None, real: bool = False, base_port: int | None = None
) -> SystemConfig:
    """A client config of ``host``'s router (default: ``supervision``, else the last host)."""
    from o2ca2.deploy.loader import load_deployment
    from o2ca2.deploy.plan import network_plan
    from o2ca2.deploy.runconfig import system_config

    loaded = load_deployment(path)
    hosts = list(loaded.spec.hosts)
    name = host or ("supervision" if "supervision" in hosts else hosts[-1])
    if name not in hosts:
        raise ConfigError(f"{loaded.label}: no host {name!r} (hosts: {', '.join(hosts)})")
    plan = network_plan(loaded.spec, "host" if real else "local", None if real else base_port)
    data = system_config(loaded, plan[name], time.time())
    return SystemConfig.from_dict(data, loaded.label)


def config_from_args(args: argparse.Namespace) -> SystemConfig:
    """The SystemConfig the command line asks for (see the module docstring)."""
    if getattr(args, "config", None):
        text = args.config
        if text.lstrip().startswith("{"):
            return SystemConfig.from_dict(json.loads(text), "--config")
        return SystemConfig.from_file(text)
    if os.environ.get("O2CA2_CONFIG") and not getattr(args, "connect", None):
        return SystemConfig.from_env()
    if getattr(args, "deployment", None) and not getattr(args, "connect", None):
        return config_from_deployment(
            args.deployment, args.host, args.real_hosts, getattr(args, "base_port", None)
        )
    endpoint = getattr(args, "connect", None) or DEFAULT_ENDPOINT
    return SystemConfig(transport="zenoh", zenoh=ZenohConfig(mode="client", connect=(endpoint,)))
