"""Test helpers for o2ca2 objects: in-memory and loopback-Zenoh harnesses, ``check_object``.

    from o2ca2.testing import memory_system, check_object
    with memory_system() as h:                       # in-memory, through the real codec
        stub = h.serve_and_connect(MyObject(), "obj", MyStub)

Pytest fixtures (import them into a ``conftest.py``): ``o2ca2_memory`` (a
:class:`MemoryHarness`) and ``o2ca2_zenoh`` (a :class:`ZenohHarness`: a router and a name server on
127.0.0.1, multicast off; every session and process closed at the end). For a test that runs
``o2ca2 launch``: ``launched_pids(log_text)`` and ``still_running(pids)`` (none, once it stopped).
"""

from __future__ import annotations

from typing import Any

from o2ca2.testing.check import check_object
from o2ca2.testing.harness import (
    MemoryHarness,
    ZenohHarness,
    free_port,
    free_ports,
    memory_system,
    zenoh_system,
)
from o2ca2.testing.processes import is_running, launched_pids, still_running

__all__ = [
    "MemoryHarness",
    "ZenohHarness",
    "check_object",
    "free_port",
    "free_ports",
    "is_running",
    "launched_pids",
    "memory_system",
    "o2ca2_memory",
    "o2ca2_zenoh",
    "still_running",
    "zenoh_system",
]


def __getattr__(name: str) -> Any:
    # the pytest fixtures are loaded on first use, so that importing o2ca2.testing (e.g. the demo
    # object in a host process) does not import pytest
    if name in ("o2ca2_memory", "o2ca2_zenoh"):
        from o2ca2.testing import fixtures

        return getattr(fixtures, name)
    raise AttributeError(f"module 'o2ca2.testing' has no attribute {name!r}")
