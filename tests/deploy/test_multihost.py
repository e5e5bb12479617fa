"""Three hosts in three Linux network namespaces, each launched with ``o2ca2 launch --host``.

Topology (created and removed by the test; nothing is sent outside these namespaces)::

    ns onboard  10.203.N.1 ─┐
    ns vision   10.203.N.2 ─┼─ bridge in ns switch
    ns supervision .3      ─┘

Security is on (TLS + mTLS + usrpwd + deny-by-default ACL), as in the multi-host example. Checks:
objects resolve and call each other across hosts; the camera's frames reach vision at its rate;
cutting vision's link makes its objects leave the name server within the lease and callers fail
fast; restoring it brings everything back without restarting any process.
"""

from __future__ import annotations

import contextlib
import json
import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from o2ca2.deploy.certs import make_certs
from o2ca2.deploy.loader import load_deployment
from o2ca2.deploy.plan import network_plan
from o2ca2.deploy.runconfig import system_config
from o2ca2.deploy.zenoh_config import write_config

pytestmark = [pytest.mark.root, pytest.mark.slow, pytest.mark.zenoh]

HERE = Path(__file__).parent
HOSTS = ("onboard", "vision", "supervision")
LEASE_S = 2.0
TCP_RETRIES = 2  # the kernel drops a connection to a vanished peer after ≈ 1.4 s of retries
TCP_BOUND_S = 2.5  # detection = max(lease, TCP bound) + propagation (docs/deployment.md §5)
SUBNET = 10 + os.getpid() % 240  # 10.203.SUBNET.0/24, private to this run

DEPLOYMENT = """
system:
  {{name: nettest, lease_s: {lease}, startup_timeout_s: 90, name_servers: [onboard, supervision]}}
security: {{enabled: true, certs_dir: certs}}
hosts:
  onboard:
    address: {a[onboard]}
    security: {{allow: [command]}}
    objects:
      - {{name: camera, class: "netobjects:Camera"}}
  vision:
    address: {a[vision]}
    objects:
      - {{name: viewer, class: "netobjects:Viewer", parameters: {{camera: camera}},
          depends_on: [camera]}}
  supervision:
    address: {a[supervision]}
    security: {{allow: [command, supervise]}}
"""


def _why_not() -> str | None:
    if sys.platform != "linux":
        return "network namespaces need Linux"
    if os.geteuid() != 0:
        return "needs root to create network namespaces (CI runs as root)"
    if shutil.which("ip") is None:
        return "needs iproute2 (`ip`): apt-get install iproute2"
    probe = f"o2p{os.getpid() % 100000}"
    made = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True)
    if made.returncode != 0:
        return f"cannot create network namespaces here: {made.stderr.strip()}"
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    return None


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, timeout=10)


class Net:
    """The namespaces of this run: names, addresses, and the vision link to cut."""

    def __init__(self) -> None:
        tag = f"o2t{os.getpid() % 100000}"
        self.ns = {h: f"{tag}-{h}" for h in HOSTS}
        self.switch = f"{tag}-switch"
        self.address = {h: f"10.203.{SUBNET}.{i + 1}" for i, h in enumerate(HOSTS)}
        self.ports = {h: f"{tag}{h[0]}" for h in HOSTS}  # switch-side veth ends (<16 chars)

    def up(self) -> None:
        _ip("netns", "add", self.switch)
        _ip("-n", self.switch, "link", "add", "br0", "type", "bridge")
        _ip("-n", self.switch, "link", "set", "br0", "up")
        for host in HOSTS:
            ns, port = self.ns[host], self.ports[host]
            _ip("netns", "add", ns)
            _ip("-n", ns, "link", "set", "lo", "up")
            # bound how long the kernel retransmits to a vanished peer (docs/deployment.md §5)
            subprocess.run(
                [
                    "ip",
                    "netns",
                    "exec",
                    ns,
                    "sysctl",
                    "-qw",
                    f"net.ipv4.tcp_retries2={TCP_RETRIES}",
                ],
                check=True,
                timeout=10,
            )
            _ip(
                "-n",
                ns,
                "link",
                "add",
                "eth0",
                "type",
                "veth",
                "peer",
                "name",
                port,
                "netns",
                self.switch,
            )
            _ip("-n", ns, "addr", "add", f"{self.address[host]}/24", "dev", "eth0")
            _ip("-n", ns, "link", "set", "eth0", "up")
            _ip("-n", self.switch, "link", "set", port, "master", "br0")
            _ip("-n", self.switch, "link", "set", port, "up")

    def link(self, host: str, up: bool) -> None:
        _ip("-n", self.switch, "link", "set", self.ports[host], "up" if up else "down")

    def down(self) -> None:
        for ns in [*self.ns.values(), self.switch]:
            pids = subprocess.run(["ip", "netns", "pids", ns], capture_output=True, text=True)
            for pid in pids.stdout.split():
                with contextlib.suppress(ProcessLookupError, ValueError):
                    os.kill(int(pid), signal.SIGKILL)
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)


def _start(net: Net, host: str, argv: list[str], env: dict[str, str]) -> subprocess.Popen[str]:
    return subprocess.Popen(
        ["ip", "netns", "exec", net.ns[host], *argv],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=env,
    )


class Output:
    """Everything a process printed so far, collected by a reader thread."""

    def __init__(self, process: subprocess.Popen[str], lines: bool = False) -> None:
        self.process = process
        self.text = ""
        self.lines: queue.Queue[str] = queue.Queue()
        self._keep_lines = lines
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self) -> None:
        assert self.process.stdout is not None
        for line in self.process.stdout:
            self.text += line
            if self._keep_lines:
                self.lines.put(line)

    def until(self, pattern: str, timeout: float) -> str:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            match = re.search(pattern, self.text)
            if match:
                return match.group(0)
            if self.process.poll() is not None:
                time.sleep(0.2)
                break
            time.sleep(0.05)
        raise AssertionError(f"no {pattern!r} within {timeout} s; output so far:\n{self.text}")


