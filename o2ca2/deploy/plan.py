"""From a deployment to a start plan: processes, their start order and every Zenoh endpoint.

A *process group* is the set of objects that share one process (``group:`` in the file; by default
each object is its own group). Groups start in dependency order (``depends_on``), stable in file
order; they stop in the reverse order.

Two network modes:

* **local** (``o2ca2 launch FILE``): every host is simulated on this machine. Each host's router
  listens on ``127.0.0.1:<local_port>`` (default: the host's ``port`` plus its index in the file)
  and the routers mesh over loopback.
* **host** (``o2ca2 launch FILE --host NAME``): the real computers. Each router listens on its
  ``listen`` endpoints (default ``<proto>/<address>:<port>``) and connects to the routers of the
  hosts listed before it in the file (every router retries for ever, so start order does not
  matter).

Objects are always Zenoh *clients* of their own host's router (see the zenoh notes: 1.10 routers do
not relay between peers).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Literal

from o2ca2.deploy.schema import Deployment, ObjectSpec, RestartPolicy
from o2ca2.errors import ConfigError

__all__ = [
    "HostNetwork",
    "ProcessGroup",
    "dependencies",
    "dependency_order",
    "network_plan",
    "process_groups",
]

Mode = Literal["local", "host"]


@dataclass(frozen=True)
class ProcessGroup:
    """Objects sharing one process on one host; ``depends_on`` names other groups."""

    name: str
    host: str
    objects: tuple[ObjectSpec, ...]
    depends_on: tuple[str, ...]
    restart: RestartPolicy

    @property
    def label(self) -> str:
        """``host/name``: the prefix of this process's log lines."""
        return f"{self.host}/{self.name}"


@dataclass(frozen=True)
class HostNetwork:
    """The Zenoh endpoints of one host in one network mode."""

    host: str
    listen: tuple[str, ...]  # the router's listen endpoints
    connect: tuple[str, ...]  # the router's connect endpoints (other hosts' routers)
    client: str  # the endpoint this host's object processes connect to
    addresses: tuple[str, ...] = field(default=())  # IPs that must appear in the host certificate


def dependencies(obj: ObjectSpec) -> list[str]:
    """``depends_on`` plus every object a parameter connects to (``{"$connect": name, ...}``)."""
    connected = [
        value["$connect"]
        for value in obj.parameters.values()
        if isinstance(value, dict) and isinstance(value.get("$connect"), str)
    ]
    return list(dict.fromkeys([*obj.depends_on, *connected]))


def process_groups(spec: Deployment) -> list[ProcessGroup]:
    """Every process group, in file order of its first object; a group must stay on one host."""
    members: dict[str, list[ObjectSpec]] = {}
    hosts: dict[str, str] = {}
    for host, obj in spec.objects():
        group = obj.group or obj.name
        if group in hosts and hosts[group] != host:
            raise ConfigError(
                f"hosts.{host}: object {obj.name!r} is in group {group!r},"
                f" which is on {hosts[group]}"
                " (a process group cannot span hosts)"
            )
        hosts[group] = host
        members.setdefault(group, []).append(obj)
    group_of = {obj.name: obj.group or obj.name for _, obj in spec.objects()}
    groups = []
    for name, objs in members.items():
        deps = dict.fromkeys(
            group_of[d] for o in objs for d in dependencies(o) if group_of.get(d, name) != name
        )
        restart = next((o.restart for o in objs if o.restart is not None), spec.system.restart)
        groups.append(ProcessGroup(name, hosts[name], tuple(objs), tuple(deps), restart))
    return groups


def dependency_order(spec: Deployment, only: Iterable[str] | None = None) -> list[ProcessGroup]:
    """Process groups in start order; ``only`` keeps those objects' groups and their dependencies.

    Raises ConfigError naming the cycle when the dependencies have one.
    """
    groups = {g.name: g for g in process_groups(spec)}
    wanted = list(groups)
    if only is not None:
        group_of = {obj.name: obj.group or obj.name for _, obj in spec.objects()}
        wanted = []
        for name in only:
            if name not in group_of:
                raise ConfigError(
                    f"--only: unknown object {name!r}, expected one of {sorted(group_of)}"
                )
            wanted.append(group_of[name])
    order: list[ProcessGroup] = []
    state: dict[str, str] = {}  # "visiting" | "done"

    def visit(name: str, path: list[str]) -> None:
        if state.get(name) == "done":
            return
        if state.get(name) == "visiting":
            cycle = [*path[path.index(name) :], name]
            raise ConfigError(f"dependency cycle: {' -> '.join(cycle)} (each depends on the next)")
        state[name] = "visiting"
        for dep in groups[name].depends_on:
            visit(dep, [*path, name])
        state[name] = "done"
        order.append(groups[name])

    for name in groups:  # detect cycles everywhere, not only among the wanted groups
        visit(name, [])
    if only is None:
        return order
    keep: set[str] = set()
    stack = list(wanted)
    while stack:
        name = stack.pop()
        if name not in keep:
            keep.add(name)
            stack.extend(groups[name].depends_on)
    return [g for g in order if g.name in keep]


def _client_endpoint(listen: str) -> str:
    proto, _, rest = listen.partition("/")
    host, _, port = rest.rpartition(":")
    if host in ("0.0.0.0", "[::]", "::"):
        host = "127.0.0.1"
    return f"{proto}/{host}:{port}"


def _reachable(listen: str, address: str) -> str:
    """The endpoint other hosts use to reach a router listening on ``listen``."""
    proto, _, rest = listen.partition("/")
    host, _, port = rest.rpartition(":")
    if host in ("0.0.0.0", "[::]", "::"):
        host = address
    return f"{proto}/{host}:{port}"


def _address_of(endpoint: str) -> str:
    host = endpoint.partition("/")[2].rpartition(":")[0]
    return host.strip("[]")


def network_plan(
    spec: Deployment, mode: Mode, base_port: int | None = None
) -> dict[str, HostNetwork]:
    """The endpoints of every host in ``mode`` (``local``: all on loopback; ``host``: real IPs).

    ``base_port`` (local mode) puts the routers on ``base_port + index`` whatever the file says.
    """
    proto = "tls" if spec.security.enabled and spec.security.tls else "tcp"
    listens: dict[str, list[str]] = {}
    for index, (name, host) in enumerate(spec.hosts.items()):
        if mode == "local":
            if base_port is not None:
                port = base_port + index
            elif host.local_port is not None:
                port = host.local_port
            else:
                port = host.port + index
            listens[name] = [f"{proto}/127.0.0.1:{port}"]
        else:
            listens[name] = list(host.listen or [f"{proto}/{host.address}:{host.port}"])
    reach = {name: _reachable(listens[name][0], spec.hosts[name].address) for name in listens}
    plan: dict[str, HostNetwork] = {}
    names = list(spec.hosts)
    for index, name in enumerate(names):
        host = spec.hosts[name]
        if mode == "host" and host.connect is not None:
            connect = list(host.connect)
        else:
            connect = [reach[other] for other in names[:index]]
        addresses = dict.fromkeys(["127.0.0.1", *(_address_of(e) for e in listens[name])])
        if mode == "host":
            addresses[host.address] = None
        addresses.pop("0.0.0.0", None)
        addresses.pop("::", None)
        plan[name] = HostNetwork(
            name,
            tuple(listens[name]),
            tuple(connect),
            _client_endpoint(listens[name][0]),
            tuple(addresses),
        )
    return plan
