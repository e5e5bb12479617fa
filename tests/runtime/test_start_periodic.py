"""Objects reachable before their periodic threads run: serve(start_periodic=False), and a host
that starts every periodic thread of its process once all its objects are served."""

from __future__ import annotations

import threading
import time
from typing import ClassVar

import pytest

from o2ca2.config import SystemConfig
from o2ca2.interface import Tick
from o2ca2.runtime.host import ObjectSpec, run_objects
from o2ca2.testing import memory_system
from o2ca2.testing.demo import Counter, CounterStub

pytestmark = pytest.mark.timeout(30)


def test_a_held_periodic_thread_runs_only_once_started() -> None:
    with memory_system() as h:
        servant = h.system().serve(Counter(), "held", period_s=0.01, start_periodic=False)
        stub = h.connect("held", CounterStub)
        assert stub.add(2) == 2  # reachable: the requests thread answers
        time.sleep(0.1)
        assert servant.status().steps == 0
        servant.start_periodic()
        servant.start_periodic()  # once is enough; again changes nothing
        deadline = time.monotonic() + 5.0
        while servant.status().steps == 0 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert servant.status().steps > 0
        assert servant.stop(2.0) is True


def test_a_held_periodic_thread_never_started_still_stops_cleanly() -> None:
    with memory_system() as h:
        servant = h.system().serve(Counter(), "never", period_s=0.01, start_periodic=False)
        assert servant.stop(2.0) is True
        servant.start_periodic()  # stopped: nothing starts
        assert servant.status().steps == 0


class Witness(Counter):
    """Records, at its first step, how many objects its process serves."""

    seen: ClassVar[list[int]] = []

    def step(self, tick: Tick) -> None:
        if not getattr(self, "_stepped", False):
            self._stepped = True
            Witness.seen.append(len(self._o2ca2_servant.system.servants()))
        super().step(tick)


def test_a_host_serves_all_its_objects_before_any_periodic_thread_runs() -> None:
    Witness.seen.clear()
    specs = [
        ObjectSpec(name=f"w{i}", class_path=f"{__name__}:Witness", period_s=0.01) for i in range(4)
    ]
    stop = threading.Event()
    threading.Timer(0.5, stop.set).start()
    assert run_objects(specs, SystemConfig(transport="memory", priorities="off"), stop=stop) == 0
    assert Witness.seen == [4, 4, 4, 4]
