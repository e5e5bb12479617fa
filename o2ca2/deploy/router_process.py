"""A host's Zenoh router as a process: ``python -m o2ca2.deploy.router_process CONFIG.json5``.

It opens a router-mode Zenoh session from the generated configuration (TLS, usrpwd and ACL
included), prints one ``router <name> up: <endpoints>`` line, and keeps it open until SIGTERM or
SIGINT, then closes the session and exits 0. No secret is ever printed. Every message between two
processes passes through a router, so where real-time scheduling is permitted its threads run at
the nice the object processes give their plain threads
(:func:`o2ca2.runtime.priority.favour_this_process`).
"""

from __future__ import annotations

import json
import signal
import sys
import threading
from pathlib import Path

__all__ = ["main"]


def main(argv: list[str] | None = None) -> int:
    """Run the router described by the config file ``argv[0]`` until told to stop."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m o2ca2.deploy.router_process CONFIG.json5", file=sys.stderr)
        return 2
    import zenoh

    from o2ca2.runtime.priority import favour_this_process

    favour_this_process()  # before the session starts its threads: they inherit it
    path = Path(args[0])
    data = json.loads(path.read_text())
    name = data.get("metadata", {}).get("name", "router")
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    signal.signal(signal.SIGINT, lambda *_: stop.set())
    try:
        session = zenoh.open(zenoh.Config.from_file(str(path)))
    except zenoh.ZError as exc:
        print(f"router {name}: cannot start: {exc}", file=sys.stderr, flush=True)
        return 1
    try:
        listen = ", ".join(data.get("listen", {}).get("endpoints", []))
        connect = ", ".join(data.get("connect", {}).get("endpoints", [])) or "none"
        acl = "on" if data.get("access_control", {}).get("enabled") else "off"
        print(
            f"router {name} up: listen {listen}; connect {connect}; acl {acl}; zid {session.zid()}",
            flush=True,
        )
        while not stop.wait(0.2):
            pass
    finally:
        session.close()
    print(f"router {name} stopped", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
