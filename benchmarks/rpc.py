"""RPC latency: raw zenoh-python vs o2ca2 (across processes and in-process) vs Pyro5.

Layout (one run, loopback, 2+ processes): a Zenoh router process; a server process holding a raw
zenoh queryable, an o2ca2 object (demo::Counter.echo) and a Pyro5 daemon; this process is the
client. Every call echoes its payload (64 B and 64 KiB). Prints a table of median and p99 [µs].

    python benchmarks/rpc.py            # full run (about 1 minute)
    python benchmarks/rpc.py --quick    # smoke run
    python benchmarks/rpc.py --floor    # raw zenoh floor per transport configuration (see below)
    python benchmarks/rpc.py --warm     # warm Python cost of the call path, transport faked

``--floor`` measures only raw zenoh-python (and Pyro5 beside it, in the same processes), once per
transport configuration: peer or client mode, ``tcp/`` or ``unixsock-stream/`` endpoints,
``transport/unicast/lowlatency`` (with QoS off, as Zenoh requires), tx batching on or off; and per
request shape: a plain ``get`` answered by a callback queryable (the floor), the same with an
attachment, with a selector parameter, on a wildcard queryable (``x/**`` and ``x/*``), with the
first three at once (o2ca2's protocol-1 message shape), o2ca2's protocol-2 shape (wildcard,
parameter, the blob after the JSON in the payload), a ``get`` answered from a channel by a Python
thread, and a pub/sub request-reply pair. ``--variants`` picks configurations (comma-separated).
"""

from __future__ import annotations

import argparse
import contextlib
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
SHAPED_KEY = "bench/shaped"  # a raw queryable on <key>/** answering o2ca2-shaped messages
V_PARAM = "v=" + "0" * 16  # a selector parameter as long as o2ca2's (a 16-hex version hash)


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


def start_pyro_echo(pyro_port: int):
    """A Pyro5 daemon (marshal serializer) serving ``echo`` on 127.0.0.1, on a daemon thread.

    Returns the daemon (``shutdown()`` it at the end)."""
    import threading

    import Pyro5.api

    @Pyro5.api.expose
    class PyroEcho:
        def echo(self, data):
            return data

    Pyro5.config.SERIALIZER = "marshal"
    daemon = Pyro5.api.Daemon(host="127.0.0.1", port=pyro_port)
    daemon.register(PyroEcho(), "echo")
    threading.Thread(target=daemon.requestLoop, daemon=True).start()
    return daemon


def serve(endpoint: str, pyro_port: int, mode: str) -> None:
    """The server process: raw queryable + o2ca2 object + Pyro5 daemon, until SIGTERM."""
    import threading

    import zenoh

    import o2ca2
    from o2ca2.testing.demo import Counter

    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())

    daemon = start_pyro_echo(pyro_port)

    with zenoh.open(_zenoh_client_config(endpoint, mode)) as raw:

        def on_query(q: zenoh.Query) -> None:
            with q:
                q.reply(q.key_expr, q.payload.to_bytes() if q.payload is not None else b"")

        raw.declare_queryable(RAW_KEY, on_query)
        raw.declare_queryable(SHAPED_KEY + "/**", on_query)  # (the same echo, o2ca2's shape)
        with o2ca2.init(_o2ca2_config(endpoint, mode)):
            o2ca2.serve(Counter(), name="bench_echo")
            print("ready", flush=True)
            stop.wait()
    daemon.shutdown()


def _shaped_get(querier, data: bytes) -> bytes:
    """A raw get shaped like an o2ca2 call (protocol 2): wildcard queryable, ``v=`` parameter,
    a payload of JSON with a binary reference, a NUL and the blob; it comes back the same way."""
    payload = b'{"data":{"$bin":[0,%d]}}\0' % len(data) + data
    return querier.get(payload=payload, parameters=V_PARAM).recv().ok.payload.to_bytes()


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


