"""``o2ca2 doctor FILE``: check a deployment as it runs and print what to fix.

Checks, in order: the files security needs (present, keys mode 0600, certificates valid), each
host's router endpoint (TCP reachable, then a Zenoh session with that host's identity), the name
server (answers ``list``), every deployed object (listed; its interface version hash equals the one
of the local IDL), and the clocks (every object reports the same start epoch, and its host's wall
clock agrees with this one). Exit status 0 when every check passed, 1 otherwise.
"""

from __future__ import annotations

import datetime as dt
import json
import os
import socket
import stat
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from o2ca2.deploy.acl import router_zid
from o2ca2.deploy.certs import CertPaths
from o2ca2.deploy.hostcheck import tcp_retries_problem
from o2ca2.deploy.loader import LoadedDeployment
from o2ca2.deploy.plan import HostNetwork, network_plan
from o2ca2.deploy.probe import Probe
from o2ca2.deploy.runconfig import system_config
from o2ca2.deploy.zenoh_config import client_config

__all__ = ["doctor"]

_CLOCK_TOLERANCE_S = 0.5


class Report:
    """Collects check results and prints them as they come."""

    def __init__(self, out: Callable[[str], None] = print) -> None:
        self.out = out
        self.failures = 0

    def ok(self, text: str) -> None:
        self.out(f"  ok    {text}")

    def fail(self, text: str, fix: str) -> None:
        self.failures += 1
        self.out(f"  FAIL  {text}\n        fix: {fix}")


def _tcp_reachable(endpoint: str, timeout: float = 1.0) -> bool:
    host, _, port = endpoint.partition("/")[2].rpartition(":")
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout):
            return True
    except OSError:
        return False


def _check_security(loaded: LoadedDeployment, report: Report) -> bool:
    security = loaded.spec.security
    if not security.enabled:
        report.ok("security off (enable it in the file for real hosts)")
        return True
    paths = CertPaths(loaded.certs_dir())
    fix = f"o2ca2 deploy certs {loaded.path}"
    files = [paths.users] if security.usrpwd else []
    if security.tls:
        files += [paths.ca] + [paths.cert(h) for h in loaded.spec.hosts]
    keys = [paths.key(h) for h in loaded.spec.hosts] if security.tls else []
    missing = [p for p in files + keys if not p.exists()]
    if missing:
        report.fail(f"missing {', '.join(str(p) for p in missing)}", fix)
        return False
    for path in [*keys, paths.users]:
        if path.exists() and stat.S_IMODE(os.stat(path).st_mode) & 0o077:
            report.fail(f"{path} is readable by others", f"chmod 600 {path}")
    if security.tls:
        from cryptography import x509

        now = dt.datetime.now(dt.UTC)
        for host in loaded.spec.hosts:
            cert = x509.load_pem_x509_certificate(paths.cert(host).read_bytes())
            if cert.not_valid_after_utc < now:
                report.fail(f"{paths.cert(host)} expired", f"{fix} --force")
    report.ok(f"security files in {paths.directory}")
    return True


def _check_router(
    loaded: LoadedDeployment, via: HostNetwork, expected: str, report: Report
) -> None:
    """Open a Zenoh session to ``via.client`` as ``via.host`` and check who answers."""
    import zenoh

    config = zenoh.Config.from_json5(json.dumps(client_config(loaded, via)))
    try:
        session = zenoh.open(config)
    except zenoh.ZError as exc:
        report.fail(
            f"router {expected}: {via.client} refuses {via.host}'s identity: {exc}",
            "check that every host has the same certs_dir (o2ca2 deploy certs)",
        )
        return
    try:
        zids = {str(z) for z in session.info.routers_zid()}
    finally:
        session.close()
    wanted = router_zid(loaded.spec.system.name, expected)
    if wanted in zids:
        report.ok(f"router {expected}: answers as {expected} (zid {wanted})")
    else:
        report.fail(
            f"router {expected}: {via.client} is another router (zid {', '.join(sorted(zids))})",
            "check the addresses and ports in the file",
        )


