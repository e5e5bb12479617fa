"""A client of a running system, driven by JSON lines on stdin (the multi-host test's hands).

    python netdriver.py SYSTEM_CONFIG.json

Each input line is a command; each output line the JSON answer, with ``elapsed_s``:
``{"cmd": "list"}`` → ``{"names": [...]}``; ``{"cmd": "call", "name": N, "stub": "camera"|"viewer",
"op": OP, "args": {...}, "timeout": s}`` → ``{"result": ...}`` or ``{"error": type, "message": m}``;
``{"cmd": "meta", "name": N, "service": S}``. It prints ``driver ready`` first and ends at EOF.
"""

from __future__ import annotations

import json
import sys
import time
from typing import Any

from netobjects import CameraStub, ViewerStub

from naming_server import naming_stub
from o2ca2.config import SystemConfig
from o2ca2.runtime.system import System

STUBS = {"camera": CameraStub, "viewer": ViewerStub}
_connected: dict[str, Any] = {}  # stubs are kept, as a real client keeps them


def handle(system: System, command: dict[str, Any]) -> dict[str, Any]:
    if command["cmd"] == "list":
        return {"names": sorted(r.name for r in naming_stub(system).list("*", timeout=1.0))}
    if command["cmd"] == "call":
        stub = _connected.get(command["name"])
        if stub is None:
            stub = system.connect(
                command["name"], STUBS[command["stub"]], command.get("timeout", 1.0)
            )
            _connected[command["name"]] = stub
        method = getattr(stub, command["op"])
        return {"result": method(**command.get("args", {}), timeout=command.get("timeout", 1.0))}
    if command["cmd"] == "meta":
        return {"result": system.meta(command["name"], command["service"], 1.0)}
    raise ValueError(f"unknown command {command['cmd']!r}")


def main() -> int:
    config = SystemConfig.from_file(sys.argv[1])
    with System(config) as system:
        print("driver ready", flush=True)
        for line in sys.stdin:
            command = json.loads(line)
            start = time.monotonic()
            try:
                answer = handle(system, command)
            except Exception as exc:
                answer = {"error": type(exc).__name__, "message": str(exc)}
            answer["elapsed_s"] = time.monotonic() - start
            print(json.dumps(answer), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
