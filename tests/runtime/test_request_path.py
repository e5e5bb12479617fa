"""The requests path's fast paths keep their semantics: bounded queue, one reply, one drop."""

from __future__ import annotations

import json
import queue
import threading
import time

import pytest

from o2ca2.runtime.requests import BoundedQueue
from o2ca2.testing import memory_system
from o2ca2.testing.demo import Counter
from o2ca2.transport.codec import encode_model

pytestmark = pytest.mark.timeout(30)


def test_bounded_queue_is_fifo_bounded_and_takes_the_stop_marker():
    q = BoundedQueue(2)
    q.put_nowait(1)  # type: ignore[arg-type]
    q.put_nowait(2)  # type: ignore[arg-type]
    with pytest.raises(queue.Full):
        q.put_nowait(3)  # type: ignore[arg-type]
    q.put_nowait(None)  # the stop marker always fits
    assert q.qsize() == 3
    assert [q.get(), q.get_nowait(), q.get()] == [1, 2, None]
    with pytest.raises(queue.Empty):
        q.get_nowait()


class FakeQuery:
    """An IncomingQuery that records what the servant did with it."""

    def __init__(self, key: str, payload: bytes, attachment: bytes | None = None) -> None:
        self.key, self.payload, self.attachment, self.parameters = key, payload, attachment, ""
        self.replies: list[tuple[str, bytes]] = []
        self.drops = 0
        self.done = threading.Event()

    def reply(self, payload: bytes, attachment: bytes | None = None) -> None:
        self.replies.append(("ok", payload))
        self.done.set()

    def reply_err(self, payload: bytes) -> None:
        self.replies.append(("err", payload))
        self.done.set()

    def drop(self) -> None:
        self.drops += 1
        self.done.set()


def _send(servant, op: str, args: dict, attachment: bytes | None = None) -> FakeQuery:
    q = FakeQuery(f"{servant.root}/call/{op}", json.dumps(args).encode(), attachment)
    servant.handle_query(q)
    assert q.done.wait(5)
    time.sleep(0.01)  # (a drop would follow the reply at once)
    return q


@pytest.fixture
def servant():
    with memory_system() as h:
        yield h.serve(Counter(), "c")


def test_a_reply_finalizes_the_query_without_a_separate_drop(servant):
    q = _send(servant, "add", {"n": 2})
    assert q.replies == [("ok", b'{"result":2}')] and q.drops == 0


def test_binary_reply_goes_out_once(servant):
    payload = encode_model(servant.spec.operations["echo"].args_model(data=b"\x01\x02"))
    q = FakeQuery(f"{servant.root}/call/echo", payload)
    servant.handle_query(q)
    assert q.done.wait(5)
    time.sleep(0.01)
    assert [kind for kind, _ in q.replies] == ["ok"] and q.drops == 0


def test_errors_reply_once(servant):
    for op, args, code in (
        ("add", {"n": 5000}, "invalid_argument"),  # validation on the requests thread
        ("add", {"n": "x"}, "invalid_argument"),
        ("fail", {"message": "boom"}, "remote_error"),
        ("add", {"n": 999}, "idl_exception"),  # TooBig (limit 500)
    ):
        q = _send(servant, op, args)
        assert len(q.replies) == 1 and q.drops == 0, (op, args)
        kind, body = q.replies[0]
        assert kind == "err" and json.loads(body)["code"] == code


def test_oneway_is_dropped_exactly_once_without_a_reply(servant):
    q = _send(servant, "poke", {"note": "hi"})
    assert q.replies == [] and q.drops == 1
    assert servant.obj.pokes == ["hi"]


def test_full_queue_answers_busy_at_once():
    with memory_system() as h:
        servant = h.serve(Counter(), "c", queue_size=1)
        slow = [FakeQuery(f"{servant.root}/call/sleep", b'{"seconds": 0.5}') for _ in range(2)]
        for q in slow:  # the first runs, the second waits in the queue (size 1)
            servant.handle_query(q)
            time.sleep(0.1)
        q = FakeQuery(f"{servant.root}/call/add", b'{"n": 1}')
        t0 = time.monotonic()
        servant.handle_query(q)
        assert time.monotonic() - t0 < 0.1  # answered on the transport thread, not queued
        assert len(q.replies) == 1 and json.loads(q.replies[0][1])["code"] == "busy"
        assert servant.stats.busy == 1
        for s in slow:
            assert s.done.wait(5) and s.replies[0][0] == "ok"
