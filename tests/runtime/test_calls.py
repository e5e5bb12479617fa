"""Calls through stubs: in-process (direct) and in-memory (through the codec)."""

from __future__ import annotations

import contextlib
import threading
import time

import pytest

import o2ca2
from o2ca2.testing import memory_system
from o2ca2.testing.demo import Counter, CounterStub, TooBig

pytestmark = pytest.mark.timeout(30)


@pytest.fixture(params=["local", "memory"])
def stub(request):
    with memory_system() as h:
        h.serve(Counter(), "c")
        system = h.server if request.param == "local" else h.client
        yield system.connect("c", CounterStub)


def test_round_trip(stub):
    assert stub.add(3) == 3
    assert stub.add(-1) == 2
    assert stub.count == 2
    assert stub.divide(7.0, 2.0) == (3.0, 1.0)
    assert stub.echo(bytes(range(256))) == bytes(range(256))
    assert stub.hello("uris") == "hello uris"
    stub.gain = 2.5
    assert stub.gain == 2.5
    stub.reset()
    assert stub.count == 0


def test_declared_exception_arrives_as_its_class(stub):
    with pytest.raises(TooBig) as info:
        stub.add(900)
    assert info.value.value == 900 and info.value.limit == 500


def test_undeclared_exception_is_remote_error_with_traceback(stub):
    with pytest.raises(o2ca2.RemoteError) as info:
        stub.fail("boom")
    err = info.value
    assert err.object_name == "c" and err.operation == "fail"
    assert err.remote_type == "ValueError"
    assert "boom" in str(err) and "Traceback" in err.remote_traceback
    assert stub.add(1) == 1  # still serving


def test_invalid_argument_names_field(stub):
    with pytest.raises(o2ca2.InvalidArgument, match=r"c\.add: n: .*less than or equal to 1000"):
        stub.add(5000)
    with pytest.raises(o2ca2.InvalidArgument, match="n:"):
        stub.add("seven")


def test_oneway_returns_at_once(stub):
    t0 = time.perf_counter()
    assert stub.poke("hi") is None
    assert time.perf_counter() - t0 < 0.25


def test_timeout_fires():
    with memory_system() as h:
        h.serve(Counter(), "c")
        for system in (h.client, h.server):
            stub = system.connect("c", CounterStub)
            with pytest.raises(o2ca2.CallTimeout, match=r"c\.add: "):
                # the remote sleep holds the lock, so the local call times out on the lock
                threading.Thread(target=_quiet, args=(stub.sleep, 0.6)).start()
                time.sleep(0.05)
                stub.add(1, timeout=0.2)
            time.sleep(0.7)


def _quiet(fn, *args):
    with contextlib.suppress(o2ca2.CallError):
        fn(*args)


def test_busy_when_queue_full():
    with memory_system() as h:
        h.serve(Counter(), "c", queue_size=1)
        stub = h.connect("c", CounterStub)
        threads = [threading.Thread(target=_quiet, args=(stub.sleep, 0.6)) for _ in range(2)]
        for t in threads:  # the first runs, the second waits in the queue (size 1)
            t.start()
            time.sleep(0.15)
        with pytest.raises(o2ca2.Busy, match=r"c\.add: request queue full"):
            stub.add(1)
        for t in threads:
            t.join()
        assert stub.add(1) == 1


def test_disabled_object():
    with memory_system() as h:
        handle = h.serve(Counter(), "c", period_s=0.01)
        stub = h.connect("c", CounterStub)
        h.client.meta("c", "disable")
        time.sleep(0.05)  # a step that had already started may still finish
        steps = handle.status().steps
        with pytest.raises(o2ca2.Disabled, match=r"c\.add: object is disabled"):
            stub.add(1)
        assert stub.hello("x") == "hello x"  # allowed when disabled
        assert stub.count == 0  # getters are always allowed
        time.sleep(0.1)
        assert handle.status().steps == steps  # no step while disabled
        assert handle.status().enabled is False
        h.client.meta("c", "enable")
        assert stub.add(1) == 1


def test_stopped_object():
    with memory_system() as h:
        handle = h.serve(Counter(), "c")
        local = h.server.connect("c", CounterStub)
        remote = h.client.connect("c", CounterStub)
        assert handle.stop(2.0) is True
        assert handle.state == "stopped"
        with pytest.raises(o2ca2.Stopped):
            local.add(1)
        with pytest.raises(o2ca2.Unavailable, match=r"c\.add: not reachable"):
            remote.add(1, timeout=0.2)


