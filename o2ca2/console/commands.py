"""CLI: ``o2ca2 console | enable | disable | teleop | estop``.

Exit codes (for scripts): 0 done; 1 a call failed (the object refused or did not answer); 2 bad
usage or configuration; 3 the object (or any thruster, or a high-level controller) was not found.
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from o2ca2.console.connection import add_connection_arguments, config_from_args

__all__ = ["EXIT_FAILED", "EXIT_NOT_FOUND", "EXIT_OK", "EXIT_USAGE", "register"]

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_NOT_FOUND = 0, 1, 2, 3


def _system(args: argparse.Namespace) -> Any:
    from o2ca2.runtime.system import System

    return System(config_from_args(args), configure_clock=False)


def _backend(system: Any, args: argparse.Namespace) -> Any:
    from o2ca2.console.backend import Backend

    timeout = getattr(args, "timeout", 1.0)
    return Backend(system, status_timeout_s=min(timeout, 1.0), call_timeout_s=timeout)


def _open_or_fail(args: argparse.Namespace, command: str) -> Any | None:
    try:
        return _system(args)
    except Exception as exc:  # a bad configuration, or the router is not reachable
        print(f"o2ca2 {command}: cannot join the system: {exc}", file=sys.stderr)
    return None


# ------------------------------------------------------------------------------------ console


def _cmd_console(args: argparse.Namespace) -> int:
    from o2ca2.console.app import ConsoleApp
    from o2ca2.console.backend import Backend

    system = _open_or_fail(args, "console")
    if system is None:
        return EXIT_USAGE
    with system:
        backend = Backend(system, poll_s=args.poll)
        ConsoleApp(backend, tank_radius_m=args.tank_radius).run()
    return EXIT_OK


# ------------------------------------------------------------------------------------ enable


def _switch(args: argparse.Namespace, enable: bool) -> int:
    from o2ca2 import errors
    from o2ca2.console import control

    command = "enable" if enable else "disable"
    system = _open_or_fail(args, command)
    if system is None:
        return EXIT_USAGE
    with system:
        backend = _backend(system, args)
        try:
            system.meta(args.name, "describe", args.timeout)
        except errors.CallError as exc:
            print(f"o2ca2 {command}: {exc}", file=sys.stderr)
            return EXIT_NOT_FOUND
        if args.behaviour:
            result = control.set_behaviour(backend, args.name, args.behaviour, enable)
        else:
            result = control.switch(backend, args.name, enable, args.timeout)
    print(result, file=sys.stdout if result.ok else sys.stderr)
    return EXIT_OK if result.ok else EXIT_FAILED


def _cmd_enable(args: argparse.Namespace) -> int:
    return _switch(args, True)


def _cmd_disable(args: argparse.Namespace) -> int:
    return _switch(args, False)


# ------------------------------------------------------------------------------------ estop


def _cmd_estop(args: argparse.Namespace) -> int:
    from o2ca2.console import control

    system = _open_or_fail(args, "estop")
    if system is None:
        return EXIT_USAGE
    with system:
        backend = _backend(system, args)
        backend.refresh_once()
        results = control.estop(backend, args.timeout)
    for result in results:
        print(result, file=sys.stdout if result.ok else sys.stderr)
    if not results:
        print("o2ca2 estop: no thruster found", file=sys.stderr)
        return EXIT_NOT_FOUND
    return EXIT_OK if all(r.ok for r in results) else EXIT_FAILED


# ------------------------------------------------------------------------------------ teleop


def _cmd_teleop(args: argparse.Namespace) -> int:
    from o2ca2.console.teleop import TeleopSender, TeleopState, TeleopTarget, find_target

    system = _open_or_fail(args, "teleop")
    if system is None:
        return EXIT_USAGE
    with system:
        backend = _backend(system, args)
        backend.refresh_once()
        target = find_target(backend)
        if args.name:
            row = backend.row(args.name)
            period = ((row.status or {}).get("period_s") if row else None) or 0.3
            target = TeleopTarget(args.name, float(period)) if row else None
        if target is None:
            print("o2ca2 teleop: no high-level controller with teleoperation", file=sys.stderr)
            return EXIT_NOT_FOUND
        if args.duration is not None:
            return _scripted_teleop(backend, target, args)
        from o2ca2.console.teleop_app import TeleopApp

        state = TeleopState(step=args.step)
        sender = TeleopSender(backend, state, lambda: target)
        TeleopApp(backend, state, sender).run()
    return EXIT_OK


def _scripted_teleop(backend: Any, target: Any, args: argparse.Namespace) -> int:
    """Send one command every controller period for ``--duration`` seconds, then stop sending."""
    from o2ca2 import errors
    from o2ca2.console.roles import teleop_call

    row = backend.row(target.name)
    call = teleop_call(row.operations, row.idl_text, args.surge, args.yaw) if row else None
    if call is None:
        print(f"o2ca2 teleop: {target.name} has no teleoperation operation", file=sys.stderr)
        return EXIT_NOT_FOUND
    deadline = time.monotonic() + args.duration
    sent = failed = 0
    while time.monotonic() < deadline:
        started = time.monotonic()
        try:
            backend.call_sync(target.name, call, max(0.1, target.period_s))
            sent += 1
        except errors.CallError as exc:
            failed += 1
            print(f"o2ca2 teleop: {exc}", file=sys.stderr)
        time.sleep(max(0.0, target.period_s - (time.monotonic() - started)))
    print(f"{target.name}: {call} sent {sent} times every {target.period_s:g} s ({failed} failed)")
    return EXIT_OK if sent and not failed else EXIT_FAILED


# ------------------------------------------------------------------------------------ parser


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the supervision console's sub-commands to the ``o2ca2`` parser."""
    p = subparsers.add_parser("console", help="supervision console (objects, control, teleop)")
    add_connection_arguments(p, deployment=True)
    p.add_argument("--poll", type=float, default=1.0, help="status refresh period [s]")
    p.add_argument("--tank-radius", type=float, default=2.25, help="tank radius [m] (top view)")
    p.set_defaults(func=_cmd_console)

    for name, func, verb in (
        ("enable", _cmd_enable, "Enable"),
        ("disable", _cmd_disable, "Disable"),
    ):
        p = subparsers.add_parser(name, help=f"{verb.lower()} an object or a behaviour")
        p.add_argument("name", help="object name, e.g. thruster_x1 or high_level")
        p.add_argument("--behaviour", help="a behaviour of the high-level controller NAME")
        p.add_argument("--timeout", type=float, default=1.0, help="per-call timeout [s]")
        add_connection_arguments(p)
        p.set_defaults(func=func)

    p = subparsers.add_parser("estop", help="emergency stop: disable every thruster")
    p.add_argument("--timeout", type=float, default=0.5, help="per-call timeout [s]")
    add_connection_arguments(p)
    p.set_defaults(func=_cmd_estop)

    p = subparsers.add_parser("teleop", help="keyboard teleoperation (or scripted with --duration)")
    p.add_argument("--name", help="high-level controller (default: the first one found)")
    p.add_argument("--step", type=float, default=0.1, help="level change per key press")
    p.add_argument("--surge", type=float, default=0.0, help="scripted surge in [-1, 1]")
    p.add_argument("--yaw", type=float, default=0.0, help="scripted yaw in [-1, 1]")
    p.add_argument(
        "--duration", type=float, default=None, help="send --surge/--yaw for this long [s], exit"
    )
    p.add_argument("--timeout", type=float, default=1.0, help="per-call timeout [s]")
    add_connection_arguments(p)
    p.set_defaults(func=_cmd_teleop)