# ------------------------------------------------------------------------------------------ floor

FLOOR_VARIANTS = (
    "peer-tcp,peer-tcp-lowlatency,peer-unix,peer-unix-lowlatency,peer-tcp-nobatch,"
    "client-tcp,client-tcp-lowlatency,client-unix,client-unix-lowlatency,client-tcp-nobatch"
)


def _floor_config(variant: str, listen: list[str], connect: list[str], mode: str | None = None):
    """The zenoh config of one ``--floor`` variant (``<mode>-<tcp|unix>[-lowlatency][-nobatch]``),
    for a session of ``mode`` (default: the variant's own)."""
    import zenoh

    vmode, _, *flags = variant.split("-")
    cfg = zenoh.Config()
    cfg.insert_json5("mode", json.dumps(mode or vmode))
    cfg.insert_json5("connect/endpoints", json.dumps(connect))
    cfg.insert_json5("listen/endpoints", json.dumps(listen))
    cfg.insert_json5("scouting/multicast/enabled", "false")
    cfg.insert_json5("transport/shared_memory/transport_optimization/messages", '["put"]')
    if "lowlatency" in flags:  # must be the same on both ends of every link
        cfg.insert_json5("transport/unicast/lowlatency", "true")
        cfg.insert_json5("transport/unicast/qos/enabled", "false")
    if "nobatch" in flags:
        cfg.insert_json5("transport/link/tx/queue/batching/enabled", "false")
    return cfg


def _floor_endpoint(variant: str, tag: str, role: str) -> str:
    from o2ca2.testing import free_port

    if variant.split("-")[1] == "unix":
        return f"unixsock-stream//tmp/o2ca2-bench-{tag}-{role}.sock"
    return f"tcp/127.0.0.1:{free_port()}"


def floor_router(variant: str, endpoint: str) -> None:
    import threading

    import zenoh

    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())
    with zenoh.open(_floor_config(variant, [endpoint], [], mode="router")):
        print("ready", flush=True)
        stop.wait()


def floor_server(variant: str, listen: str, router: str, pyro_port: int) -> None:
    """Raw queryables of every request shape, a pub/sub echo and a Pyro5 daemon."""
    import threading

    import zenoh

    stop = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: stop.set())

    daemon = start_pyro_echo(pyro_port)
    with zenoh.open(_floor_config(variant, [listen] if listen else [], [router])) as s:

        def plain(q: zenoh.Query) -> None:
            with q:
                q.reply(q.key_expr, q.payload.to_bytes() if q.payload is not None else b"")

        def shaped(q: zenoh.Query) -> None:
            with q:
                att = q.attachment
                q.reply(
                    q.key_expr,
                    q.payload.to_bytes() if q.payload is not None else b"",
                    attachment=att.to_bytes() if att is not None else None,
                )

        s.declare_queryable("floor/plain", plain)
        s.declare_queryable("floor/attachment", shaped)
        s.declare_queryable("floor/parameter", plain)
        s.declare_queryable("floor/wild/**", plain)
        s.declare_queryable("floor/chunk/*", plain)
        s.declare_queryable("floor/o2ca2/**", shaped)
        channel = s.declare_queryable("floor/channel")  # FIFO channel, served by a thread

        def serve_channel() -> None:
            while True:
                try:
                    q = channel.recv()
                except zenoh.ZError:  # closed
                    return
                with q:
                    q.reply(q.key_expr, q.payload.to_bytes() if q.payload is not None else b"")

        threading.Thread(target=serve_channel, daemon=True).start()
        reply = s.declare_publisher("floor/response")
        s.declare_subscriber("floor/request", lambda smp: reply.put(smp.payload.to_bytes()))
        print("ready", flush=True)
        stop.wait()
    daemon.shutdown()


