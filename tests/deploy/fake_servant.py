"""A plain-Zenoh stand-in for an object (used by the security tests).

    python fake_servant.py CLIENT_CONFIG.json5 OBJECT_NAME

It joins with the given client configuration, answers ``ok`` on the object's operation and
meta-service keys (docs/protocol.md key scheme), declares the object's liveliness token, prints
``ready`` and runs until SIGTERM.
"""

from __future__ import annotations

import signal
import sys
import threading

import zenoh


def main() -> int:
    config, name = sys.argv[1], sys.argv[2]
    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    with zenoh.open(zenoh.Config.from_file(config)) as session:

        def answer(query: zenoh.Query) -> None:
            query.reply(query.key_expr, b"ok")

        queryables = [
            session.declare_queryable(f"o2ca2/obj/{name}/call/*", answer),
            session.declare_queryable(f"o2ca2/obj/{name}/meta/*", answer),
        ]
        token = session.liveliness().declare_token(f"o2ca2/alive/{name}")
        print("ready", flush=True)
        stop.wait()
        token.undeclare()
        for queryable in queryables:
            queryable.undeclare()
    return 0


if __name__ == "__main__":
    sys.exit(main())
