"""RemoteCaller: the first attempt outside the retry loop keeps the retry and timeout semantics."""

from __future__ import annotations

import time

import pytest

import o2ca2
from o2ca2.client.caller import RemoteCaller
from o2ca2.testing.demo import COUNTER, CounterStub
from o2ca2.transport.base import NoRoute, Reply, TransportTimeout
from o2ca2.transport.codec import encode_error, encode_model

pytestmark = pytest.mark.timeout(30)


class ScriptedTransport:
    """Answers each query from a script: an exception to raise or a Reply to return."""

    kind = "memory"

    def __init__(self, script: list) -> None:
        self.script = script
        self.timeouts: list[float] = []

    def query(self, key, payload, attachment, timeout_s, parameters=""):
        self.timeouts.append(timeout_s)
        step = self.script.pop(0) if len(self.script) > 1 else self.script[0]
        if isinstance(step, Exception):
            raise step
        return step

    def close(self) -> None:
        pass


def _stub(script: list) -> tuple[CounterStub, ScriptedTransport]:
    system = o2ca2.System(o2ca2.SystemConfig(priorities="off"), configure_clock=False)
    tr = ScriptedTransport(script)
    system.transport = tr  # type: ignore[assignment]
    return CounterStub(RemoteCaller(system, "c", "o2ca2/obj/c", COUNTER), "c"), tr


def _ok(value: int) -> Reply:
    return Reply(True, encode_model(COUNTER.operations["add"].reply_model(result=value)), None, "k")


def test_first_attempt_gets_the_whole_timeout():
    stub, tr = _stub([_ok(7)])
    assert stub.add(1, timeout=1.5) == 7
    assert tr.timeouts == [1.5]


def test_not_yet_visible_object_is_retried_until_it_answers():
    stub, tr = _stub([NoRoute(), NoRoute(), _ok(3)])
    assert stub.add(1, timeout=2.0) == 3
    assert len(tr.timeouts) == 3
    assert tr.timeouts[0] == 2.0 and tr.timeouts[1] < 2.0 and tr.timeouts[2] < tr.timeouts[1]


def test_never_visible_is_unavailable_within_the_timeout():
    stub, tr = _stub([NoRoute()])
    t0 = time.monotonic()
    with pytest.raises(o2ca2.Unavailable, match=r"c\.add: not reachable within 0\.3 s"):
        stub.add(1, timeout=0.3)
    assert time.monotonic() - t0 < 0.6
    assert len(tr.timeouts) > 2  # retried with backoff


@pytest.mark.parametrize("first", [[], [NoRoute()]])
def test_no_reply_is_a_call_timeout(first):
    stub, _ = _stub([*first, TransportTimeout("k")])
    with pytest.raises(o2ca2.CallTimeout, match=r"c\.add: no reply within 0\.5 s"):
        stub.add(1, timeout=0.5)


def test_error_reply_is_raised_as_its_error():
    body = encode_error(o2ca2.Busy("c", "add", "request queue full (1)"), "c", "add")
    stub, _ = _stub([Reply(False, body, None, "k")])
    with pytest.raises(o2ca2.Busy, match="request queue full"):
        stub.add(1)