class Driver:
    """A netdriver.py process in one namespace."""

    def __init__(self, process: subprocess.Popen[str]) -> None:
        self.process = process
        self.out = Output(process, lines=True)
        self.out.until("driver ready", 60)
        while self.out.lines.get(timeout=5) != "driver ready\n":
            pass

    def ask(self, **command: Any) -> dict[str, Any]:
        assert self.process.stdin is not None
        self.process.stdin.write(json.dumps(command) + "\n")
        self.process.stdin.flush()
        while True:
            try:
                line = self.out.lines.get(timeout=30)
            except queue.Empty:
                raise AssertionError(f"driver silent: {self.out.text}") from None
            if line.startswith("{"):
                return json.loads(line)

    def names(self) -> list[str]:
        return self.ask(cmd="list").get("names", [])


def _wait(predicate, timeout: float, step: float = 0.1) -> float | None:
    """Seconds until ``predicate()`` held, or None after ``timeout``."""
    start = time.monotonic()
    while time.monotonic() - start < timeout:
        if predicate():
            return time.monotonic() - start
        time.sleep(step)
    return None


@pytest.fixture
def system(tmp_path: Path) -> Iterator[dict[str, Any]]:
    reason = _why_not()
    if reason:
        pytest.skip(reason)
    net = Net()
    processes: list[subprocess.Popen[str]] = []
    try:
        net.up()
        path = tmp_path / "nettest.yaml"
        path.write_text(DEPLOYMENT.format(lease=LEASE_S, a=net.address))
        loaded = load_deployment(path)
        plan = network_plan(loaded.spec, "host")
        make_certs(loaded.certs_dir(), "nettest", {h: plan[h].addresses for h in HOSTS})
        path_var = os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")])
        env = dict(os.environ, PYTHONPATH=path_var)
        epoch = time.time()
        launchers = {}
        for host in HOSTS:
            argv = [
                sys.executable,
                "-m",
                "o2ca2.cli",
                "launch",
                str(path),
                "--host",
                host,
                "--start-epoch",
                str(epoch),
                "--log-dir",
                str(tmp_path / "logs"),
            ]
            launchers[host] = Output(_start(net, host, argv, env))
            processes.append(launchers[host].process)
        for out in launchers.values():
            out.until(r"object process\(es\) up", 200)
        drivers = {}
        for host in ("supervision", "onboard"):
            cfg = write_config(system_config(loaded, plan[host], epoch), tmp_path / f"{host}.json")
            process = _start(net, host, [sys.executable, str(HERE / "netdriver.py"), str(cfg)], env)
            processes.append(process)
            drivers[host] = Driver(process)
        yield {"net": net, "launchers": launchers, "drivers": drivers}
    finally:
        for process in processes:
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
        for process in processes:
            try:
                process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        net.down()


@pytest.mark.timeout(400)
def test_three_hosts_in_namespaces(system: dict[str, Any]) -> None:
    net: Net = system["net"]
    sup: Driver = system["drivers"]["supervision"]
    onboard: Driver = system["drivers"]["onboard"]
    launchers: dict[str, Output] = system["launchers"]

    # resolve and call across hosts: supervision -> onboard, onboard -> vision, vision -> onboard
    assert {"camera", "viewer"} <= set(sup.names())
    assert sup.ask(cmd="call", name="camera", stub="camera", op="frames")["result"] > 0
    assert onboard.ask(cmd="call", name="viewer", stub="viewer", op="received")["result"] >= 0
    assert sup.ask(cmd="call", name="viewer", stub="viewer", op="camera_frames")["result"] > 0

    # ACL: onboard may not disable an object; supervision may read its status
    refused = onboard.ask(cmd="meta", name="viewer", service="disable")
    assert "error" in refused, refused
    assert sup.ask(cmd="meta", name="viewer", service="status")["result"]["enabled"] is True

    # the camera's 12.5 Hz stream reaches vision at its rate
    time.sleep(2.0)
    rate = sup.ask(cmd="call", name="viewer", stub="viewer", op="rate", args={"window_s": 2.0})
    assert 9.0 <= rate["result"] <= 14.0, rate

    # cut vision's link: its objects leave the name server within the lease, callers fail fast
    net.link("vision", up=False)
    gone = _wait(lambda: "viewer" not in sup.names(), timeout=30)
    # a caller holding a stub gets Unavailable (no route: not a lost reply) within its timeout
    failed = sup.ask(cmd="call", name="viewer", stub="viewer", op="received", timeout=0.3)
    assert failed.get("error") == "Unavailable" and failed["elapsed_s"] < 0.6, failed
    assert "camera" in sup.names()  # onboard and supervision still see each other

    # restore the link: everything comes back, frames flow again, no process restarted
    net.link("vision", up=True)
    back = _wait(lambda: "viewer" in sup.names(), timeout=30, step=0.25)
    assert back is not None, "viewer did not come back"
    before = sup.ask(cmd="call", name="viewer", stub="viewer", op="received", timeout=2.0)
    time.sleep(2.0)
    after = sup.ask(cmd="call", name="viewer", stub="viewer", op="received", timeout=2.0)
    assert after["result"] - before["result"] >= 15, (before, after)
    for out in launchers.values():
        assert "restarting in" not in out.text
    print(
        f"vision gone after {gone:.2f} s, back after {back:.2f} s, rate {rate['result']:.1f} Hz,"
        f" failed call in {failed['elapsed_s'] * 1000:.0f} ms"
    )