def _check_objects(
    loaded: LoadedDeployment, probe: Probe, listed: set[str], report: Report
) -> None:
    from o2ca2.deploy.params import import_class

    epochs: dict[str, float] = {}
    for host, obj in loaded.spec.objects():
        if obj.name not in listed and obj.scenario:
            report.ok(f"{host}/{obj.name}: a headless scenario, runs only with --headless")
            continue
        if obj.name not in listed:
            report.fail(
                f"{host}/{obj.name} is not running",
                f"o2ca2 launch {loaded.path} --host {host} (or see logs/{loaded.spec.system.name})",
            )
            continue
        try:
            desc: dict[str, Any] = probe.meta(obj.name, "describe")
        except Exception as exc:
            report.fail(f"{host}/{obj.name} does not answer describe: {exc}", "see its log file")
            continue
        epochs[obj.name] = float(desc.get("start_epoch", 0.0))
        try:
            local = import_class(obj.class_).interface  # type: ignore[attr-defined]
        except Exception as exc:
            report.fail(f"{obj.class_}: cannot import it here: {exc}", "install the project here")
            continue
        if desc.get("version_hash") != local.version_hash:
            report.fail(
                f"{obj.name}: running interface {desc.get('interface')} version"
                f" {str(desc.get('version_hash'))[:12]}, local IDL has {local.version_hash[:12]}",
                f"deploy the same revision on {host} and restart {obj.name}",
            )
        else:
            report.ok(f"{host}/{obj.name}: up, {local.name} {local.version_hash[:12]}")
        remote_host = desc.get("host")
        if remote_host and remote_host != host:
            report.fail(
                f"{obj.name} runs on {remote_host}, the file says {host}", "fix the file or restart"
            )
    if epochs and max(epochs.values()) - min(epochs.values()) > 1e-3:
        report.fail(
            "objects disagree on the clock's start epoch: "
            + ", ".join(f"{n}={e:.3f}" for n, e in sorted(epochs.items())),
            "launch every host with the same --start-epoch",
        )
    elif epochs:
        report.ok(f"every object shares start epoch {next(iter(epochs.values())):.3f}")


def _check_wall_clock(probe: Probe, listed: set[str], scale: float, report: Report) -> None:
    """Compare this host's wall clock with each object's status (uptime + start time)."""
    for name in sorted(listed):
        try:
            t0 = time.time()
            desc = probe.meta(name, "describe")
            status = probe.meta(name, "status")
            t1 = time.time()
        except Exception:
            continue
        # the remote o2ca2 clock read start_time_s + uptime_s [o2ca2 s] when it answered
        remote_clock = float(desc.get("start_time_s", 0.0)) + float(status.get("uptime_s", 0.0))
        remote_now = float(desc.get("start_epoch", 0.0)) + remote_clock / scale
        skew = remote_now - (t0 + t1) / 2
        if abs(skew) > _CLOCK_TOLERANCE_S:
            report.fail(
                f"{name}: its host's clock is {skew:+.2f} s off this one",
                "run NTP/chrony on every host",
            )
            return
    if listed:
        report.ok(f"wall clocks agree within {_CLOCK_TOLERANCE_S} s")


def doctor(
    loaded: LoadedDeployment,
    host: str | None = None,
    out: Callable[[str], None] = print,
    base_port: int | None = None,
) -> int:
    """Run every check from this machine (``host``: as that host, real addresses); 0 when fine."""
    report = Report(out)
    spec = loaded.spec
    mode = "local" if host is None else "host"
    network = network_plan(spec, mode, base_port)  # type: ignore[arg-type]
    out(f"{loaded.label}: system {spec.system.name}, {len(spec.hosts)} host(s), {mode} mode")
    secure_ok = _check_security(loaded, report)
    if host is not None and (problem := tcp_retries_problem()):
        report.fail("this host: " + problem.split(";")[0], problem.split(";")[1].strip())
    elif host is not None:
        report.ok("this host: TCP gives up on a lost peer within seconds")
    reachable = []
    for name, net in network.items():
        endpoint = net.client if name == host or host is None else net.listen[0]
        if _tcp_reachable(endpoint):
            report.ok(f"router {name}: {endpoint} reachable")
            reachable.append(name)
        else:
            start = f"o2ca2 launch {loaded.path}" + (f" --host {name}" if host else "")
            where = "; check the address and the firewall" if host else ""
            report.fail(f"router {name}: {endpoint} not reachable", f"{start}{where}")
    identity = host or (reachable[0] if reachable else None)
    if identity is None or not secure_ok or identity not in reachable:
        out(f"{report.failures} problem(s)")
        return 1
    for name in reachable:
        endpoint = network[name].client if name == identity else network[name].listen[0]
        _check_router(loaded, replace(network[identity], client=endpoint), name, report)
    try:
        probe = Probe(system_config(loaded, network[identity], time.time()))
    except Exception as exc:
        report.fail(f"cannot join as {identity}: {exc}", "check the credentials in certs_dir")
        out(f"{report.failures} problem(s)")
        return 1
    try:
        report.ok(f"joined through router {identity}")
        listed = probe.listed()
        if listed is None:
            report.fail("no name server answers", f"start it: o2ca2 launch {loaded.path}")
            listed = probe.alive()
        else:
            report.ok(f"name server answers: {len(listed)} object(s)")
        _check_objects(loaded, probe, listed, report)
        _check_wall_clock(
            probe, listed & {o.name for _, o in spec.objects()}, spec.system.time_scale, report
        )
    finally:
        probe.close()
    out("everything looks right" if not report.failures else f"{report.failures} problem(s)")
    return 0 if not report.failures else 1
