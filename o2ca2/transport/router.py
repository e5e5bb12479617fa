"""A Zenoh router in a Python process (no zenohd binary is installable with pip; notes §2.1)."""

from __future__ import annotations

import logging
import signal
import threading
from collections.abc import Sequence

from o2ca2.config import ZenohConfig

__all__ = ["router_config", "run_router"]

_log = logging.getLogger("o2ca2.router")


def router_config(
    listen: Sequence[str] = ("tcp/127.0.0.1:7447",), connect: Sequence[str] = (), **options: object
) -> ZenohConfig:
    """A router-mode :class:`ZenohConfig` (multicast off; ``options`` are ZenohConfig fields)."""
    return ZenohConfig(mode="router", listen=tuple(listen), connect=tuple(connect), **options)


def run_router(config: ZenohConfig, stop: threading.Event | None = None) -> int:
    """Open a router session and keep it open until ``stop`` is set, SIGTERM or SIGINT."""
    import zenoh

    stop = stop or threading.Event()
    if threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGTERM, signal.SIGINT):
            signal.signal(sig, lambda *_: stop.set())
    with zenoh.open(config.to_zenoh()) as session:
        print(f"o2ca2 router {session.zid()} listening on {', '.join(config.listen)}", flush=True)
        while not stop.wait(0.2):
            pass
    return 0
