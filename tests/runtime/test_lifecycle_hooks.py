"""on_enable / on_disable: run after the meta-service, under the lock, off the transport thread."""

from __future__ import annotations

import threading
import time
from typing import Any

import pytest

from o2ca2.testing import memory_system
from o2ca2.testing.demo import Counter, CounterStub

pytestmark = pytest.mark.timeout(30)


class Hooked(Counter):
    """A counter that records where and how its lifecycle hooks ran."""

    def __init__(self, fail: bool = False) -> None:
        super().__init__()
        self.calls: list[tuple[str, str, bool]] = []  # (hook, thread name, lock held)
        self.ran = threading.Event()
        self.fail = fail

    def _record(self, hook: str) -> None:
        lock = self._o2ca2_servant.lock
        self.calls.append((hook, threading.current_thread().name, lock._is_owned()))
        self.ran.set()
        if self.fail:
            raise RuntimeError(f"{hook} failed")

    def on_enable(self) -> None:
        self._record("on_enable")

    def on_disable(self) -> None:
        self._record("on_disable")


def _wait_for(predicate: Any, timeout_s: float = 2.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.005)
    return True


@pytest.mark.parametrize("side", ["client", "server"])
def test_hooks_run_under_the_lock_on_the_requests_thread(side: str) -> None:
    obj = Hooked()
    with memory_system() as h:
        h.serve(obj, "c")
        system = h.client if side == "client" else h.server
        assert system.meta("c", "disable") == {"enabled": False}
        assert _wait_for(lambda: len(obj.calls) == 1)
        assert system.meta("c", "disable") == {"enabled": False}  # no change: no hook
        assert system.meta("c", "enable") == {"enabled": True}
        assert _wait_for(lambda: len(obj.calls) == 2)
        time.sleep(0.05)
        assert [c[0] for c in obj.calls] == ["on_disable", "on_enable"]
        assert all(thread == "c:requests" and held for _, thread, held in obj.calls)


def test_meta_reply_does_not_wait_for_the_hook() -> None:
    obj = Hooked()
    with memory_system() as h:
        h.serve(obj, "c")
        stub = h.connect("c", CounterStub)
        worker = threading.Thread(target=stub.sleep, args=(0.5,))
        worker.start()  # holds the requests thread and the lock
        time.sleep(0.1)
        t0 = time.monotonic()
        assert h.client.meta("c", "disable") == {"enabled": False}
        assert time.monotonic() - t0 < 0.3  # answered while the object is busy
        assert not obj.calls  # the hook waits for the operation to finish
        worker.join()
        assert obj.ran.wait(2.0)
        assert obj.calls[0][0] == "on_disable"


def test_a_raising_hook_is_notified_and_the_object_keeps_serving() -> None:
    obj = Hooked(fail=True)
    notes: list[Any] = []
    with memory_system() as h:
        h.serve(obj, "c")
        stub = h.connect("c", CounterStub)
        h.client.watch("c", "notifications/hook_error", notes.append)
        time.sleep(0.05)
        h.client.meta("c", "disable")
        assert _wait_for(lambda: bool(notes))
        assert "on_disable" in notes[0].message and notes[0].data["hook"] == "on_disable"
        h.client.meta("c", "enable")
        assert stub.add(2) == 2  # still serving
        assert _wait_for(lambda: len(notes) == 2)
        assert h.server.local_servant("c").state == "running"


def test_a_hook_queued_before_stop_still_runs() -> None:
    obj = Hooked()
    with memory_system() as h:
        handle = h.serve(obj, "c")
        stub = h.connect("c", CounterStub)
        worker = threading.Thread(target=stub.sleep, args=(0.3,))
        worker.start()
        time.sleep(0.1)
        h.client.meta("c", "disable")  # queued behind the sleep
        assert handle.stop(2.0) is True
        worker.join()
        assert [c[0] for c in obj.calls] == ["on_disable"]


def test_objects_without_hooks_are_unaffected() -> None:
    with memory_system() as h:
        h.serve(Counter(), "c")
        stub = h.connect("c", CounterStub)
        h.client.meta("c", "disable")
        h.client.meta("c", "enable")
        assert stub.add(1) == 1
