"""Security generated from a deployment, on loopback: TLS + mTLS + usrpwd + deny-by-default ACL.

Three host routers (onboard, vision, supervision) run as processes with the generated configs; a
plain-Zenoh stand-in for ``thruster_x1`` answers behind the onboard router. The vision identity may
read the thruster's status but not command it; the supervision identity may do both.
"""

from __future__ import annotations

import copy
import os
import select
import socket
import stat
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import zenoh

from o2ca2.deploy.certs import CertPaths, make_certs
from o2ca2.deploy.loader import LoadedDeployment, load_deployment
from o2ca2.deploy.plan import network_plan
from o2ca2.deploy.zenoh_config import client_config, redact, router_config, write_config

pytestmark = pytest.mark.zenoh

SERVANT = str(Path(__file__).with_name("fake_servant.py"))
SET_POINT = "o2ca2/obj/thruster_x1/call/set_velocity"
STATUS = "o2ca2/obj/thruster_x1/meta/status"
ENABLE = "o2ca2/obj/thruster_x1/meta/enable"
TRACKER_DISABLE = "o2ca2/obj/tracker/meta/disable"
TRACKER_STATUS = "o2ca2/obj/tracker/meta/status"

DEPLOYMENT = """
system: {{name: sectest, lease_s: 2}}
security: {{enabled: true, certs_dir: certs}}
hosts:
  onboard:
    local_port: {0}
    security: {{allow: [command]}}
    objects:
      - {{name: thruster_x1, class: "objects.actuators.thruster:Thruster"}}
  vision:
    local_port: {1}
    objects:
      - {{name: tracker, class: "objects.sensors.target_tracking.service:TargetTrackingObject"}}
  supervision:
    local_port: {2}
    security: {{allow: [command, supervise]}}
"""


def _free_ports(count: int) -> list[int]:
    ports: set[int] = set()
    while len(ports) < count:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            ports.add(s.getsockname()[1])
    return sorted(ports)


def _wait_line(process: subprocess.Popen[bytes], text: str, timeout: float = 15.0) -> str:
    assert process.stdout is not None
    deadline = time.monotonic() + timeout
    seen = []
    while time.monotonic() < deadline:
        ready, _, _ = select.select([process.stdout], [], [], 0.1)
        if ready:
            line = process.stdout.readline().decode()
            seen.append(line)
            if text in line:
                return line
            if not line and process.poll() is not None:
                break
    raise AssertionError(f"no {text!r} within {timeout} s; output: {''.join(seen)!r}")


class Secured:
    """The running secured system of this module."""

    def __init__(self, loaded: LoadedDeployment, tmp: Path) -> None:
        self.loaded = loaded
        self.tmp = tmp
        self.network = network_plan(loaded.spec, "local")
        self.processes: list[subprocess.Popen[bytes]] = []

    def client(self, host: str) -> dict[str, Any]:
        return client_config(self.loaded, self.network[host])

    def open(self, config: dict[str, Any]) -> zenoh.Session:
        path = write_config(config, self.tmp / f"c{time.monotonic_ns()}.json5")
        return zenoh.open(zenoh.Config.from_file(str(path)))


