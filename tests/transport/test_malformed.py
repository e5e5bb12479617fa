"""1000 malformed requests with raw Zenoh: all answered, the object keeps serving, no growth."""

from __future__ import annotations

import json
import random

import pytest

from o2ca2.testing import zenoh_system
from o2ca2.testing.demo import COUNTER, CounterStub
from o2ca2.transport.base import NoRoute

pytestmark = [pytest.mark.zenoh, pytest.mark.slow, pytest.mark.timeout(120)]


def _proc_stats(pid: int) -> tuple[int, int]:
    """(threads, RSS [kB]) of a process, from /proc."""
    with open(f"/proc/{pid}/status") as f:
        fields = dict(line.split(":", 1) for line in f.read().splitlines() if ":" in line)
    return int(fields["Threads"]), int(fields["VmRSS"].split()[0])


def _malformed(rng: random.Random, op: str) -> tuple[str, bytes, bytes | None]:
    kind = rng.randrange(8)
    if kind == 0:
        return op, b"{not json", None
    if kind == 1:
        return op, json.dumps({"n": "seven", "a": [], "data": 3, "who": 1}).encode(), None
    if kind == 2:
        return op, json.dumps({"n": 10**9, "seconds": -5, "a": 1e400}).encode(), None
    if kind == 3:
        return op, b'{"n": "' + b"x" * rng.choice([10_000, 2_000_000]) + b'"}', None
    if kind == 4:
        return rng.choice(["nope", "_get_nothing", "ADD", "meta"]), b"{}", None
    if kind == 5:
        return op, b"{}" if COUNTER.operations[op].parameters else b'{"extra": 1}', None
    if kind == 6:
        return op, b'{"data": {"$bin": [5, 999999]}}\x00abc', None
    return op, bytes(rng.randrange(256) for _ in range(64)), None


def test_thousand_malformed_requests():
    rng = random.Random(7)
    ops = [
        o
        for o in COUNTER.operations
        if o not in ("sleep", "poke", "reset", "_get_count", "_get_gain")
    ]
    with zenoh_system() as h:
        proc = h.spawn_host([{"name": "m", "class": "o2ca2.testing.demo:Counter"}])
        stub = h.connect("m", CounterStub)
        tr = h.client.transport
        replies = errors = 0

        def burst(n: int) -> None:
            nonlocal replies, errors
            for _ in range(n):
                op, payload, attachment = _malformed(rng, rng.choice(ops))
                try:
                    reply = tr.query(f"o2ca2/obj/m/call/{op}", payload, attachment, 5.0)
                except NoRoute:
                    raise AssertionError(f"no reply to malformed {op}") from None
                replies += 1
                if not reply.ok:
                    errors += 1
                    body = json.loads(reply.payload)
                    assert body["object"] == "m" and body["code"] in (
                        "invalid_argument",
                        "not_found",
                        "idl_exception",
                        "remote_error",
                    ), body

        burst(100)
        threads0, rss0 = _proc_stats(proc.pid)
        burst(900)
        threads1, rss1 = _proc_stats(proc.pid)
        assert replies == 1000
        assert errors >= 950  # a few random payloads can be valid for argument-less operations
        assert stub.add(1) == 1 and stub.echo(b"ok") == b"ok"
        assert threads1 == threads0
        assert rss1 - rss0 < 30_000, (rss0, rss1)  # kB
