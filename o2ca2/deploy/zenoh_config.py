"""Zenoh configurations of a deployment: each host's router and the clients (object processes).

Configurations are plain dicts (JSON is valid JSON5); :func:`write_config` writes one with mode
0600 because, with usrpwd, it holds the host's password. Multicast scouting is always off and every
endpoint is explicit.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from o2ca2.deploy.acl import AclKeys, acl_section, router_zid
from o2ca2.deploy.certs import CertPaths, read_passwords
from o2ca2.deploy.loader import LoadedDeployment
from o2ca2.deploy.plan import HostNetwork
from o2ca2.errors import ConfigError

__all__ = ["client_config", "redact", "router_config", "write_config"]

_SECRET_KEYS = {"password"}


TELEMETRY_QUEUE_BATCHES = 16
"""Batches (64 KB each) of every link's low-priority transmit queue. Telemetry is published on
it with drop-if-congested; Zenoh's default of 2 batches (128 KB) cannot hold the two camera
frames of one camera tick (331 KB colour + 110 KB mono), so a frame was dropped now and then
(a missed localization frame restarts its velocity filter). 16 (1 MB) is Zenoh's maximum."""


def _base(mode: str, lease_s: float) -> dict[str, Any]:
    tx = {
        "lease": int(lease_s * 1000),
        "queue": {"size": {"data_low": TELEMETRY_QUEUE_BATCHES}},
    }
    return {
        "mode": mode,
        "scouting": {"multicast": {"enabled": False}},
        "transport": {"link": {"tx": tx}},
    }


def _security(
    loaded: LoadedDeployment, host: str, transport: dict[str, Any], listener: bool
) -> None:
    """Add TLS / mTLS / usrpwd settings of ``host`` to a config's ``transport`` section."""
    security = loaded.spec.security
    paths = CertPaths(loaded.certs_dir())
    needed = [paths.ca, paths.cert(host), paths.key(host)] if security.tls else []
    if security.usrpwd:
        needed.append(paths.users)
    missing = [str(p) for p in needed if not p.exists()]
    if missing:
        raise ConfigError(
            f"{loaded.label}: security is enabled but {', '.join(missing)} is missing;"
            f" run `o2ca2 deploy certs {loaded.path}`"
        )
    if security.tls:
        tls: dict[str, Any] = {"root_ca_certificate": str(paths.ca)}
        if listener:
            tls["listen_private_key"] = str(paths.key(host))
            tls["listen_certificate"] = str(paths.cert(host))
        if security.mtls:
            tls["enable_mtls"] = True
            tls["connect_private_key"] = str(paths.key(host))
            tls["connect_certificate"] = str(paths.cert(host))
        transport["link"]["tls"] = tls
        transport["link"]["protocols"] = ["tls"]
    if security.usrpwd:
        passwords = read_passwords(paths.users)
        if host not in passwords:
            raise ConfigError(
                f"{paths.users}: no password for host {host!r}; run `o2ca2 deploy certs"
                f" {loaded.path}`"
            )
        usrpwd: dict[str, Any] = {"user": host, "password": passwords[host]}
        if listener:
            usrpwd["dictionary_file"] = str(paths.users)
        transport["auth"] = {"usrpwd": usrpwd}


def router_config(
    loaded: LoadedDeployment, network: HostNetwork, acl_keys: AclKeys | None = None
) -> dict[str, Any]:
    """The router configuration of ``network.host``."""
    spec = loaded.spec
    config = _base("router", spec.system.lease_s)
    config["id"] = router_zid(spec.system.name, network.host)
    config["metadata"] = {"name": network.host}
    config["listen"] = {"endpoints": list(network.listen)}
    config["connect"] = {"endpoints": list(network.connect)}
    if spec.security.enabled:
        _security(loaded, network.host, config["transport"], listener=True)
        if spec.security.acl:
            if not (spec.security.usrpwd or (spec.security.tls and spec.security.mtls)):
                raise ConfigError(
                    f"{loaded.label}: security.acl needs usrpwd or mtls to identify hosts"
                )
            config["access_control"] = acl_section(spec, acl_keys)
    return config


def client_config(loaded: LoadedDeployment, network: HostNetwork) -> dict[str, Any]:
    """The configuration of every object process on ``network.host`` (a client of its router)."""
    config = _base("client", loaded.spec.system.lease_s)
    config["connect"] = {"endpoints": [network.client]}
    if loaded.spec.security.enabled:
        _security(loaded, network.host, config["transport"], listener=False)
    return config


def redact(config: Any) -> Any:
    """A copy of ``config`` with every secret replaced by ``"***"`` (for printing and logs)."""
    if isinstance(config, dict):
        return {k: "***" if k in _SECRET_KEYS else redact(v) for k, v in config.items()}
    if isinstance(config, list):
        return [redact(v) for v in config]
    return config


def write_config(config: dict[str, Any], path: Path) -> Path:
    """Write ``config`` as JSON5 (plain JSON) to ``path`` with mode 0600."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.unlink(missing_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "w") as out:
        json.dump(config, out, indent=2)
        out.write("\n")
    return path
