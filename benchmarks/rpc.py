"""RPC latency: raw zenoh-python vs o2ca2 (across processes and in-process) vs Pyro5.

Layout (one run, loopback, 2+ processes): a Zenoh router process; a server process holding a raw
zenoh queryable, an o2ca2 object (demo::Counter.echo) and a Pyro5 daemon; this process is the
client. Every call echoes its payload (64 B and 64 KiB). Prints a table of median and p99 [µs].

    python benchmarks/rpc.py            # full run (about 1 minute)
    python benchmarks/rpc.py --quick    # smoke run
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import statistics
import subprocess
import sys
import time
from collections.abc import Callable

PYRO_PORT_ENV = "O2CA2_BENCH_PYRO_PORT"
RAW_KEY = "bench/raw/echo"


def _zenoh_client_config(endpoint: str, mode: str = "client"):
    import zenoh

    cfg = zenoh.Config()
    cfg.insert_json5("mode", json.dumps(mode))
    cfg.insert_json5("connect/endpoints", json.dumps([endpoint]))
    if mode == "peer":
        cfg.insert_json5("listen/endpoints", '["tcp/127.0.0.1:0"]')
    cfg.insert_json5("scouting/multicast/enabled", "false")
    cfg.insert_json5("transport/shared_memory/transport_optimization/messages", '["put"]')
    return cfg


def _o2ca2_config(endpoint: str, mode: str, **overrides: object):
    import o2ca2

    inline = os.environ.get("O2CA2_BENCH_INLINE") == "1"
    return o2ca2.SystemConfig.loopback(
        int(endpoint.rsplit(":", 1)[1]), mode=mode, inline_requests=inline, **overrides
    )


def serve(endpoint: str, pyro_port: int, mode: str) -> None:
    """The server process: raw queryable + o2ca2 object + Pyro5 daemon, until SIGTERM."""
    import threading

    import Pyro5.api
    import zenoh

    import o2ca2
    from o2ca2.testing.demo import Counter

    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())

    @Pyro5.api.expose
    class PyroEcho:
        def echo(self, data):
            return data

    Pyro5.config.SERIALIZER = "marshal"
    daemon = Pyro5.api.Daemon(host="127.0.0.1", port=pyro_port)
    daemon.register(PyroEcho(), "echo")
    threading.Thread(target=daemon.requestLoop, daemon=True).start()

    with zenoh.open(_zenoh_client_config(endpoint, mode)) as raw:

        def on_query(q: zenoh.Query) -> None:
            with q:
                q.reply(q.key_expr, q.payload.to_bytes() if q.payload is not None else b"")

        raw.declare_queryable(RAW_KEY, on_query)
        with o2ca2.init(_o2ca2_config(endpoint, mode)):
            o2ca2.serve(Counter(), name="bench_echo")
            print("ready", flush=True)
            stop.wait()
    daemon.shutdown()


def _measure(cases: dict[str, Callable[[], object]], n: int) -> dict[str, tuple[float, float]]:
    """Median and p99 [µs] of each case; the cases are interleaved call by call, so that they
    all see the same background load (the machine may be shared), in a new random order every
    round: a call right after a Zenoh call also pays for that call's tail (its final message
    through the router), about 15 µs, so a fixed order would favour the case after Pyro5."""
    for fn in cases.values():
        for _ in range(max(20, n // 10)):
            fn()
    samples: dict[str, list[float]] = {name: [] for name in cases}
    order = list(cases.items())
    shuffle = random.Random(3).shuffle
    for _ in range(n):
        shuffle(order)
        for name, fn in order:
            t0 = time.perf_counter()
            fn()
            samples[name].append(time.perf_counter() - t0)
    out = {}
    for name, values in samples.items():
        values.sort()
        out[name] = (statistics.median(values) * 1e6, values[int(0.99 * (len(values) - 1))] * 1e6)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="few samples (smoke test)")
    parser.add_argument("--role", default="client", help=argparse.SUPPRESS)
    parser.add_argument("--endpoint", default="", help=argparse.SUPPRESS)
    parser.add_argument("--pyro-port", type=int, default=0, help=argparse.SUPPRESS)
    parser.add_argument(
        "--mode",
        choices=["client", "peer"],
        default="client",
        help="Zenoh mode of the server and client sessions (client: via router)",
    )
    parser.add_argument(
        "--inline", action="store_true", help="serve with SystemConfig.inline_requests=True"
    )
    args = parser.parse_args()
    if args.inline:
        os.environ["O2CA2_BENCH_INLINE"] = "1"  # inherited by the server process
    if args.role == "server":
        serve(args.endpoint, args.pyro_port, args.mode)
        return 0

    import Pyro5.api
    import zenoh

    import o2ca2
    from o2ca2.testing import free_port
    from o2ca2.testing.demo import Counter, CounterStub

    port, pyro_port = free_port(), free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    procs: list[subprocess.Popen] = []
    try:
        procs.append(
            subprocess.Popen(
                [sys.executable, "-m", "o2ca2.cli", "router", "--listen", endpoint],
                stdout=subprocess.DEVNULL,
            )
        )
        time.sleep(1.0)
        server = subprocess.Popen(
            [
                sys.executable,
                __file__,
                "--role",
                "server",
                "--endpoint",
                endpoint,
                "--pyro-port",
                str(pyro_port),
                "--mode",
                args.mode,
            ],
            stdout=subprocess.PIPE,
            text=True,
        )
        procs.append(server)
        assert server.stdout is not None
        if server.stdout.readline().strip() != "ready":
            raise RuntimeError("benchmark server did not start")
        n_small, n_big = (200, 50) if args.quick else (3000, 600)
        rows = []
        with (
            zenoh.open(_zenoh_client_config(endpoint, args.mode)) as raw,
            o2ca2.init(_o2ca2_config(endpoint, args.mode, priorities="off")) as system,
        ):
            querier = raw.declare_querier(
                RAW_KEY, timeout=2.0, consolidation=zenoh.ConsolidationMode.NONE
            )
            remote = o2ca2.connect("bench_echo", CounterStub, timeout_s=10.0)
            system.serve(Counter(), "bench_local")
            local = o2ca2.connect("bench_local", CounterStub)
            Pyro5.config.SERIALIZER = "marshal"
            pyro = Pyro5.api.Proxy(f"PYRO:echo@127.0.0.1:{pyro_port}")
            pyro._pyroBind()
            path = "client→router→client" if args.mode == "client" else "peer↔peer"
            for size, n in ((64, n_small), (64 * 1024, n_big)):
                data = os.urandom(size)
                cases = {
                    f"raw zenoh get ({path})": lambda d=data: (
                        querier.get(payload=d).recv().ok.payload.to_bytes()
                    ),
                    "o2ca2 stub call (cross-process)": lambda d=data: remote.echo(d),
                    "Pyro5 call (marshal, direct TCP)": lambda d=data: pyro.echo(d),
                }
                time.sleep(0.5)
                results = _measure(cases, n)  # cross-process cases interleaved
                # in-process alone: interleaved with network calls it would also measure the
                # zenoh threads still finishing the previous reply
                results.update(
                    _measure({"o2ca2 stub call (in-process)": lambda d=data: local.echo(d)}, n)
                )
                for name, (med, p99) in results.items():
                    rows.append((name, size, med, p99, n))
            pyro._pyroRelease()
        print(f"\nRPC round trip, loopback, {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.1f}")
        print(f"{'path':42} {'payload':>8} {'median µs':>10} {'p99 µs':>10} {'n':>6}")
        for name, size, med, p99, n in rows:
            label = "64 B" if size == 64 else "64 KiB"
            print(f"{name:42} {label:>8} {med:10.1f} {p99:10.1f} {n:6d}")
        raw_small = {r[1]: r[2] for r in rows if r[0].startswith("raw")}
        o2_small = {r[1]: r[2] for r in rows if "cross-process" in r[0]}
        for size in raw_small:
            print(
                f"o2ca2 / raw zenoh median ratio ({size} B): {o2_small[size] / raw_small[size]:.2f}"
            )
        return 0
    finally:
        for proc in reversed(procs):
            if proc.poll() is None:
                os.kill(proc.pid, signal.SIGTERM)
                try:
                    proc.wait(5)
                except subprocess.TimeoutExpired:
                    os.kill(proc.pid, signal.SIGKILL)
                    proc.wait()


if __name__ == "__main__":
    sys.exit(main())
