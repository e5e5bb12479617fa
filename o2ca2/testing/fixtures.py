"""Pytest fixtures of o2ca2 (re-exported lazily by :mod:`o2ca2.testing`)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from o2ca2.testing.harness import MemoryHarness, ZenohHarness, memory_system, zenoh_system

__all__ = ["o2ca2_memory", "o2ca2_zenoh"]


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