def _floor_cases(s, data: bytes, pyro) -> dict[str, Callable[[], object]]:
    import zenoh

    def querier(key: str):
        return s.declare_querier(key, timeout=2.0, consolidation=zenoh.ConsolidationMode.NONE)

    plain, att, par = (
        querier("floor/plain"),
        querier("floor/attachment"),
        querier("floor/parameter"),
    )
    wild, o2, chan = (
        querier("floor/wild/call/x"),
        querier("floor/o2ca2/call/echo"),
        querier("floor/channel"),
    )
    chunk = querier("floor/chunk/x")
    pub, sub = s.declare_publisher("floor/request"), s.declare_subscriber("floor/response")
    deadline = time.monotonic() + 10.0  # peers: until the direct link carries every route
    while not all(
        e.matching_status.matching for e in (plain, att, par, wild, chunk, o2, chan, pub)
    ):
        if time.monotonic() > deadline:
            raise RuntimeError("the floor server's entities are not visible")
        time.sleep(0.05)
    time.sleep(0.3)
    body = b'{"data":{"$bin":[0,%d]}}' % len(data)

    def with_attachment(q, **kw):
        ok = q.get(payload=body, attachment=data, **kw).recv().ok
        return ok.payload.to_bytes(), ok.attachment.to_bytes()

    return {
        "Pyro5 call (marshal, direct TCP)": lambda: pyro.echo(data),
        "get, callback queryable (the floor)": lambda: (
            plain.get(payload=data).recv().ok.payload.to_bytes()
        ),
        "get + attachment": lambda: with_attachment(att),
        "get + selector parameter": lambda: (
            par.get(payload=data, parameters=V_PARAM).recv().ok.payload.to_bytes()
        ),
        "get, wildcard queryable (x/**)": lambda: (
            wild.get(payload=data).recv().ok.payload.to_bytes()
        ),
        "get, one-chunk wildcard queryable (x/*)": lambda: (
            chunk.get(payload=data).recv().ok.payload.to_bytes()
        ),
        "get, o2ca2 protocol-1 shape (all three)": lambda: with_attachment(o2, parameters=V_PARAM),
        "get, o2ca2 shape (wildcard, parameter, blob in payload)": lambda: (
            o2.get(payload=body + b"\0" + data, parameters=V_PARAM).recv().ok.payload.to_bytes()
        ),
        "get, channel queryable + thread": lambda: (
            chan.get(payload=data).recv().ok.payload.to_bytes()
        ),
        "pub/sub request + reply": lambda: (pub.put(data), sub.recv().payload.to_bytes()),
    }


