"""Call and watch the counter of ``counter.yaml`` from another process.

Start the deployment in one terminal (``o2ca2 launch examples/counter/counter.yaml``), then run
``python -m examples.counter.client`` in another, both from the repository root.
"""

from __future__ import annotations

import argparse
import time

import o2ca2
from examples.counter.counter import CounterStub, Reading, TooBig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--port", type=int, default=7500, help="the host's router (counter.yaml)")
    args = parser.parse_args()
    with o2ca2.init(o2ca2.SystemConfig.loopback(args.port)):
        counter = o2ca2.connect("counter", CounterStub, timeout_s=10.0)
        watch = o2ca2.watch(counter, "reading", lambda r: print(f"published: {r}"))
        try:
            counter.reset()
            for _ in range(5):
                print("add(30) ->", counter.add(30))
        except TooBig as exc:  # the IDL exception, raised here as its own class
            print(f"refused: count {exc.count}, limit {exc.limit}")
        time.sleep(1.2)  # two periods: see what the periodic thread publishes
        reading: Reading = counter.reading()
        print("reading() ->", reading)
        watch.undeclare()


if __name__ == "__main__":
    main()
