"""Harnesses that start objects on a private in-memory bus or on a loopback Zenoh system."""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from typing import Any, TypeVar

from o2ca2.config import SystemConfig, ZenohConfig
from o2ca2.interface import Skeleton, Stub
from o2ca2.runtime.servant import Servant
from o2ca2.runtime.system import System
from o2ca2.transport.memory import MemoryBus

__all__ = [
    "MemoryHarness",
    "ZenohHarness",
    "free_port",
    "free_ports",
    "memory_system",
    "zenoh_system",
]

S = TypeVar("S", bound=Stub)


def free_port() -> int:
    """A TCP port on 127.0.0.1 that is free right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def free_ports(count: int, attempts: int = 50) -> int:
    """The first of ``count`` consecutive TCP ports on 127.0.0.1 that are free right now (e.g. a
    local launch's routers on ``--base-port`` + host index)."""
    for _ in range(attempts):
        first = free_port()
        if first + count <= 65536 and all(_is_free(first + i) for i in range(1, count)):
            return first
    raise RuntimeError(f"free_ports: no {count} consecutive free ports on 127.0.0.1")


def _is_free(port: int) -> bool:
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


class _Harness:
    def __init__(self) -> None:
        self._systems: list[System] = []

    def system(self) -> System:
        """A new system (a "process") on this harness's network."""
        raise NotImplementedError

    def serve(self, obj: Skeleton, name: str, **options: Any) -> Servant:
        """Serve ``obj`` on the harness's server-side system."""
        return self.server.serve(obj, name, **options)

    def connect(self, name: str, stub_cls: type[S], timeout_s: float | None = 5.0) -> S:
        """A stub from the client-side system (calls cross the transport and the codec)."""
        return self.client.connect(name, stub_cls, timeout_s)

    def serve_and_connect(self, obj: Skeleton, name: str, stub_cls: type[S], **options: Any) -> S:
        self.serve(obj, name, **options)
        return self.connect(name, stub_cls)

    def close(self) -> None:
        for system in reversed(self._systems):
            system.close()
        self._systems.clear()

    def __enter__(self) -> Any:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class MemoryHarness(_Harness):
    """Two systems on one private :class:`MemoryBus`: ``server`` serves, ``client`` calls."""

    def __init__(self, config: SystemConfig | None = None) -> None:
        super().__init__()
        self.bus = MemoryBus()
        self.config = config or SystemConfig(priorities="off")
        self.server = self.system()
        self.client = self.system()

    def system(self) -> System:
        system = System(self.config, bus=self.bus)
        self._systems.append(system)
        return system


class ZenohHarness(_Harness):
    """A router (with a name server) on 127.0.0.1:<free port>, and client systems of it."""

    def __init__(self, naming: bool = True, **overrides: Any) -> None:
        super().__init__()
        self.port = free_port()
        self.endpoint = f"tcp/127.0.0.1:{self.port}"
        overrides.setdefault("start_epoch", time.time())  # one clock for every process
        overrides.setdefault("priorities", "off")  # no real-time threads on shared test machines
        self.config = SystemConfig.loopback(self.port, **overrides)
        router_cfg = self.config.model_copy(
            update={"zenoh": ZenohConfig(mode="router", listen=(self.endpoint,))}
        )
        self._processes: list[subprocess.Popen] = []
        self.router = System(router_cfg)
        self._systems.append(self.router)
        if naming:
            from naming_server import serve_naming

            self.naming = serve_naming(self.router)
        self.server = self.system()
        self.client = self.system()

    def system(self) -> System:
        system = System(self.config)
        self._systems.append(system)
        return system

    def spawn_host(
        self,
        objects: list[dict[str, Any]],
        *,
        naming_server: bool = False,
        wait_ready_s: float = 20.0,
    ) -> subprocess.Popen:
        """Start ``python -m o2ca2.runtime.host`` serving ``objects``; wait for its ready line."""
        cfg = {
            "system": json.loads(self.config.model_dump_json()),
            "objects": objects,
            "naming_server": naming_server,
        }
        proc = subprocess.Popen(
            [sys.executable, "-m", "o2ca2.runtime.host", "--config", json.dumps(cfg)],
            stdout=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        self._processes.append(proc)
        deadline = time.monotonic() + wait_ready_s
        assert proc.stdout is not None
        while time.monotonic() < deadline:
            line = proc.stdout.readline()
            if line.startswith("o2ca2-host ready"):
                return proc
            if not line and proc.poll() is not None:
                break
        self.kill(proc)
        raise RuntimeError(f"object host did not become ready (exit {proc.poll()})")

    def kill(self, proc: subprocess.Popen, sig: int = signal.SIGKILL) -> None:
        """Send ``sig`` to a spawned host (by pid) and reap it."""
        if proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(proc.pid, sig)
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(10)

    def close(self) -> None:
        for proc in self._processes:
            self.kill(proc)
            if proc.stdout is not None:
                proc.stdout.close()
        self._processes.clear()
        super().close()


@contextlib.contextmanager
def memory_system(config: SystemConfig | None = None) -> Iterator[MemoryHarness]:
    """A :class:`MemoryHarness`, closed on exit."""
    harness = MemoryHarness(config)
    try:
        yield harness
    finally:
        harness.close()


@contextlib.contextmanager
def zenoh_system(naming: bool = True, **overrides: Any) -> Iterator[ZenohHarness]:
    """A :class:`ZenohHarness` (router + name server on loopback), closed on exit."""
    harness = ZenohHarness(naming, **overrides)
    try:
        yield harness
    finally:
        harness.close()
