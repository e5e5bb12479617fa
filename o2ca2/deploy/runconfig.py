"""What each launched process is given: its ``SystemConfig`` and, for object hosts, its objects.

The Zenoh part of a host's client configuration (:func:`o2ca2.deploy.zenoh_config.client_config`)
is translated into ``o2ca2.config.ZenohConfig`` fields plus ``extra`` key-path insertions (TLS,
usrpwd), so the runtime opens exactly the session the deployment describes. Files holding these
configurations contain the host's password when usrpwd is on: they are written with mode 0600 into
the launcher's private run directory.
"""

from __future__ import annotations

from typing import Any

from o2ca2.deploy.loader import LoadedDeployment
from o2ca2.deploy.plan import HostNetwork, ProcessGroup
from o2ca2.deploy.zenoh_config import client_config

__all__ = ["host_process_config", "system_config"]


def _flatten(prefix: str, value: Any, out: dict[str, Any]) -> None:
    if isinstance(value, dict):
        for key, item in value.items():
            _flatten(f"{prefix}/{key}" if prefix else key, item, out)
    else:
        out[prefix] = value


def system_config(
    loaded: LoadedDeployment, network: HostNetwork, start_epoch: float, prefix: str = "o2ca2"
) -> dict[str, Any]:
    """The ``SystemConfig`` (as a dict) of a process on ``network.host``: a client of its router."""
    spec = loaded.spec
    zenoh = client_config(loaded, network)
    extra: dict[str, Any] = {}
    _flatten("transport", {k: v for k, v in zenoh["transport"].items() if k != "link"}, extra)
    link = dict(zenoh["transport"]["link"])
    link.pop("tx", None)
    _flatten("transport/link", link, extra)
    return {
        "transport": "zenoh",
        "prefix": prefix,
        "host": network.host,
        "zenoh": {
            "mode": "client",
            "connect": list(zenoh["connect"]["endpoints"]),
            "listen": [],
            "multicast_scouting": False,
            "lease_ms": int(spec.system.lease_s * 1000),
            "extra": extra,
        },
        "time_scale": spec.system.time_scale,
        "start_epoch": start_epoch,
    }


def host_process_config(group: ProcessGroup, system: dict[str, Any]) -> dict[str, Any]:
    """The ``--config`` JSON of ``python -m o2ca2.runtime.host`` for one process group."""
    return {
        "system": system,
        "objects": [
            {
                "name": obj.name,
                "class": obj.class_,
                "params": obj.parameters,
                "period_s": obj.period,
                "priority": obj.priority,
            }
            for obj in group.objects
        ],
    }
