"""Fixtures of the console tests: an in-memory robot of stand-in objects and a backend on it."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from console_fakes import FakeGroundTruth, FakeHighLevel, FakeSonql, FakeThruster

from o2ca2.console.backend import Backend
from o2ca2.testing import memory_system


class Robot:
    """A name server and the stand-in objects on a memory harness, and a console backend."""

    def __init__(self, harness: Any) -> None:
        from naming_server import serve_naming

        self.harness = harness
        self.naming = serve_naming(harness.server)
        self.hlc = FakeHighLevel()
        self.thrusters = {n: FakeThruster() for n in ("thruster_x1", "thruster_x2")}
        self.sonql = FakeSonql()
        self.sim = FakeGroundTruth()
        harness.serve(self.hlc, "high_level", period_s=0.1)
        for name, obj in self.thrusters.items():
            harness.serve(obj, name)
        harness.serve(self.sonql, "sonql_x")
        harness.serve(self.sim, "ground_truth")
        self.backend = Backend(harness.client, poll_s=0.1, status_timeout_s=0.3)


@pytest.fixture
def robot() -> Iterator[Robot]:
    with memory_system() as harness:
        yield Robot(harness)