def floor_main(variants: list[str], sizes: list[tuple[int, int]]) -> int:
    """One router + server process pair per variant; prints one table row per shape."""
    import uuid

    import Pyro5.api
    import zenoh

    from o2ca2.testing import free_port

    print(f"raw zenoh floor, loopback, {os.cpu_count()} CPUs")
    print(
        f"{'variant':24} {'request':40} {'payload':>7} {'median µs':>10} {'p99 µs':>9}"
        f" {'n':>5} load"
    )
    for variant in variants:
        tag = uuid.uuid4().hex[:8]
        router = _floor_endpoint(variant, tag, "router")
        peer = variant.startswith("peer")
        pyro_port = free_port()
        me = [sys.executable, __file__, "--floor-variant", variant, "--endpoint", router]
        procs: list[subprocess.Popen] = []
        try:
            for role, extra in (
                ("floor-router", []),
                (
                    "floor-server",
                    [
                        "--listen",
                        _floor_endpoint(variant, tag, "server") if peer else "",
                        "--pyro-port",
                        str(pyro_port),
                    ],
                ),
            ):
                procs.append(
                    subprocess.Popen(
                        [*me, "--role", role, *extra], stdout=subprocess.PIPE, text=True
                    )
                )
                assert procs[-1].stdout is not None
                if procs[-1].stdout.readline().strip() != "ready":
                    raise RuntimeError(f"{role} did not start")
            listen = [_floor_endpoint(variant, tag, "client")] if peer else []
            with zenoh.open(_floor_config(variant, listen, [router])) as s:
                Pyro5.config.SERIALIZER = "marshal"
                pyro = Pyro5.api.Proxy(f"PYRO:echo@127.0.0.1:{pyro_port}")
                pyro._pyroBind()
                for size, n in sizes:
                    label = "64 B" if size == 64 else f"{size // 1024} KiB"
                    if "lowlatency" in variant and size > 60000:
                        # lowlatency mode does not fragment: a get of 60 000 bytes ended without
                        # a reply (30 000 passed), so a 64 KiB pub/sub echo would hang
                        print(f"{variant:24} {'(not possible: message > one batch)':40} {label:>7}")
                        continue
                    results = _measure(_floor_cases(s, os.urandom(size), pyro), n)
                    for name, (med, p99) in results.items():
                        print(
                            f"{variant:24} {name:40} {label:>7} {med:10.1f} {p99:9.1f} {n:5d}"
                            f" {os.getloadavg()[0]:.1f}",
                            flush=True,
                        )
                pyro._pyroRelease()
        except Exception as exc:  # one variant failing must not hide the others
            print(f"{variant:24} FAILED: {exc!r}", flush=True)
        finally:
            for proc in reversed(procs):
                if proc.poll() is None:
                    os.kill(proc.pid, signal.SIGTERM)
                    try:
                        proc.wait(5)
                    except subprocess.TimeoutExpired:
                        os.kill(proc.pid, signal.SIGKILL)
                        proc.wait()
            for role in ("router", "server", "client"):
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(f"/tmp/o2ca2-bench-{tag}-{role}.sock")
    return 0


# ------------------------------------------------------------------------------------------ warm


class _FakeTransport:
    """Answers every query with one canned reply (the warm client path) and declares nothing."""

    kind = "fake"

    def __init__(self) -> None:
        self.reply = None

    def query(self, key, payload, attachment, timeout_s, parameters=""):
        return self.reply

    def declare_queryable(self, key, handler, direct=False):
        return self

    def declare_token(self, key):
        return self

    def declare_publisher(self, key, telemetry=True):
        return self

    def liveliness_list(self, key, timeout_s=0.5):
        return []

    def put(self, payload, attachment=None) -> None:
        pass

    def undeclare(self) -> None:
        pass

    def close(self) -> None:
        pass


class _FakeQuery:
    """An incoming query as the Zenoh transport hands it to a servant."""

    __slots__ = ("attachment", "key", "out", "parameters", "payload")

    def __init__(self, key: str, payload: bytes, parameters: str) -> None:
        self.key, self.payload, self.parameters, self.attachment = key, payload, parameters, None

    def reply(self, payload: bytes, attachment: bytes | None = None) -> None:
        self.out = payload

    def reply_err(self, payload: bytes) -> None:
        raise RuntimeError(payload)


def _bytecodes(fn: Callable[[], object]) -> tuple[int, int]:
    """(bytecodes, Python calls) one ``fn()`` executes (``sys.settrace`` opcode events)."""
    fn()
    counts = [0, 0]

    def tracer(frame, event, arg):
        if event == "call":
            counts[1] += 1
            frame.f_trace_opcodes = True
        elif event == "opcode":
            counts[0] += 1
        return tracer

    sys.settrace(tracer)
    try:
        fn()
    finally:
        sys.settrace(None)
    return counts[0], counts[1]