@pytest.fixture(scope="module")
def secured(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Secured]:
    tmp = tmp_path_factory.mktemp("secured")
    (tmp / "uris.yaml").write_text(DEPLOYMENT.format(*_free_ports(3)))
    system = Secured(load_deployment(tmp / "uris.yaml"), tmp)
    make_certs(
        system.loaded.certs_dir(), "sectest", {h: n.addresses for h, n in system.network.items()}
    )
    try:
        for host, net in system.network.items():
            path = write_config(router_config(system.loaded, net), tmp / f"{host}-router.json5")
            router = subprocess.Popen(
                [sys.executable, "-m", "o2ca2.deploy.router_process", str(path)],
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
            )
            system.processes.append(router)
            _wait_line(router, "up:")
        for host, name in (("onboard", "thruster_x1"), ("vision", "tracker")):
            servant_cfg = write_config(system.client(host), tmp / f"{host}-client.json5")
            servant = subprocess.Popen(
                [sys.executable, SERVANT, str(servant_cfg), name],
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
            )
            system.processes.append(servant)
            _wait_line(servant, "ready")
        time.sleep(0.5)  # declarations propagate across the router mesh
        yield system
    finally:
        for process in reversed(system.processes):
            process.terminate()
            try:
                process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def _call(session: zenoh.Session, key: str, attempts: int = 5) -> list[str]:
    """Replies to a query on ``key`` (retried a little: a fresh session may not know routes yet)."""
    replies: list[str] = []
    for _ in range(attempts):
        replies = [
            r.ok.payload.to_string() if r.ok is not None else "error"
            for r in session.get(key, timeout=1.0, consolidation=zenoh.ConsolidationMode.NONE)
        ]
        if replies:
            return replies
        time.sleep(0.1)
    return replies


@pytest.mark.timeout(60)
def test_supervision_identity_may_command_and_supervise(secured: Secured) -> None:
    with secured.open(secured.client("supervision")) as session:
        assert _call(session, SET_POINT) == ["ok"]
        assert _call(session, ENABLE) == ["ok"]
        assert _call(session, TRACKER_DISABLE) == ["ok"]


@pytest.mark.timeout(60)
def test_vision_identity_reads_but_cannot_command(secured: Secured) -> None:
    with secured.open(secured.client("vision")) as session:
        assert _call(session, STATUS) == ["ok"]
        assert _call(session, SET_POINT, attempts=2) == []
        assert _call(session, ENABLE, attempts=2) == []


@pytest.mark.timeout(60)
def test_onboard_runs_its_own_objects_but_cannot_supervise_others(secured: Secured) -> None:
    with secured.open(secured.client("onboard")) as session:
        assert _call(session, SET_POINT) == ["ok"]
        assert _call(session, ENABLE) == ["ok"]  # its own thruster
        assert _call(session, TRACKER_STATUS) == ["ok"]
        assert _call(session, TRACKER_DISABLE, attempts=2) == []  # vision's object


@pytest.mark.timeout(60)
def test_client_without_credentials_or_with_wrong_password_cannot_join(secured: Secured) -> None:
    anonymous = secured.client("vision")
    del anonymous["transport"]["auth"]
    wrong = copy.deepcopy(secured.client("vision"))
    wrong["transport"]["auth"]["usrpwd"]["password"] = "not-the-password"
    no_cert = copy.deepcopy(secured.client("vision"))
    for key in ("enable_mtls", "connect_private_key", "connect_certificate"):
        del no_cert["transport"]["link"]["tls"][key]
    for config in (anonymous, wrong, no_cert):
        config["connect"]["exit_on_failure"] = True
        with pytest.raises(zenoh.ZError):
            secured.open(config).close()


@pytest.mark.timeout(60)
def test_plain_tcp_to_tls_endpoint_fails(secured: Secured) -> None:
    config = secured.client("vision")
    endpoint = config["connect"]["endpoints"][0]
    config["connect"]["endpoints"] = [endpoint.replace("tls/", "tcp/")]
    del config["transport"]["link"]["tls"]
    del config["transport"]["link"]["protocols"]
    with pytest.raises(zenoh.ZError):
        secured.open(config).close()


@pytest.mark.timeout(30)
def test_keys_are_private_and_secrets_redacted(secured: Secured) -> None:
    paths = CertPaths(secured.loaded.certs_dir())
    for path in (paths.ca_key, paths.key("vision"), paths.users):
        assert stat.S_IMODE(os.stat(path).st_mode) == 0o600
    config = secured.client("vision")
    password = config["transport"]["auth"]["usrpwd"]["password"]
    assert password not in repr(redact(config))
    assert password not in repr(redact(router_config(secured.loaded, secured.network["vision"])))
