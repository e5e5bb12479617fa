"""CLI: ``o2ca2 launch``, ``o2ca2 doctor`` and ``o2ca2 deploy certs|config|plan``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from o2ca2.errors import ConfigError

__all__ = ["register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the deployment commands to the ``o2ca2`` parser."""
    launch = subparsers.add_parser("launch", help="start a deployment (all hosts, or one --host)")
    launch.add_argument("file", type=Path, help="deployment file (YAML)")
    launch.add_argument("--host", help="start only this host's router and objects")
    launch.add_argument("--only", nargs="+", metavar="OBJ", help="start only these objects (+deps)")
    launch.add_argument(
        "--log-level", dest="child_log_level", default="INFO", help="log level of the objects"
    )
    launch.add_argument("--log-dir", type=Path, help="per-object log files (default logs/<system>)")
    launch.add_argument("--headless", action="store_true", help="do not start interactive objects")
    launch.add_argument("--start-epoch", type=float, help="UNIX time [s] of the clock's zero")
    launch.add_argument("--no-name-server", action="store_true", help="start no name server")
    launch.add_argument("--base-port", type=int, help="local mode: routers on BASE_PORT + index")
    launch.add_argument("--no-check", action="store_true", help="skip the parameter check")
    launch.add_argument("--dry-run", action="store_true", help="print the plan, start nothing")
    launch.set_defaults(func=run_launch)

    doctor = subparsers.add_parser("doctor", help="check a running deployment and say what to fix")
    doctor.add_argument("file", type=Path)
    doctor.add_argument("--host", help="check from this host (real addresses)")
    doctor.add_argument("--base-port", type=int, help="as given to `o2ca2 launch` (local mode)")
    doctor.set_defaults(func=run_doctor)

    deploy = subparsers.add_parser("deploy", help="deployment files: certificates, configs, plan")
    sub = deploy.add_subparsers(dest="deploy_command", metavar="ACTION", required=True)
    certs = sub.add_parser("certs", help="create the CA, host certificates and passwords")
    certs.add_argument("file", type=Path)
    certs.add_argument("--force", action="store_true", help="replace existing files")
    certs.set_defaults(func=run_certs)
    config = sub.add_parser("config", help="print a host router's Zenoh config (secrets hidden)")
    config.add_argument("file", type=Path)
    config.add_argument("host")
    config.add_argument("--real", action="store_true", help="real addresses, not local ports")
    config.set_defaults(func=run_config)
    plan = sub.add_parser("plan", help="print processes, start order and endpoints")
    plan.add_argument("file", type=Path)
    plan.add_argument("--host")
    plan.set_defaults(func=run_plan)


def _load(path: Path):  # -> LoadedDeployment
    from o2ca2.deploy.loader import load_deployment

    return load_deployment(path)


def _fail(exc: Exception) -> int:
    print(f"error: {exc}", file=sys.stderr)
    return 2


def run_launch(args: argparse.Namespace) -> int:
    from o2ca2.deploy.launcher import Launcher, LaunchOptions, dump_plan
    from o2ca2.deploy.params import require_valid_parameters

    try:
        loaded = _load(args.file)
        options = LaunchOptions(
            host=args.host,
            only=args.only,
            log_level=args.child_log_level.upper(),
            log_dir=args.log_dir,
            headless=args.headless,
            start_epoch=args.start_epoch,
            name_server=not args.no_name_server,
            base_port=args.base_port,
        )
        launcher = Launcher(loaded, options)
        if args.dry_run:
            print(dump_plan(launcher))
            launcher.stop()
            return 0
        if not args.no_check:
            try:
                require_valid_parameters(loaded, launcher.hosts)
            except ConfigError:
                launcher.stop()
                raise
    except ConfigError as exc:
        return _fail(exc)
    return launcher.run()


def run_doctor(args: argparse.Namespace) -> int:
    from o2ca2.deploy.doctor import doctor

    try:
        loaded = _load(args.file)
    except ConfigError as exc:
        return _fail(exc)
    return doctor(loaded, args.host, base_port=args.base_port)


def run_certs(args: argparse.Namespace) -> int:
    from o2ca2.deploy.certs import make_certs
    from o2ca2.deploy.plan import network_plan

    try:
        loaded = _load(args.file)
    except ConfigError as exc:
        return _fail(exc)
    local = network_plan(loaded.spec, "local")
    real = network_plan(loaded.spec, "host")
    addresses = {h: [*local[h].addresses, *real[h].addresses] for h in loaded.spec.hosts}
    written = make_certs(loaded.certs_dir(), loaded.spec.system.name, addresses, force=args.force)
    for path in written:
        print(f"wrote {path}")
    print(f"{len(written)} file(s) written in {loaded.certs_dir()} (keys and passwords: mode 0600)")
    return 0


def run_config(args: argparse.Namespace) -> int:
    from o2ca2.deploy.plan import network_plan
    from o2ca2.deploy.zenoh_config import redact, router_config

    try:
        loaded = _load(args.file)
        if args.host not in loaded.spec.hosts:
            raise ConfigError(f"{loaded.label}: unknown host {args.host!r}")
        network = network_plan(loaded.spec, "host" if args.real else "local")[args.host]
        print(json.dumps(redact(router_config(loaded, network)), indent=2))
    except ConfigError as exc:
        return _fail(exc)
    return 0


def run_plan(args: argparse.Namespace) -> int:
    from o2ca2.deploy.launcher import Launcher, LaunchOptions, dump_plan

    try:
        launcher = Launcher(_load(args.file), LaunchOptions(host=args.host, stream=None))
    except ConfigError as exc:
        return _fail(exc)
    print(dump_plan(launcher))
    launcher.stop()
    return 0
