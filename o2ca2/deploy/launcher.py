"""``o2ca2 launch FILE``: start a deployment's routers, name servers and objects, supervise, stop.

Order: each host's router, then the name server(s), then the process groups in dependency order
(a group starts once every group it depends on is up; independent groups start together). An
object is *up* when the name server lists it (its liveliness token when no name server answers).
A step that is not up within ``system.startup_timeout_s``, or whose process ends before it is up
(restart policies apply only once everything is up), aborts the launch with an error naming what
did not come up and its last log lines. SIGTERM or Ctrl-C stops everything in reverse order.

Exit status: 0 when everything came up and stopped cleanly; 1 when a process failed (crash loop,
failed start, not up in time) or had to be killed; 2 for a configuration error.
"""

from __future__ import annotations

import contextlib
import json
import shutil
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from o2ca2.deploy.certs import CertPaths, make_certs
from o2ca2.deploy.hostcheck import tcp_retries_problem
from o2ca2.deploy.loader import LoadedDeployment
from o2ca2.deploy.logs import LogSink
from o2ca2.deploy.plan import HostNetwork, ProcessGroup, dependency_order, network_plan
from o2ca2.deploy.probe import Probe
from o2ca2.deploy.runconfig import host_process_config, system_config
from o2ca2.deploy.schema import ObjectSpec
from o2ca2.deploy.supervisor import Child, ChildSpec, State, Supervisor, describe_status
from o2ca2.deploy.zenoh_config import router_config, write_config
from o2ca2.errors import ConfigError, O2ca2Error

__all__ = ["LaunchError", "LaunchOptions", "Launcher"]

NAME_SERVER_GROUP = "naming"
"""The process group (and log name) of a host's name server process."""
HOST_READY = "o2ca2-host ready:"
"""The line the object host prints once it serves every object."""


class LaunchError(O2ca2Error):
    """Something did not come up; the message names it and quotes its last log lines."""


@dataclass
class LaunchOptions:
    """Command-line choices of one launch."""

    host: str | None = None  # None: every host on this machine (local mode)
    only: Sequence[str] | None = None  # objects to start (with their dependencies)
    log_level: str = "INFO"
    log_dir: Path | None = None  # default: ./logs/<system>
    headless: bool = False  # do not start interactive objects (consoles)
    start_epoch: float | None = None  # UNIX time [s] of the clock's zero, shared by every host
    name_server: bool = True  # start the deployment's name servers
    base_port: int | None = None  # local mode: routers on base_port + host index
    stream: TextIO | None = field(default_factory=lambda: sys.stdout)


