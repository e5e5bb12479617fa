"""The deployment file's schema: a system, its hosts, each host's router and objects.

A deployment file is YAML validated by these pydantic models (unknown fields are refused). The
cross-reference checks that one field alone cannot make (unknown ``depends_on`` names, duplicate
object names, name-server hosts that do not exist) live in :mod:`o2ca2.deploy.loader`.

Units: every duration is in seconds (``*_s``), ports are TCP ports.
"""

from __future__ import annotations

import re
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

__all__ = [
    "NAME_PATTERN",
    "Deployment",
    "HostSecurity",
    "HostSpec",
    "ObjectSpec",
    "RestartPolicy",
    "SecuritySpec",
    "SystemSpec",
]

NAME_PATTERN = r"^[a-z][a-z0-9_]*$"
"""Host, object and group names: lower-case identifiers (used in key expressions and paths)."""

_CLASS_PATTERN = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_]\w*$")
_ENDPOINT_PATTERN = re.compile(r"^(tcp|tls|udp|quic|ws|unixsock-stream)/.+$")


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class RestartPolicy(_Strict):
    """What the supervisor does when an object's process exits on its own.

    ``never``: leave it stopped. ``on-failure``: restart it when it exits with a non-zero status
    or a signal. ``always``: restart it whatever its exit status. Back-off doubles from
    ``backoff_s`` up to ``backoff_max_s``; after ``max_restarts`` consecutive restarts that did not
    reach ``stable_s`` of uptime the process is declared crash-looping and left stopped.
    """

    policy: Literal["never", "on-failure", "always"] = "on-failure"
    backoff_s: float = Field(0.5, gt=0)  # [s] first delay before a restart
    backoff_max_s: float = Field(10.0, gt=0)  # [s] upper bound of the doubling delay
    max_restarts: int = Field(5, ge=0)  # consecutive quick restarts before giving up
    stable_s: float = Field(10.0, gt=0)  # [s] uptime after which the restart count resets


class ObjectSpec(_Strict):
    """One object of the system: what to construct, with which parameters, and how to run it."""

    name: str = Field(pattern=NAME_PATTERN)
    class_: str = Field(alias="class")  # "package.module:ClassName"
    parameters: dict[str, Any] = Field(default_factory=dict)
    period: float | None = Field(None, gt=0)  # [s] override of the IDL's default period
    priority: int | None = Field(None, ge=0, le=99)  # override of the IDL's default priority
    group: str | None = Field(None, pattern=NAME_PATTERN)  # objects of one group share a process
    depends_on: list[str] = Field(default_factory=list)  # objects that must be up first
    restart: RestartPolicy | None = None  # default: the system's restart policy
    actuator: bool | None = None  # moves the robot (ACL "command" role); None: from the class
    # a headless scenario: started only with --headless; the launch stops once its process ends
    scenario: bool = False

    @field_validator("class_")
    @classmethod
    def _class_path(cls, value: str) -> str:
        if not _CLASS_PATTERN.match(value):
            raise ValueError(f"must look like 'package.module:ClassName', got {value!r}")
        return value


class HostSecurity(_Strict):
    """What a host's identity may do beyond publishing, reading and answering (ACL roles).

    ``command``: may call operations of actuator objects (set-points).
    ``supervise``: may call lifecycle and supervision operations on any object (enable, disable,
    shutdown, teleoperation).
    """

    allow: list[Literal["command", "supervise"]] = Field(default_factory=list)


class HostSpec(_Strict):
    """One computer: its address, its Zenoh router and the objects it runs."""

    address: str = "127.0.0.1"  # IP address the other hosts reach this host's router at
    port: int = Field(7447, gt=0, lt=65536)  # TCP port of the host's router
    local_port: int | None = Field(None, gt=0, lt=65536)  # router port when simulated locally
    listen: list[str] | None = None  # router listen endpoints (default: <proto>/<address>:<port>)
    connect: list[str] | None = None  # router connect endpoints (default: routers listed before)
    security: HostSecurity = Field(default_factory=HostSecurity)
    objects: list[ObjectSpec] = Field(default_factory=list)

    @field_validator("listen", "connect")
    @classmethod
    def _endpoints(cls, value: list[str] | None) -> list[str] | None:
        for endpoint in value or []:
            if not _ENDPOINT_PATTERN.match(endpoint):
                raise ValueError(f"must be an endpoint like 'tcp/10.0.0.1:7447', got {endpoint!r}")
        return value


class SecuritySpec(_Strict):
    """Transport security of the whole system (off unless ``enabled``).

    ``tls``: routers listen on ``tls/`` endpoints only; ``mtls``: every link also presents the
    host's certificate (the ACL then identifies hosts by certificate common name); ``usrpwd``:
    every link authenticates with the host's user name and password; ``acl``: routers enforce the
    deny-by-default access control generated from the hosts' ``security.allow`` roles.
    Certificates, keys and the password dictionary live in ``certs_dir`` (relative to the
    deployment file), made by ``o2ca2 deploy certs FILE``.
    """

    enabled: bool = False
    tls: bool = True
    mtls: bool = True
    usrpwd: bool = True
    acl: bool = True
    certs_dir: str = "certs"


class SystemSpec(_Strict):
    """System-wide settings."""

    name: str = Field(pattern=NAME_PATTERN)
    time_scale: float = Field(1.0, gt=0)  # simulated seconds per wall-clock second
    start_epoch: float | None = Field(None, ge=0)  # UNIX time [s] of the clock's zero (all hosts)
    name_servers: list[str] = Field(default_factory=list)  # hosts running a name server
    lease_s: float = Field(3.0, gt=0)  # [s] Zenoh link lease: how fast a lost host disappears
    startup_timeout_s: float = Field(30.0, gt=0)  # [s] readiness timeout of each start step
    stop_timeout_s: float = Field(5.0, gt=0)  # [s] SIGTERM → SIGKILL grace per process
    restart: RestartPolicy = Field(default_factory=RestartPolicy)


class Deployment(_Strict):
    """A whole deployment file."""

    system: SystemSpec
    security: SecuritySpec = Field(default_factory=SecuritySpec)
    hosts: dict[str, HostSpec] = Field(min_length=1)

    @field_validator("hosts")
    @classmethod
    def _host_names(cls, value: dict[str, HostSpec]) -> dict[str, HostSpec]:
        for name in value:
            if not re.match(NAME_PATTERN, name):
                raise ValueError(f"host name must be a lower-case identifier, got {name!r}")
        return value

    def objects(self) -> list[tuple[str, ObjectSpec]]:
        """Every object with its host name, in file order."""
        return [(host, obj) for host, spec in self.hosts.items() for obj in spec.objects]

    def find_object(self, name: str) -> tuple[str, ObjectSpec]:
        """The host and spec of the object called ``name`` (KeyError when there is none)."""
        for host, obj in self.objects():
            if obj.name == name:
                return host, obj
        raise KeyError(name)
