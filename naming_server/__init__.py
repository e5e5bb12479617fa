"""The o2ca2 name server: an ordinary o2ca2 object (``idl/naming/naming.idl``).

``serve_naming(system)`` serves one under ``naming`` (or, when that name is held by a live name
server, as replica ``naming.<host>.<pid>``) and also answers on the shared key ``<prefix>/ns/**``
that clients use, so any replica can answer. ``naming_stub(system)`` is a stub on that shared key.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from naming_server.interface import NameNotFound, NamingServerStub, ObjectRecord
from naming_server.server import NamingServer
from o2ca2 import errors

if TYPE_CHECKING:
    from o2ca2.runtime.servant import Servant
    from o2ca2.runtime.system import System

__all__ = [
    "NameNotFound",
    "NamingServer",
    "NamingServerStub",
    "ObjectRecord",
    "naming_stub",
    "serve_naming",
]


def serve_naming(system: System, name: str | None = None) -> Servant:
    """Serve a name server on ``system``; returns its handle."""
    try:
        servant = system.serve(NamingServer(), name or "naming")
    except errors.NameTaken:
        if name is not None:
            raise
        servant = system.serve(NamingServer(), f"naming.{system.config.host}.{os.getpid()}")
    servant.serve_alias(system.keys.naming_root(system.config.naming.service_prefix))
    return servant


def naming_stub(system: System) -> NamingServerStub:
    """A stub on the shared name-server key (answered by any replica)."""
    from o2ca2.client.caller import RemoteCaller

    root = system.keys.naming_root(system.config.naming.service_prefix)
    return NamingServerStub(
        RemoteCaller(system, "naming", root, NamingServerStub.interface), "naming"
    )
