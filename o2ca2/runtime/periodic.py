"""The periodic thread: ``step(tick)`` on absolute deadlines of the o2ca2 clock.

Release times lie on the grid ``t0 + k * period``, so the loop never drifts. A step that ends after
its deadline (the next release) is an *overrun*: counted, its lateness [s] and execution time
recorded, and a ``deadline_missed`` notification published. Then, with the ``skip`` policy (the
default), the missed releases are skipped and the next step starts at the next grid point in the
future; with ``catch_up`` the missed steps run back to back.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from typing import TYPE_CHECKING, Literal

from o2ca2.interface import Tick
from o2ca2.runtime.priority import apply_thread_priority

if TYPE_CHECKING:
    from o2ca2.runtime.servant import Servant

__all__ = ["OverrunPolicy", "PeriodicThread"]

OverrunPolicy = Literal["skip", "catch_up"]


class PeriodicThread:
    """Runs one object's ``step`` every ``period_s`` (o2ca2 seconds) until stopped."""

    def __init__(self, servant: Servant, period_s: float, policy: OverrunPolicy = "skip") -> None:
        if not period_s > 0:
            raise ValueError(f"{servant.name}: period must be > 0 s, got {period_s!r}")
        self.servant = servant
        self.period_s = period_s
        self.policy = policy
        self.stop_event = threading.Event()
        self.thread = threading.Thread(
            target=self._run, name=f"{servant.name}:periodic", daemon=True
        )
        self.log = logging.getLogger(f"o2ca2.object.{servant.name}")

    def start(self) -> None:
        self.thread.start()

    def stop(self) -> None:
        self.stop_event.set()

    def _run(self) -> None:
        sv = self.servant
        sv.priority_applied["periodic"] = apply_thread_priority(
            sv.priority, sv.name, sv.system.config.priorities
        )
        clock, period, stats = sv.clock, self.period_s, sv.stats
        release = clock.now()
        index = 0
        while not self.stop_event.is_set():
            if not clock.sleep_until(release, self.stop_event):
                break
            actual = clock.now()
            if sv.enabled:
                t0 = time.perf_counter()
                sv.run_step(Tick(index, release, actual, period))
                stats.execution.add((time.perf_counter() - t0) * clock.scale)
                stats.lateness.add(max(0.0, actual - release))
                index += 1
                stats.steps = index
                sv.publish_all()
            end = clock.now()
            deadline = release + period
            if end > deadline:
                lateness = end - deadline
                stats.overruns += 1
                if self.policy == "skip":  # next release: the first grid point after `end`
                    k = math.floor((end - release) / period) + 1
                    stats.missed_periods += k - 1
                    release += period * k
                else:
                    release = deadline
                sv.notify(
                    "deadline_missed",
                    f"{sv.name}: step {index - 1} ended {lateness * 1e3:.2f} ms after its deadline",
                    period_s=period,
                    lateness_s=lateness,
                    overruns=stats.overruns,
                    step=index - 1,
                )
            else:
                release = deadline