def test_not_found_suggests_names():
    with memory_system() as h:
        h.serve(Counter(), "counter")
        with pytest.raises(o2ca2.NotFound, match="did you mean counter"):
            h.client.connect("countr", CounterStub, timeout_s=0.2)


def test_name_taken():
    with memory_system() as h:
        h.serve(Counter(), "c")
        with pytest.raises(o2ca2.NameTaken):
            h.client.serve(Counter(), "c")
        with pytest.raises(o2ca2.NameTaken):
            h.server.serve(Counter(), "c")


def test_interface_mismatch():
    from naming_server import NamingServerStub

    with memory_system() as h:
        h.serve(Counter(), "c")
        with pytest.raises(o2ca2.InterfaceMismatch, match="is a demo::Counter"):
            h.client.connect("c", NamingServerStub)
        with pytest.raises(o2ca2.InterfaceMismatch):
            h.server.connect("c", NamingServerStub)


def test_protocol_version_mismatch():
    from o2ca2.client.connect import check_interface

    with memory_system() as h:
        servant = h.serve(Counter(), "c")
        desc = servant.describe().model_dump()
        assert desc["protocol"] == 2
        check_interface("c", desc, CounterStub.interface)
        desc.pop("protocol")  # an object of an o2ca2 before protocol versions
        with pytest.raises(o2ca2.InterfaceMismatch, match="speaks o2ca2 protocol 1, this client 2"):
            check_interface("c", desc, CounterStub.interface)


def test_meta_services():
    with memory_system() as h:
        h.serve(Counter(), "c")
        stub = h.connect("c", CounterStub)
        stub.add(1)
        d = o2ca2.Description.model_validate(h.client.meta("c", "describe"))
        assert (
            d.interface == "demo::Counter" and d.version_hash == CounterStub.interface.version_hash
        )
        assert d.pid > 0 and d.key_prefix == "o2ca2/obj/c" and "add" in d.operations
        s = o2ca2.Status.model_validate(h.client.meta("c", "status"))
        assert s.state == "running" and s.requests >= 1 and s.request_latency.count >= 1
        h.client.meta("c", "shutdown")
        deadline = time.monotonic() + 2
        while h.server.local_servant("c") is not None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert h.server.local_servant("c") is None


def test_facade_serve_and_connect():
    with o2ca2.init() as system:
        with o2ca2.serve(Counter(), name="c") as handle:
            stub = o2ca2.connect("c", CounterStub)
            assert stub.add(2) == 2
            assert o2ca2.meta("c", "status")["requests"] == 1
        assert handle.stopped
    assert system.closed


def test_replaced_object_with_another_version_answers_mismatch():
    import dataclasses

    from o2ca2.testing.demo import COUNTER

    class NewerCounter(Counter):
        interface = dataclasses.replace(COUNTER, version_hash="ffff0000ffff0000")

    with memory_system() as h:
        old = h.serve(Counter(), "c")
        stub = h.connect("c", CounterStub)
        assert stub.add(1) == 1
        old.stop()
        h.serve(NewerCounter(), "c")
        with pytest.raises(o2ca2.InterfaceMismatch, match=r"c\.add: caller has demo::Counter"):
            stub.add(1)


class _BadReturns(Counter):
    """Returns values that do not fit the reply models (a bug in an object)."""

    def add(self, n: int) -> int:
        return "many"  # type: ignore[return-value]

    def divide(self, a: float, b: float) -> tuple[float, float]:
        return a / b  # type: ignore[return-value]


@pytest.mark.parametrize("where", ["local", "memory"])
def test_bad_return_values_are_remote_errors(where):
    with memory_system() as h:
        h.serve(_BadReturns(), "c")
        stub = (h.server if where == "local" else h.client).connect("c", CounterStub)
        with pytest.raises(o2ca2.RemoteError, match=r"c\.add: add\(\) returned a bad value"):
            stub.add(1)
        with pytest.raises(o2ca2.RemoteError, match=r"divide\(\) must return a tuple of 2"):
            stub.divide(1.0, 2.0)
        assert stub.echo(b"ok") == b"ok"  # the object keeps serving
