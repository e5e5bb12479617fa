"""System configuration: transport, Zenoh endpoints, clock, timeouts and name-server settings.

A :class:`SystemConfig` is passed into :func:`o2ca2.init` (never read from a global). It loads from
JSON (``from_file``), from the environment (``O2CA2_CONFIG`` = a JSON file path or inline JSON), and
dumps back (``dump``). Unknown keys are rejected so typos fail loudly.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from o2ca2.errors import ConfigError

__all__ = ["NamingConfig", "SystemConfig", "ZenohConfig"]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class ZenohConfig(_Strict):
    """How this process joins the Zenoh network (see docs/protocol.md and notes/zenoh.md §5)."""

    mode: Literal["client", "peer", "router"] = "peer"
    connect: tuple[str, ...] = ()  # e.g. ("tcp/127.0.0.1:7447",)
    listen: tuple[str, ...] = ()  # peers that others must reach must listen
    multicast_scouting: bool = False  # off by default: explicit endpoints only
    lease_ms: int | None = None  # transport/link/tx/lease: faster crash detection of hung links
    shared_memory: bool = True  # transport/shared_memory/enabled
    shm_for_rpc: bool = False  # False: only puts use SHM (pitfall P9 workaround)
    extra: dict[str, Any] = Field(default_factory=dict)  # raw "a/b/c": value insertions

    def to_zenoh(self) -> Any:
        """The equivalent ``zenoh.Config``."""
        import zenoh

        cfg = zenoh.Config()
        cfg.insert_json5("mode", json.dumps(self.mode))
        cfg.insert_json5("connect/endpoints", json.dumps(list(self.connect)))
        cfg.insert_json5("listen/endpoints", json.dumps(list(self.listen)))
        cfg.insert_json5("scouting/multicast/enabled", json.dumps(self.multicast_scouting))
        if self.lease_ms is not None:
            cfg.insert_json5("transport/link/tx/lease", json.dumps(self.lease_ms))
        cfg.insert_json5("transport/shared_memory/enabled", json.dumps(self.shared_memory))
        if self.shared_memory and not self.shm_for_rpc:
            cfg.insert_json5(
                "transport/shared_memory/transport_optimization/messages", json.dumps(["put"])
            )
        for key, value in self.extra.items():
            cfg.insert_json5(key, json.dumps(value))
        return cfg


class NamingConfig(_Strict):
    """Where clients find the name server and how long they wait for it."""

    service_prefix: str = "ns"  # every name server answers on <prefix>/ns/call/<op>
    resolve_timeout_s: float = 1.0  # per resolve attempt [s, wall]
    required: bool = False  # True: connect() fails if no name server answers


class SystemConfig(_Strict):
    """Everything a process needs to take part in one o2ca2 system."""

    transport: Literal["memory", "zenoh"] = "memory"
    prefix: str = "o2ca2"  # first key-expression chunk of every o2ca2 key (one system per prefix)
    host: str = Field(default_factory=lambda: os.uname().nodename)  # logical computer name
    zenoh: ZenohConfig = ZenohConfig()
    time_scale: float = Field(default=1.0, gt=0)  # o2ca2 seconds per wall second
    start_epoch: float | None = None  # UNIX time [s] when the clock read 0; None = now
    default_timeout_s: float = Field(default=2.0, gt=0)  # calls without @timeout or timeout= [s]
    request_queue_size: int = Field(default=64, ge=1)  # per object; a full queue answers Busy
    # Thread priorities: "auto" = SCHED_FIFO where permitted, else nice; "nice" = never real-time;
    # "off" = leave the OS defaults (test harnesses use it on shared machines).
    priorities: Literal["auto", "nice", "off"] = "auto"
    # True: a request that finds its object idle runs on the transport's callback thread instead
    # of being handed to the requests thread (lower latency; but while it runs, further requests
    # to that object wait in the transport instead of getting an immediate Busy). Default False.
    inline_requests: bool = False
    # Before this process serves its first object, one message this large is sent through the
    # session to a key nobody subscribes to (Keys.warm_up): the first large message of a Zenoh
    # session takes 20–80 ms, in which the process's periodic threads missed their deadlines
    # (the simulator host's first camera frames, docs/performance.md). 0: no warm-up.
    warm_up_bytes: int = Field(default=1 << 20, ge=0)
    naming: NamingConfig = NamingConfig()

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "<dict>") -> SystemConfig:
        """Validate ``data``; errors name ``source`` and the offending field."""
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            first = exc.errors()[0]
            where = ".".join(str(p) for p in first["loc"])
            raise ConfigError(f"{source}: {where}: {first['msg']}") from None

    @classmethod
    def from_file(cls, path: str | Path) -> SystemConfig:
        """Load a JSON file."""
        try:
            data = json.loads(Path(path).read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise ConfigError(f"{path}: {exc}") from None
        return cls.from_dict(data, str(path))

    @classmethod
    def from_env(cls) -> SystemConfig:
        """``$O2CA2_CONFIG`` (a JSON file path or inline JSON), else the defaults (in-memory)."""
        value = os.environ.get("O2CA2_CONFIG", "").strip()
        if not value:
            return cls()
        if value.startswith("{"):
            try:
                return cls.from_dict(json.loads(value), "$O2CA2_CONFIG")
            except json.JSONDecodeError as exc:
                raise ConfigError(f"$O2CA2_CONFIG: {exc}") from None
        return cls.from_file(value)

    @classmethod
    def loopback(cls, port: int, mode: str = "client", **overrides: Any) -> SystemConfig:
        """A Zenoh system on 127.0.0.1: clients of (or peers connected to) a router on ``port``."""
        listen = ("tcp/127.0.0.1:0",) if mode == "peer" else ()
        zcfg = ZenohConfig(mode=mode, connect=(f"tcp/127.0.0.1:{port}",), listen=listen)
        return cls(transport="zenoh", zenoh=zcfg, **overrides)

    def dump(self) -> str:
        """The effective configuration as JSON."""
        return self.model_dump_json(indent=2)
