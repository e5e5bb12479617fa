"""A client written with plain zenoh-python, following docs/protocol.md only."""

from __future__ import annotations

import json
import threading
import time

import pytest
import zenoh

from o2ca2.testing import zenoh_system
from o2ca2.testing.demo import Counter

pytestmark = [pytest.mark.zenoh, pytest.mark.timeout(60)]


def _session(endpoint: str) -> zenoh.Session:
    cfg = zenoh.Config()
    cfg.insert_json5("mode", '"client"')
    cfg.insert_json5("connect/endpoints", json.dumps([endpoint]))
    cfg.insert_json5("scouting/multicast/enabled", "false")
    return zenoh.open(cfg)


def _get(s: zenoh.Session, key: str, payload: bytes = b"", attachment: bytes | None = None):
    for _ in range(100):  # an empty reply set means "not visible yet": retry (protocol §3)
        replies = list(
            s.get(
                key,
                payload=payload,
                attachment=attachment,
                timeout=2.0,
                consolidation=zenoh.ConsolidationMode.NONE,
            )
        )
        if replies:
            return replies[0]
        time.sleep(0.02)
    raise AssertionError(f"no reply on {key}")


def test_raw_zenoh_client_follows_the_protocol():
    with zenoh_system() as h:
        h.serve(Counter(), "c", period_s=0.02)
        with _session(h.endpoint) as s:
            root = "o2ca2/obj/c"
            r = _get(s, f"{root}/call/add", b'{"n": 4}')
            assert json.loads(r.ok.payload.to_bytes()) == {"result": 4}
            r = _get(s, f"{root}/call/divide", b'{"a": 7, "b": 2}')
            assert json.loads(r.ok.payload.to_bytes()) == {"result": 3.0, "remainder": 1.0}
            # binary: {"$bin": [offset, length]} into the bytes after the JSON's NUL terminator
            blob = bytes(range(256)) * 10
            r = _get(s, f"{root}/call/echo", b'{"data": {"$bin": [0, 2560]}}\x00' + blob)
            text, _, blobs = r.ok.payload.to_bytes().partition(b"\x00")
            start, length = json.loads(text)["result"]["$bin"]
            assert blobs[start : start + length] == blob
            assert r.ok.attachment is None  # (protocol 2: no attachment)
            # errors
            r = _get(s, f"{root}/call/add", b'{"n": 5000}')
            err = json.loads(r.err.payload.to_bytes())
            assert err["code"] == "invalid_argument" and err["object"] == "c"
            assert err["operation"] == "add" and "n" in err["message"]
            r = _get(s, f"{root}/call/add", b'{"n": 600}')
            err = json.loads(r.err.payload.to_bytes())
            assert err["code"] == "idl_exception" and err["exception"] == "demo::TooBig"
            assert err["fields"] == {"value": 604, "limit": 500}
            r = _get(s, f"{root}/call/fail", b'{"message": "x"}')
            err = json.loads(r.err.payload.to_bytes())
            assert err["code"] == "remote_error" and err["remote_type"] == "ValueError"
            assert "Traceback" in err["traceback"]
            r = _get(s, f"{root}/call/ad", b"{}")
            assert json.loads(r.err.payload.to_bytes())["code"] == "not_found"
            # meta-services
            d = json.loads(_get(s, f"{root}/meta/describe").ok.payload.to_bytes())
            assert d["interface"] == "demo::Counter" and d["key_prefix"] == root
            assert d["protocol"] == 2
            st = json.loads(_get(s, f"{root}/meta/status").ok.payload.to_bytes())
            assert st["state"] == "running" and st["requests"] >= 5
            # telemetry and liveliness
            got = threading.Event()
            samples = []

            def on_sample(smp: zenoh.Sample) -> None:
                samples.append(json.loads(smp.payload.to_bytes()))
                got.set()

            sub = s.declare_subscriber(f"{root}/attr/count", on_sample)
            assert got.wait(5.0)
            assert samples[-1] == {"result": 4}
            sub.undeclare()
            tokens = [str(r.ok.key_expr) for r in s.liveliness().get("o2ca2/alive/*", timeout=2)]
            assert "o2ca2/alive/c" in tokens
            # the name server, on the shared key
            r = _get(s, "o2ca2/ns/call/resolve", b'{"name": "c"}')
            assert json.loads(r.ok.payload.to_bytes())["result"]["key_prefix"] == root


def test_inline_requests_mode():
    import o2ca2
    from o2ca2.testing.demo import CounterStub, TooBig

    with zenoh_system(naming=False, inline_requests=True) as h:
        stub = h.serve_and_connect(Counter(), "c", CounterStub)
        assert stub.add(2) == 2 and stub.echo(b"\x00" * 1000) == b"\x00" * 1000
        with pytest.raises(TooBig):
            stub.add(900)
        with pytest.raises(o2ca2.CallTimeout):
            stub.sleep(0.5, timeout=0.2)
        time.sleep(0.4)
        assert stub.add(1) == 3
