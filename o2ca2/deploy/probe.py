"""Readiness: which objects of a system are up, as the name server (or the live tokens) say.

The launcher opens its own o2ca2 system (a Zenoh client of a host router, with that host's
credentials) and asks the name server to list every object. When no name server answers (none
deployed yet, or it is still starting) the objects' liveliness tokens are used instead: the name
server builds its registry from the very same tokens.
"""

from __future__ import annotations

import logging
from typing import Any

__all__ = ["Probe"]

_log = logging.getLogger("o2ca2.deploy")

NAME_SERVER = "naming"
"""The name of the first name server (replicas are ``naming.<host>.<pid>``)."""


class Probe:
    """A client view of the system, for readiness checks and ``o2ca2 doctor``."""

    def __init__(self, system_config: dict[str, Any]) -> None:
        from o2ca2.config import SystemConfig
        from o2ca2.runtime.system import System

        config = SystemConfig.from_dict(system_config, "launcher")
        self.system = System(config, configure_clock=False)
        self._ns_stub: Any = None

    def _name_server(self) -> Any:
        if self._ns_stub is None:
            from naming_server import naming_stub

            self._ns_stub = naming_stub(self.system)
        return self._ns_stub

    def listed(self) -> set[str] | None:
        """Names the name server lists, or None when no name server answers."""
        try:
            return {record.name for record in self._name_server().list("*", timeout=1.0)}
        except Exception as exc:  # any failure: fall back to tokens, the source the registry uses
            _log.debug("name server not answering: %s", exc)
            self._ns_stub = None
            return None

    def alive(self) -> set[str]:
        """Names of every object holding a liveliness token."""
        keys = self.system.transport.liveliness_list(self.system.keys.tokens(), 1.0)
        return {self.system.keys.name_from_token(k) for k in keys}

    def up(self) -> tuple[set[str], str]:
        """The objects that are up and how that was learnt (``name server`` or ``tokens``)."""
        listed = self.listed()
        if listed is not None:
            return listed, "name server"
        return self.alive(), "tokens"

    def meta(self, name: str, service: str, timeout_s: float = 5.0) -> dict[str, Any]:
        """Call a meta-service (describe, status...) of ``name``, trying twice within
        ``timeout_s`` each [s]: a busy object (the simulator's process renders and steps physics)
        may answer late, and doctor reports a running object, not a slow first reply."""
        from o2ca2.errors import CallTimeout

        try:
            return self.system.meta(name, service, timeout_s)
        except CallTimeout:
            return self.system.meta(name, service, timeout_s)

    def close(self) -> None:
        self.system.close()
