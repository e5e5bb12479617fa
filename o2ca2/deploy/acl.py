"""Zenoh access control generated from a deployment: deny by default, roles per host.

Every host identity (its user name with usrpwd, its certificate common name with mTLS) may declare,
publish, query and answer anywhere under the system's key space. Deny rules, which win over the
allow rule in Zenoh, then take away:

* from hosts without the ``supervise`` role: queries on the lifecycle and supervision operations
  (enable, disable, shutdown, teleoperation) of every object of the *other* hosts and of the name
  servers — a host still runs its own objects (onboard's controllers enable its thrusters);
* from hosts without the ``command`` role: queries on any operation of an actuator object (see
  :func:`actuator_objects`) — they may still read its status meta-services.

The key patterns come from docs/protocol.md and are parameters (:class:`AclKeys`), so a change of
the key scheme is a change of constants, not of this logic. Rules are enforced on ingress at every
router, so a query is stopped at the first router it enters. Routers know each other by their fixed
Zenoh id (:func:`router_zid`) and, with mTLS, their certificate: a router may not learn the user
name of a router it connected to, so inter-router links are identified that way and carry the allow
rule only (the deny rules already applied where the traffic entered)."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from typing import Any

from o2ca2.deploy.schema import Deployment

__all__ = ["AclKeys", "acl_section", "actuator_objects", "router_zid"]

_ALL_MESSAGES = [
    "put",
    "delete",
    "declare_subscriber",
    "query",
    "reply",
    "declare_queryable",
    "liveliness_token",
    "liveliness_query",
    "declare_liveliness_subscriber",
]


@dataclass(frozen=True)
class AclKeys:
    """Key-expression patterns the ACL is built from (``{name}`` stands for an object name)."""

    everything: str = "o2ca2/**"
    supervise: tuple[str, ...] = (
        "o2ca2/obj/{name}/meta/enable",
        "o2ca2/obj/{name}/meta/disable",
        "o2ca2/obj/{name}/meta/shutdown",
        "o2ca2/obj/{name}/call/enable$*",
        "o2ca2/obj/{name}/call/disable$*",
        "o2ca2/obj/{name}/call/shutdown",
        "o2ca2/obj/{name}/call/$*teleop$*",
    )
    name_servers: str = "naming$*"  # object names of the name server and its replicas
    name_server_alias: tuple[str, ...] = (  # the key every name-server replica also answers on
        "o2ca2/ns/meta/enable",
        "o2ca2/ns/meta/disable",
        "o2ca2/ns/meta/shutdown",
    )
    actuator_operations: str = "o2ca2/obj/{name}/call/**"


def actuator_objects(spec: Deployment) -> list[str]:
    """Objects that move the robot: ``actuator: true``, or by default classes in an ``actuators``
    package and motor-driver devices."""

    def is_actuator(class_path: str, flag: bool | None) -> bool:
        if flag is not None:
            return flag
        module, _, name = class_path.partition(":")
        return "actuators" in module.split(".") or "MotorDriver" in name

    return [obj.name for _, obj in spec.objects() if is_actuator(obj.class_, obj.actuator)]


def _supervise_keys(spec: Deployment, host: str, keys: AclKeys) -> list[str]:
    """Lifecycle keys ``host`` may not query: other hosts' objects and the name servers."""
    others = [obj.name for h, obj in spec.objects() if h != host]
    names = [*others, keys.name_servers]
    return [k.format(name=n) for n in names for k in keys.supervise] + list(keys.name_server_alias)


def router_zid(system: str, host: str) -> str:
    """The fixed Zenoh id of ``host``'s router (hex, no leading zero), so ACLs can name routers."""
    return "a" + hashlib.sha256(f"{system}/{host}".encode()).hexdigest()[:15]


def _router_subject(spec: Deployment, host: str) -> dict[str, Any]:
    subject: dict[str, Any] = {"id": f"router_{host}", "zids": [router_zid(spec.system.name, host)]}
    if spec.security.tls and spec.security.mtls:
        subject["cert_common_names"] = [host]
    return subject


def _subject(spec: Deployment, host: str) -> dict[str, Any]:
    subject: dict[str, Any] = {"id": f"host_{host}"}
    if spec.security.usrpwd:
        subject["usernames"] = [host]
    if spec.security.tls and spec.security.mtls:
        subject["cert_common_names"] = [host]
    return subject


def acl_section(spec: Deployment, keys: AclKeys | None = None) -> dict[str, Any]:
    """The ``access_control`` section of every router of ``spec`` (same on every host)."""
    keys = keys or AclKeys()
    hosts = list(spec.hosts)
    rules: list[dict[str, Any]] = [
        {
            "id": "allow_system",
            "permission": "allow",
            "flows": ["ingress", "egress"],
            "messages": _ALL_MESSAGES,
            "key_exprs": [keys.everything],
        },
    ]
    policies: list[dict[str, Any]] = []
    for host in hosts:
        if "supervise" in spec.hosts[host].security.allow:
            continue
        rules.append(
            {
                "id": f"deny_supervise_{host}",
                "permission": "deny",
                "flows": ["ingress"],
                "messages": ["query"],
                "key_exprs": _supervise_keys(spec, host, keys),
            }
        )
        policies.append({"rules": [f"deny_supervise_{host}"], "subjects": [f"host_{host}"]})
    actuators = [keys.actuator_operations.format(name=n) for n in actuator_objects(spec)]
    if actuators:
        rules.append(
            {
                "id": "deny_command",
                "permission": "deny",
                "flows": ["ingress"],
                "messages": ["query"],
                "key_exprs": actuators,
            }
        )
    everyone = [f"host_{h}" for h in hosts] + [f"router_{h}" for h in hosts]
    policies.insert(0, {"rules": ["allow_system"], "subjects": everyone})
    no_command = [f"host_{h}" for h in hosts if "command" not in spec.hosts[h].security.allow]
    if actuators and no_command:
        policies.append({"rules": ["deny_command"], "subjects": no_command})
    return {
        "enabled": True,
        "default_permission": "deny",
        "rules": rules,
        "subjects": [_subject(spec, h) for h in hosts] + [_router_subject(spec, h) for h in hosts],
        "policies": policies,
    }