def warm_main(n: int) -> int:
    """The warm Python cost of a 64 B echo, transport faked: the client (``stub.echo`` to its
    result) and the server (a query handed to the servant, to its reply, on this thread)."""
    import o2ca2
    from o2ca2.client.caller import RemoteCaller
    from o2ca2.testing.demo import Counter, CounterStub
    from o2ca2.transport.base import Reply
    from o2ca2.transport.codec import encode_model

    data = os.urandom(64)
    op = CounterStub.interface.operations["echo"]
    tr = _FakeTransport()
    system = o2ca2.System(o2ca2.SystemConfig(priorities="off"), transport=tr)
    try:
        tr.reply = Reply(True, encode_model(op.reply_model(result=data)), None, "k")
        caller = RemoteCaller(system, "x", system.keys.object_root("x"), CounterStub.interface)
        stub = CounterStub(caller, "x")
        servant = system.serve(Counter(), "srv")
        servant._queue.put_nowait(None)  # the requests thread ends: this thread serves instead
        servant._requests.join()
        key = system.keys.call(servant.root, "echo")
        payload = encode_model(op.args_model(data=data))
        params = f"v={CounterStub.interface.version_hash}"

        def client() -> object:
            return stub.echo(data)

        def server() -> object:
            q = _FakeQuery(key, payload, params)
            servant.handle_query(q)
            servant._serve_one(servant._queue.get())
            return q.out

        assert client() == data and server() == tr.reply.payload
        print(f"warm Python cost, transport faked, 64 B echo, {n} calls x 7, load {_load()}")
        print(f"{'path':28} {'median µs':>10} {'min µs':>8} {'bytecodes':>10} {'py calls':>9}")
        for name, fn in (("client: stub.echo", client), ("server: query to reply", server)):
            per_call = []
            for _ in range(7):
                t0 = time.perf_counter()
                for _ in range(n):
                    fn()
                per_call.append((time.perf_counter() - t0) / n * 1e6)
            codes, calls = _bytecodes(fn)
            print(
                f"{name:28} {statistics.median(per_call):10.2f} {min(per_call):8.2f}"
                f" {codes:10d} {calls:9d}"
            )
    finally:
        system.close()
    return 0


def _load() -> str:
    return f"{os.getloadavg()[0]:.1f}"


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
    parser.add_argument(
        "--floor", action="store_true", help="raw zenoh floor per transport configuration only"
    )
    parser.add_argument(
        "--variants", default=FLOOR_VARIANTS, help="--floor: comma-separated variants"
    )
    parser.add_argument(
        "--warm",
        action="store_true",
        help="only the warm Python cost of the call path, transport faked (one process)",
    )
    parser.add_argument("--floor-variant", default="", help=argparse.SUPPRESS)
    parser.add_argument("--listen", default="", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role == "floor-router":
        floor_router(args.floor_variant, args.endpoint)
        return 0
    if args.role == "floor-server":
        floor_server(args.floor_variant, args.listen, args.endpoint, args.pyro_port)
        return 0
    if args.warm:
        return warm_main(2000 if args.quick else 20000)
    if args.floor:
        sizes = [(64, 100), (65536, 30)] if args.quick else [(64, 2000), (65536, 400)]
        return floor_main(args.variants.split(","), sizes)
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
            shaped = raw.declare_querier(
                SHAPED_KEY + "/call/echo", timeout=2.0, consolidation=zenoh.ConsolidationMode.NONE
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
                    "raw zenoh get, o2ca2 message shape": lambda d=data: _shaped_get(shaped, d),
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
        print(f"{'path':44} {'payload':>8} {'median µs':>10} {'p99 µs':>10} {'n':>6}")
        for name, size, med, p99, n in rows:
            label = "64 B" if size == 64 else "64 KiB"
            print(f"{name:44} {label:>8} {med:10.1f} {p99:10.1f} {n:6d}")
        raw_small = {r[1]: r[2] for r in rows if r[0].startswith("raw zenoh get (")}
        o2_small = {r[1]: r[2] for r in rows if "cross-process" in r[0]}
        shaped_small = {r[1]: r[2] for r in rows if "message shape" in r[0]}
        for size in raw_small:
            print(
                f"o2ca2 / raw zenoh median ratio ({size} B): {o2_small[size] / raw_small[size]:.2f}"
                f" (against the o2ca2-shaped raw get: {o2_small[size] / shaped_small[size]:.2f})"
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
