"""CLI: ``o2ca2 ls | info | call | watch | stats | naming-server | router | host``.

Every command joins the system given by ``--config`` (a SystemConfig JSON file or inline JSON),
else ``$O2CA2_CONFIG``, else a Zenoh client of ``--connect`` (default ``tcp/127.0.0.1:7447``).
Output is human-readable; ``--json`` prints JSON instead.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from typing import Any

from o2ca2.config import SystemConfig, ZenohConfig

__all__ = ["register"]


def _system_config(args: argparse.Namespace) -> SystemConfig:
    if getattr(args, "config", None):
        text = args.config
        if text.lstrip().startswith("{"):
            return SystemConfig.from_dict(json.loads(text), "--config")
        return SystemConfig.from_file(text)
    if os.environ.get("O2CA2_CONFIG"):
        return SystemConfig.from_env()
    zcfg = ZenohConfig(mode="client", connect=(args.connect,))
    return SystemConfig(transport="zenoh", zenoh=zcfg)


def _common(p: argparse.ArgumentParser, json_flag: bool = True) -> None:
    p.add_argument("--config", help="SystemConfig JSON file or inline JSON (else $O2CA2_CONFIG)")
    p.add_argument("--connect", default="tcp/127.0.0.1:7447", help="router endpoint (client)")
    p.add_argument("--timeout", type=float, default=2.0, help="per-call timeout [s]")
    if json_flag:
        p.add_argument("--json", action="store_true", help="print JSON")


def _open(args: argparse.Namespace) -> Any:
    from o2ca2.runtime.system import System

    return System(_system_config(args), configure_clock=False)


@contextlib.contextmanager
def _stop_event() -> Iterator[threading.Event]:
    """An event set by SIGTERM/SIGINT while the block runs (previous handlers restored)."""
    stop = threading.Event()
    previous = {
        sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGTERM, signal.SIGINT)
    }
    try:
        yield stop
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _table(rows: list[list[str]], header: list[str]) -> str:
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    lines = [
        "  ".join(str(c).ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
        for r in [header, *rows]
    ]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


# ------------------------------------------------------------------------------------ commands


def _cmd_ls(args: argparse.Namespace) -> int:
    from o2ca2.client.directory import list_objects

    with _open(args) as system:
        records = list_objects(system, args.pattern, args.timeout)
    if args.json:
        print(json.dumps(records, indent=2))
        return 0
    rows = [[r["name"], r["interface_name"], r["host"], str(r["pid"]), r["state"]] for r in records]
    print(_table(rows, ["NAME", "INTERFACE", "HOST", "PID", "STATE"]) if rows else "(no objects)")
    return 0


def _cmd_info(args: argparse.Namespace) -> int:
    with _open(args) as system:
        desc = system.meta(args.name, "describe", args.timeout)
        status = system.meta(args.name, "status", args.timeout)
    if args.json:
        print(json.dumps({"describe": desc, "status": status}, indent=2))
        return 0
    idl = desc.pop("idl_text", "")
    for key, value in {**desc, **status}.items():
        print(f"{key:>18}: {_fmt(value)}")
    if idl:
        print("\n" + idl)
    return 0


def _fmt(value: Any) -> str:
    if isinstance(value, dict) and "p99_s" in value:
        return (
            f"n={value['count']} mean={value['mean_s'] * 1e3:.3f} ms "
            f"p50={value['p50_s'] * 1e3:.3f} p99={value['p99_s'] * 1e3:.3f} "
            f"max={value['max_s'] * 1e3:.3f} ms"
        )
    return json.dumps(value) if isinstance(value, list | dict) else str(value)


def _cmd_call(args: argparse.Namespace) -> int:
    from o2ca2.client.directory import raw_call
    from o2ca2.errors import CallError

    try:
        arguments = json.loads(args.args) if args.args else {}
    except json.JSONDecodeError as exc:
        print(f"o2ca2 call: JSON-ARGS is not JSON: {exc}", file=sys.stderr)
        return 2
    with _open(args) as system:
        try:
            reply = raw_call(system, args.name, args.operation, arguments, args.timeout)
        except CallError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
    if args.json or not isinstance(reply, dict) or set(reply) != {"result"}:
        print(json.dumps(reply, indent=None if args.json else 2))
    else:
        print(json.dumps(reply["result"], indent=2))
    return 0


def _cmd_watch(args: argparse.Namespace) -> int:
    from o2ca2.client.directory import raw_watch

    seen = [0]
    stop = threading.Event()

    def show(key: str, value: Any) -> None:
        seen[0] += 1
        if args.json:
            print(json.dumps({"key": key, "value": value}), flush=True)
        else:
            print(
                f"{time.strftime('%H:%M:%S')} {key.rsplit('/', 1)[-1]}: {json.dumps(value)}",
                flush=True,
            )
        if args.count and seen[0] >= args.count:
            stop.set()

    with _stop_event() as signalled, _open(args) as system:
        handle = raw_watch(system, args.name, args.topic, show)
        while not (stop.wait(0.1) or signalled.is_set()):
            pass
        handle.undeclare()
    return 0


def _cmd_stats(args: argparse.Namespace) -> int:
    from o2ca2.client.directory import list_objects
    from o2ca2.errors import CallError

    rows, data = [], []
    with _open(args) as system:
        for record in list_objects(system, args.pattern, args.timeout):
            try:
                s = system.meta(record["name"], "status", args.timeout)
            except CallError as exc:
                print(f"{record['name']}: {exc}", file=sys.stderr)
                continue
            data.append(s)
            ms = lambda summary: f"{summary['p99_s'] * 1e3:.2f}"  # noqa: E731
            rows.append(
                [
                    s["name"],
                    s["state"] + ("" if s["enabled"] else " (disabled)"),
                    "-" if s["period_s"] is None else f"{s['period_s']:g}",
                    str(s["steps"]),
                    str(s["overruns"]),
                    ms(s["lateness"]),
                    ms(s["execution"]),
                    str(s["requests"]),
                    str(s["request_errors"]),
                    ms(s["request_latency"]),
                ]
            )
    if args.json:
        print(json.dumps(data, indent=2))
    else:
        print(
            _table(
                rows,
                [
                    "NAME",
                    "STATE",
                    "PERIOD_S",
                    "STEPS",
                    "OVERRUNS",
                    "LATE_P99_MS",
                    "EXEC_P99_MS",
                    "REQUESTS",
                    "ERRORS",
                    "REQ_P99_MS",
                ],
            )
        )
    return 0


def _cmd_naming(args: argparse.Namespace) -> int:
    from naming_server import serve_naming
    from o2ca2.runtime.system import System

    config = _system_config(args)
    if args.listen:
        config = config.model_copy(
            update={
                "zenoh": ZenohConfig(
                    mode="router", listen=tuple(args.listen), connect=tuple(args.peer)
                )
            }
        )
    with _stop_event() as stop, System(config) as system:
        handle = serve_naming(system, args.name)
        print(f"o2ca2 name server {handle.name} ready", flush=True)
        while not stop.wait(0.2) and not handle.stopped:
            pass
    return 0


def _cmd_router(args: argparse.Namespace) -> int:
    from o2ca2.transport.router import router_config, run_router

    lease = {"lease_ms": args.lease_ms} if args.lease_ms else {}
    return run_router(router_config(args.listen or ["tcp/127.0.0.1:7447"], args.peer, **lease))


def _cmd_host(args: argparse.Namespace) -> int:
    from o2ca2.runtime.host import main

    return main(["--config", args.host_config, "--log-level", args.log_level])


def _cmd_stub_tests(args: argparse.Namespace) -> int:
    from o2ca2.testing.stubtests import write_stub_tests

    for path, fixtures in write_stub_tests(args.modules, args.out):
        print(f"wrote {path} (needs fixture(s): {', '.join(fixtures)})")
    return 0


def _guarded(fn: Any) -> Any:
    """Print o2ca2 errors as one line (``error: ...``) and exit 1, instead of a traceback."""

    def run(args: argparse.Namespace) -> int:
        from o2ca2.errors import O2ca2Error

        try:
            return fn(args)
        except O2ca2Error as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1

    return run


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the runtime/client sub-commands to the ``o2ca2`` parser."""
    p = subparsers.add_parser("ls", help="list live objects")
    p.add_argument("pattern", nargs="?", default="*", help="glob on names")
    _common(p)
    p.set_defaults(func=_guarded(_cmd_ls))

    p = subparsers.add_parser("info", help="describe an object and show its status")
    p.add_argument("name")
    _common(p)
    p.set_defaults(func=_guarded(_cmd_info))

    p = subparsers.add_parser("call", help="call an operation with JSON arguments")
    p.add_argument("name")
    p.add_argument("operation", help='e.g. set_velocity, _get_reading, or "meta/status"')
    p.add_argument("args", nargs="?", default="", help="JSON object, e.g. '{\"rpm\": 100}'")
    _common(p)
    p.set_defaults(func=_guarded(_cmd_call))

    p = subparsers.add_parser("watch", help="print an attribute's or the notifications' samples")
    p.add_argument("name")
    p.add_argument(
        "topic",
        nargs="?",
        default="notifications",
        help="attribute name, 'notifications' or 'notifications/<kind>'",
    )
    p.add_argument("--count", type=int, default=0, help="exit after N samples")
    _common(p)
    p.set_defaults(func=_guarded(_cmd_watch))

    p = subparsers.add_parser("stats", help="periods, overruns, lateness and latency per object")
    p.add_argument("pattern", nargs="?", default="*")
    _common(p)
    p.set_defaults(func=_guarded(_cmd_stats))

    p = subparsers.add_parser("naming-server", help="run a name server")
    p.add_argument("--name", default=None, help="object name (default naming, else a replica)")
    p.add_argument(
        "--listen",
        action="append",
        default=[],
        help="also be the Zenoh router, listening here (repeatable)",
    )
    p.add_argument("--peer", action="append", default=[], help="other routers to connect to")
    _common(p, json_flag=False)
    p.set_defaults(func=_guarded(_cmd_naming))

    p = subparsers.add_parser("router", help="run a Zenoh router (Python, router mode)")
    p.add_argument("--listen", action="append", default=[], help="endpoint (repeatable)")
    p.add_argument("--peer", action="append", default=[], help="other routers to connect to")
    p.add_argument("--lease-ms", type=int, default=0, help="link lease [ms] (default zenoh's)")
    p.set_defaults(func=_guarded(_cmd_router))

    p = subparsers.add_parser("stub-tests", help="write pytest modules testing generated stubs")
    p.add_argument("modules", nargs="+", help="generated modules (idl.actuators.thruster) or .idl")
    p.add_argument("--out", required=True, help="folder for the test modules")
    p.set_defaults(func=_guarded(_cmd_stub_tests))

    p = subparsers.add_parser("host", help="serve objects from a host config (launcher)")
    p.add_argument("--config", dest="host_config", required=True, help="JSON file or inline")
    p.set_defaults(func=_guarded(_cmd_host))
