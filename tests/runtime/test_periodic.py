"""The periodic thread: absolute deadlines, overruns, notifications, policies, time scale."""

from __future__ import annotations

import itertools
import re
import time

import pytest

import o2ca2
from o2ca2.clock import Clock, clock
from o2ca2.interface import Tick
from o2ca2.testing import memory_system
from o2ca2.testing.demo import Counter, CounterStub

pytestmark = pytest.mark.timeout(30)


class Recorder(Counter):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.ticks: list[Tick] = []

    def step(self, tick: Tick) -> None:
        super().step(tick)
        self.ticks.append(tick)


def test_steps_on_absolute_deadlines():
    with memory_system() as h:
        obj = Recorder()
        h.serve(obj, "c", period_s=0.02)
        time.sleep(0.5)
        ticks = list(obj.ticks)
    assert len(ticks) >= 10
    t0 = ticks[0].scheduled_s
    for i, tick in enumerate(ticks):
        assert tick.index == i
        assert tick.scheduled_s == pytest.approx(t0 + i * 0.02, abs=1e-9)  # no drift
        assert tick.actual_s >= tick.scheduled_s
        assert tick.period_s == 0.02


def test_period_from_idl_and_no_thread_without_period():
    with memory_system() as h:
        handle = h.serve(Counter(), "c")
        assert handle.period_s == 0.05  # @period of demo::Counter
        assert handle.priority is None


def test_overruns_counted_and_notified():
    with memory_system() as h:
        notes: list[o2ca2.Notification] = []
        h.client.watch("c", "notifications/deadline_missed", notes.append)
        handle = h.serve(Counter(step_work_s=0.03), "c", period_s=0.02)
        time.sleep(0.4)
        status = handle.status()
        handle.stop()
    assert status.overruns >= 3
    assert status.missed_periods >= 1  # skip policy skips the periods that were missed
    assert status.execution.p50_s >= 0.025
    assert notes, "no deadline_missed notification"
    note = notes[0]
    assert note.object == "c" and note.kind == "deadline_missed"
    assert note.data["period_s"] == 0.02 and note.data["lateness_s"] > 0
    assert note.data["overruns"] >= 1


def test_every_overrun_reaches_the_log_by_the_stop(caplog: pytest.LogCaptureFixture) -> None:
    """Deadline misses are logged at most once a second, a line counting the misses since the
    one before ("(+N more)"); those after the last line are logged as the object stops, so the
    log counts every overrun the status does."""
    late = re.compile(
        r"step \d+ ended [\d.]+ ms after its deadline"
        r"(?: \(\+(\d+) more\))?(?:, not logged until the stop)?$"
    )
    with caplog.at_level("WARNING", logger="o2ca2.object.c"), memory_system() as h:
        handle = h.serve(Counter(step_work_s=0.03), "c", period_s=0.02)
        time.sleep(0.4)  # several misses within the first second: one line so far
        handle.stop()
        overruns = handle.status().overruns
    lines = [m for r in caplog.records if (m := late.search(r.getMessage()))]
    assert overruns >= 3 and len(lines) >= 2
    assert sum(1 + int(m.group(1) or 0) for m in lines) == overruns


def test_skip_policy_releases_on_grid():
    with memory_system() as h:
        obj = Recorder(step_work_s=0.05)
        h.serve(obj, "c", period_s=0.02)
        time.sleep(0.4)
        ticks = list(obj.ticks)
    t0 = ticks[0].scheduled_s
    for tick in ticks:
        k = (tick.scheduled_s - t0) / 0.02
        assert abs(k - round(k)) < 1e-6
    gaps = [b.scheduled_s - a.scheduled_s for a, b in itertools.pairwise(ticks)]
    assert min(gaps) >= 0.06 - 1e-6  # never released for a period already past


def test_catch_up_policy_runs_missed_steps():
    with memory_system() as h:
        obj = Recorder(step_work_s=0.03)
        h.serve(obj, "c", period_s=0.02, overrun="catch_up")
        time.sleep(0.3)
        ticks = list(obj.ticks)
    gaps = [b.scheduled_s - a.scheduled_s for a, b in itertools.pairwise(ticks)]
    assert all(g == pytest.approx(0.02) for g in gaps)
    assert ticks[-1].lateness_s > 0.05  # it falls behind, running back to back


def test_step_exception_is_counted_and_thread_survives():
    class Faulty(Counter):
        def step(self, tick):
            super().step(tick)
            if tick.index == 1:
                raise RuntimeError("bad step")

    with memory_system() as h:
        obj = Faulty()
        handle = h.serve(obj, "c", period_s=0.01)
        time.sleep(0.15)
        assert handle.status().step_errors == 1
        assert obj.steps > 5


def test_published_attribute_after_every_step():
    with memory_system() as h:
        values: list[int] = []
        stub = None
        h.serve(Counter(), "c", period_s=0.01)
        stub = h.connect("c", CounterStub)
        h.client.watch(stub, "count", values.append)
        stub.add(4)
        time.sleep(0.2)
    assert values and values[-1] == 4 and all(isinstance(v, int) for v in values)


def test_time_scale_runs_faster():
    try:
        with memory_system(o2ca2.SystemConfig(time_scale=4.0)) as h:
            obj = Recorder()
            h.serve(obj, "c", period_s=0.1)  # 0.1 o2ca2 s = 25 ms wall
            t0 = time.monotonic()
            time.sleep(0.5)
            n = len(obj.ticks)
            assert 12 <= n <= 22, n  # 20 expected; 5 without the scale
            assert clock.scale == 4.0
            assert time.monotonic() - t0 < 1.0
    finally:
        clock.configure(1.0)


def test_clock_shared_epoch():
    epoch = time.time() - 100.0
    a, b = Clock(2.0, epoch), Clock(2.0, epoch)
    assert a.now() == pytest.approx(200.0, abs=0.05)
    assert abs(a.now() - b.now()) < 0.01
    assert a.to_wall(a.now()) == pytest.approx(time.monotonic(), abs=0.01)
    with pytest.raises(ValueError):
        Clock(0.0)


def test_lifecycle_hooks_and_stop_joins():
    events = []

    class Hooked(Counter):
        def on_start(self):
            events.append("start")

        def on_stop(self):
            events.append("stop")

    with memory_system() as h:
        handle = h.serve(Hooked(), "c", period_s=0.01)
        assert handle.state == "running"
        assert handle.stop(2.0) is True
        assert handle.stop(2.0) is True  # idempotent
        assert handle.wait(0.1)
    assert events == ["start", "stop"]


def test_priority_fallback_is_reported():
    with memory_system(o2ca2.SystemConfig(priorities="nice")) as h:
        handle = h.serve(Counter(), "c", period_s=0.01, priority=10)
        time.sleep(0.05)
        applied = handle.status().priority_applied
    assert "periodic" in applied and "requests" in applied
    assert "nice 15" in applied or "unchanged" in applied


def test_a_second_system_does_not_make_the_clock_jump():
    with memory_system() as h:
        t0 = clock.now()
        h.system()  # another System in this process, same scale, no explicit epoch
        assert clock.now() >= t0