class Launcher:
    """One launch: owns every process it starts and the run directory of their configurations."""

    def __init__(self, loaded: LoadedDeployment, options: LaunchOptions) -> None:
        spec = loaded.spec
        if options.host is not None and options.host not in spec.hosts:
            raise ConfigError(
                f"{loaded.label}: --host {options.host!r}: unknown host, expected one of"
                f" {list(spec.hosts)}"
            )
        self.loaded = loaded
        self.options = options
        self.mode = "local" if options.host is None else "host"
        self.hosts = list(spec.hosts) if options.host is None else [options.host]
        self.network = network_plan(spec, self.mode, options.base_port)  # type: ignore[arg-type]
        self.groups = [g for g in dependency_order(spec, options.only) if self._wanted(g)]
        log_dir = options.log_dir or Path("logs") / spec.system.name
        self.sink = LogSink(log_dir, options.stream)
        self.supervisor = Supervisor(self.sink)
        self.supervisor.on_give_up = self._report_give_up
        self.stop_event = threading.Event()
        self.start_epoch = options.start_epoch or spec.system.start_epoch or time.time()
        self.run_dir = Path(tempfile.mkdtemp(prefix=f"o2ca2-{spec.system.name}-"))
        self._probe: Probe | None = None
        self._group_children: dict[str, Child] = {}
        self.problems: list[str] = []

    def _wanted(self, group: ProcessGroup) -> bool:
        headless = self.options.headless
        return (
            group.host in self.hosts
            and not (headless and any(_interactive(o) for o in group.objects))
            and (headless or not any(o.scenario for o in group.objects))
        )

    # -- commands -----------------------------------------------------------------------------

    def _python(self, *args: str) -> list[str]:
        return [sys.executable, *args]

    def _router_child(self, host: str) -> ChildSpec:
        path = write_config(
            router_config(self.loaded, self.network[host]), self.run_dir / host / "router.json5"
        )
        return ChildSpec(
            host,
            "router",
            self._python("-m", "o2ca2.deploy.router_process", str(path)),
            restart=self.loaded.spec.system.restart,
        )

    def _system(self, host: str) -> dict[str, object]:
        return system_config(self.loaded, self.network[host], self.start_epoch)

    def _host_child(self, group: ProcessGroup) -> ChildSpec:
        config = host_process_config(group, self._system(group.host))
        if group.name == NAME_SERVER_GROUP:
            config["naming_server"] = True
        path = self.run_dir / group.host / f"{group.name}.json"
        write_config(config, path)
        return ChildSpec(
            group.host,
            group.name,
            self._python(
                "-m",
                "o2ca2.runtime.host",
                "--config",
                str(path),
                "--log-level",
                self.options.log_level,
            ),
            restart=group.restart,
        )

    def _name_server_group(self, host: str) -> ProcessGroup:
        return ProcessGroup(NAME_SERVER_GROUP, host, (), (), self.loaded.spec.system.restart)

    def name_server_hosts(self) -> list[str]:
        """Hosts of this launch that run a name server (default: the first host of the file)."""
        wanted = self.loaded.spec.system.name_servers or [next(iter(self.loaded.spec.hosts))]
        return [h for h in wanted if h in self.hosts]

    # -- running ------------------------------------------------------------------------------

    def run(self) -> int:
        """Launch, supervise until SIGTERM/SIGINT (or every object ended), stop; the exit status."""
        with self._signals():
            failed = False
            try:
                self.start()
                self.sink.say(
                    f"{self.loaded.spec.system.name}: {len(self.groups)} object process(es) up on"
                    f" {', '.join(self.hosts)}; Ctrl-C to stop"
                )
                self.supervise()
            except (LaunchError, ConfigError) as exc:
                failed = True
                self.sink.say(f"error: {exc}")
            except Exception as exc:  # e.g. the launcher's own Zenoh session cannot open
                failed = True
                self.sink.say(f"error: {type(exc).__name__}: {exc}")
            finally:
                clean = self.stop()
        if self.supervisor.failed() or self.problems:
            failed = True
        self.sink.say("stopped cleanly" if clean and not failed else "stopped with errors")
        return 0 if clean and not failed else 1

    @contextlib.contextmanager
    def _signals(self) -> Iterator[None]:
        if threading.current_thread() is not threading.main_thread():
            yield
            return
        previous = {
            sig: signal.signal(sig, lambda *_: self.stop_event.set())
            for sig in (signal.SIGTERM, signal.SIGINT)
        }
        try:
            yield
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)

    def prepare(self) -> None:
        """Before anything starts: security files (made here in local mode) and host settings."""
        spec = self.loaded.spec
        if spec.security.enabled:
            paths = CertPaths(self.loaded.certs_dir())
            hosts_ready = all(paths.cert(h).exists() and paths.key(h).exists() for h in spec.hosts)
            if not (paths.ca.exists() and paths.users.exists() and hosts_ready):
                if self.mode != "local":
                    raise ConfigError(
                        f"{self.loaded.label}: security is on but {paths.directory} lacks the"
                        f" certificates; run `o2ca2 deploy certs {self.loaded.path}` once and copy"
                        f" the directory to every host"
                    )
                addresses = {h: n.addresses for h, n in self.network.items()}
                make_certs(paths.directory, spec.system.name, addresses)
                self.sink.say(f"created certificates and passwords in {paths.directory}")
        if self.mode == "host" and (problem := tcp_retries_problem()):
            self.sink.say(f"warning: {problem}")
        explicit = self.options.start_epoch or spec.system.start_epoch
        if self.mode == "host" and spec.system.time_scale != 1.0 and not explicit:
            self.sink.say(
                "warning: time_scale != 1 and no start epoch: give every host the same"
                f" --start-epoch (e.g. {self.start_epoch:.0f}) or set system.start_epoch"
            )

    def start(self) -> None:
        """Start routers, name servers and objects, waiting for each step to be up."""
        self.prepare()
        timeout = self.loaded.spec.system.startup_timeout_s
        routers = [self.supervisor.start(self._router_child(h)) for h in self.hosts]
        self._wait(lambda: [r for r in routers if not r.log.said(" up:")], timeout, "router")
        self._probe = Probe(self._system(self.hosts[0]))
        groups = list(self.groups)
        if self.options.name_server:
            groups = [self._name_server_group(h) for h in self.name_server_hosts()] + groups
        self._start_groups(groups, timeout)

    def _start_groups(self, groups: list[ProcessGroup], timeout: float) -> None:
        """Start ``groups`` as their dependencies come up; return when all are up."""
        begin = time.monotonic()  # last progress: waits for other hosts' objects count from it
        pending = list(groups)
        started: dict[str, float] = {}  # group label -> monotonic start time
        up: set[str] = set()  # group labels
        local = {g.name: g.label for g in groups if g.objects}  # object groups of this launch
        names = {g.label: [o.name for o in g.objects] for g in groups}
        shown = {g.label: [o.name for o in g.objects] or ["name server"] for g in groups}
        while pending or len(up) < len(started):
            if self.stop_event.is_set():
                raise LaunchError("interrupted during start-up")
            self.supervisor.poll()
            present, _ = self._probe.up() if self._probe else (set(), "")
            for label in started:
                child = self._group_children[label]
                if label in up or not child.log.said(HOST_READY):
                    continue
                if all(o in present for o in names[label]):
                    up.add(label)
                    begin = time.monotonic()
                    child.log.event("up")
            for group in list(pending):
                if not all(local[d] in up for d in group.depends_on if d in local):
                    continue
                remote = [d for d in group.depends_on if d not in local]
                if remote and not self._remote_ready(remote, present):
                    continue
                pending.remove(group)
                self._group_children[group.label] = self.supervisor.start(self._host_child(group))
                started[group.label] = time.monotonic()
            now = time.monotonic()
            for label, t0 in started.items():
                child = self._group_children[label]
                if label in up:
                    continue
                if child.state is not State.RUNNING:  # no restarts before the system is up
                    raise LaunchError(self._not_up(child, shown[label], "its process ended"))
                if now - t0 > timeout:
                    raise LaunchError(
                        self._not_up(child, shown[label], f"not up within {timeout:g} s")
                    )
            if pending and len(up) == len(started) and now - begin > timeout:
                waiting = {g.label: self._remote_missing(g, local, present) for g in pending}
                raise LaunchError(
                    "not started, waiting for objects of other hosts: "
                    + "; ".join(f"{label} needs {', '.join(m)}" for label, m in waiting.items())
                )
            time.sleep(0.1)

    def _remote_ready(self, groups: list[str], present: set[str]) -> bool:
        """Dependencies outside this launch (other hosts' objects) are up when listed."""
        objects = {
            o.name
            for g in dependency_order(self.loaded.spec)
            if g.name in groups
            for o in g.objects
        }
        return objects <= present

    def _remote_missing(
        self, group: ProcessGroup, local: dict[str, str], present: set[str]
    ) -> list[str]:
        remote = [d for d in group.depends_on if d not in local]
        objects = [
            o.name
            for g in dependency_order(self.loaded.spec)
            if g.name in remote
            for o in g.objects
        ]
        return [o for o in objects if o not in present] or ["its dependencies"]

    def _not_up(self, child: Child, objects: list[str], why: str) -> str:
        lines = "\n".join(f"    {line}" for line in child.log.last_lines(10)) or "    (no output)"
        state = describe_status(child.exit_status) if child.exit_status is not None else "running"
        where = f" (log: {child.log.path})" if child.log.path else ""
        return (
            f"{child.label} ({', '.join(objects)}): {why}; process {state}{where};"
            f" last log lines:\n{lines}"
        )

    def _wait(self, missing_of, timeout: float, what: str) -> None:
        deadline = time.monotonic() + timeout
        while missing := missing_of():
            self.supervisor.poll()
            for child in missing:
                if child.state is not State.RUNNING and child.state is not State.BACKOFF:
                    raise LaunchError(self._not_up(child, [what], "its process ended"))
            if self.stop_event.is_set():
                raise LaunchError("interrupted during start-up")
            if time.monotonic() > deadline:
                raise LaunchError(self._not_up(missing[0], [what], f"not up within {timeout:g} s"))
            time.sleep(0.05)

    def supervise(self) -> None:
        """Poll the processes until told to stop or until no object process is left running."""
        objects = [c for c in self._group_children.values() if c.spec.name != NAME_SERVER_GROUP]
        while not self.stop_event.wait(0.1):
            self.supervisor.poll()
            if objects and all(c.state not in (State.RUNNING, State.BACKOFF) for c in objects):
                self.sink.say("every object process has ended")
                return
            scenarios = [c for c in objects if c.spec.name in self._scenario_groups()]
            if scenarios and any(c.state not in (State.RUNNING, State.BACKOFF) for c in scenarios):
                self.sink.say("the headless scenario has ended")
                return

    def _scenario_groups(self) -> set[str]:
        """Names of the process groups holding a headless scenario object."""
        return {g.name for g in self.groups if any(o.scenario for o in g.objects)}

    def _report_give_up(self, child: Child) -> None:
        lines = "\n".join(f"    {line}" for line in child.log.last_lines(10))
        message = (
            f"{child.label} gave up ({child.state.value}, {describe_status(child.exit_status)})"
        )
        self.problems.append(message)
        self.sink.say(f"error: {message}; last log lines:\n{lines}")

    def stop(self) -> bool:
        """Stop every process in reverse start order; True when all stopped cleanly."""
        if self._probe is not None:
            with contextlib.suppress(Exception):
                self._probe.close()
            self._probe = None
        clean = self.supervisor.stop_all(self.loaded.spec.system.stop_timeout_s)
        shutil.rmtree(self.run_dir, ignore_errors=True)
        return clean


def _interactive(obj: ObjectSpec) -> bool:
    return ".console" in obj.class_.partition(":")[0] or obj.parameters.get("interactive") is True


def dump_plan(launcher: Launcher) -> str:
    """A JSON description of what ``launcher`` would start (for ``--dry-run``)."""
    nets: dict[str, HostNetwork] = launcher.network
    return json.dumps(
        {
            "mode": launcher.mode,
            "hosts": {
                h: {"listen": nets[h].listen, "connect": nets[h].connect, "client": nets[h].client}
                for h in launcher.hosts
            },
            "name_servers": launcher.name_server_hosts(),
            "processes": [
                {"host": g.host, "group": g.name, "objects": [o.name for o in g.objects]}
                for g in launcher.groups
            ],
        },
        indent=2,
    )
