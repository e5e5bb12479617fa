"""Periodic-thread timing: start lateness (median, p99, max) and overruns at 10 Hz and 100 Hz,
idle and with a CPU-bound process running beside it.

    python benchmarks/periodic.py                 # 60 s per case (about 4 minutes)
    python benchmarks/periodic.py --quick         # 3 s per case
    python benchmarks/periodic.py --priorities off --duration 20   # without real-time priority
    python benchmarks/periodic.py --rates 100 --loads idle --duration 430   # the machine's floor

"steal ms" is the time the hypervisor ran something else on this virtual machine's CPUs during
the case (``/proc/stat``, all CPUs): a stall no priority inside the machine can prevent.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import statistics
import sys
import time

import o2ca2
from o2ca2.interface import Tick
from o2ca2.testing.demo import Counter
from objects.supervision.deployed import stolen_cpu_ms


class Probe(Counter):
    """Records every tick's start lateness [s]; the step itself is a few microseconds."""

    def __init__(self) -> None:
        super().__init__()
        self.lateness: list[float] = []

    def step(self, tick: Tick) -> None:
        self.lateness.append(tick.lateness_s)


def _burn() -> None:  # the CPU-bound neighbour
    x = 0
    while True:
        x += 1


def run_case(rate_hz: float, loaded: bool, duration_s: float, priorities: str) -> dict:
    neighbour = None
    if loaded:
        neighbour = mp.get_context("spawn").Process(target=_burn, daemon=True)
        neighbour.start()
        time.sleep(0.5)
    try:
        with o2ca2.init(o2ca2.SystemConfig(priorities=priorities)) as system:
            probe = Probe()
            handle = system.serve(probe, "probe", period_s=1.0 / rate_hz, priority=60)
            stolen_before_ms = stolen_cpu_ms()
            time.sleep(duration_s)
            stolen_ms = stolen_cpu_ms() - stolen_before_ms
            status = handle.status()
            handle.stop()
    finally:
        if neighbour is not None:
            neighbour.kill()
            neighbour.join()
    late = sorted(probe.lateness)
    return {
        "rate_hz": rate_hz,
        "loaded": loaded,
        "steps": len(late),
        "median_ms": statistics.median(late) * 1e3,
        "p99_ms": late[int(0.99 * (len(late) - 1))] * 1e3,
        "max_ms": late[-1] * 1e3,
        "overruns": status.overruns,
        "steal_ms": stolen_ms,
        "priority": status.priority_applied,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 s per case")
    parser.add_argument("--duration", type=float, default=60.0, help="seconds per case")
    parser.add_argument("--priorities", choices=["auto", "nice", "off"], default="auto")
    parser.add_argument(
        "--rates", type=float, nargs="+", default=[10.0, 100.0], help="step rates [Hz]"
    )
    parser.add_argument(
        "--loads",
        nargs="+",
        choices=["idle", "busy"],
        default=["idle", "busy"],
        help="idle, and/or with a CPU-bound process beside the probe",
    )
    args = parser.parse_args()
    if any(not rate > 0 for rate in args.rates):
        parser.error(f"--rates: every rate must be > 0 Hz, got {args.rates}")
    duration = 3.0 if args.quick else args.duration
    rows = [
        run_case(rate, load == "busy", duration, args.priorities)
        for rate in args.rates
        for load in args.loads
    ]
    print(
        f"\nPeriodic lateness, {duration:g} s per case, {os.cpu_count()} CPUs, "
        f"priorities={args.priorities} ({rows[0]['priority'] or 'default'})"
    )
    print(
        f"{'rate':>6} {'CPU load':>9} {'steps':>6} {'median ms':>10} {'p99 ms':>8} "
        f"{'max ms':>8} {'overruns':>9} {'steal ms':>9}"
    )
    for r in rows:
        print(
            f"{r['rate_hz']:5.0f}Hz {'1 busy' if r['loaded'] else 'idle':>9} {r['steps']:6d} "
            f"{r['median_ms']:10.3f} {r['p99_ms']:8.3f} {r['max_ms']:8.3f} {r['overruns']:9d} "
            f"{r['steal_ms']:9.0f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
