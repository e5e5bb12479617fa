"""The name server's interface: re-exported from the module generated from idl/naming/naming.idl."""

from __future__ import annotations

from idl.naming.naming import (
    NAMING_SERVER_INTERFACE,
    NameNotFound,
    NamingServerSkeleton,
    NamingServerStub,
    ObjectRecord,
)

NAMING = NAMING_SERVER_INTERFACE

__all__ = ["NAMING", "NameNotFound", "NamingServerSkeleton", "NamingServerStub", "ObjectRecord"]
