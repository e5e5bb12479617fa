"""Test helpers for o2ca2 objects: in-memory and loopback-Zenoh harnesses, ``check_object``.

    from o2ca2.testing import memory_system, check_object
    with memory_system() as h:                       # in-memory, through the real codec
        stub = h.serve_and_connect(MyObject(), "obj", MyStub)

Pytest fixtures (import them into a ``conftest.py``): ``o2ca2_memory`` (a
:class:`MemoryHarness`) and ``o2ca2_zenoh`` (a :class:`ZenohHarness`: a router and a name server on
127.0.0.1, multicast off; every session and process closed at the end).
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from o2ca2.testing.check import check_object
from o2ca2.testing.harness import (
    MemoryHarness,
    ZenohHarness,
    free_port,
    memory_system,
    zenoh_system,
)

__all__ = [
    "MemoryHarness",
    "ZenohHarness",
    "check_object",
    "free_port",
    "memory_system",
    "o2ca2_memory",
    "o2ca2_zenoh",
    "zenoh_system",
]


@pytest.fixture
def o2ca2_memory() -> Iterator[MemoryHarness]:
    """An in-memory system harness (fresh bus); everything is stopped afterwards."""
    with memory_system() as harness:
        yield harness


@pytest.fixture
def o2ca2_zenoh() -> Iterator[ZenohHarness]:
    """A loopback Zenoh system with a router and a name server; closed afterwards."""
    with zenoh_system() as harness:
        yield harness
