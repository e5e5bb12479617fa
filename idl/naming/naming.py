# Generated from idl/naming/naming.idl by o2ca2 0.1 — do not edit.
"""The o2ca2 name server (DESIGN.md §4, docs/protocol.md §6).
Every name-server replica answers on <prefix>/ns/call/<operation> as well as on its own object
key; registrations and departures are published as notifications "registered" / "departed".
"""

from __future__ import annotations

from abc import abstractmethod

from o2ca2.errors import IdlException
from o2ca2.generated_runtime import IdlStruct, Int32
from o2ca2.interface import InterfaceSpec, OperationSpec, ParameterSpec, Skeleton, Stub

__all__ = [
    "NAMING_SERVER_INTERFACE",
    "NameNotFound",
    "NameNotFoundFields",
    "NamingServerSkeleton",
    "NamingServerStub",
    "ObjectRecord",
    "ObjectRecords",
]


class ObjectRecord(IdlStruct):
    """IDL struct ``naming::ObjectRecord``."""

    name: str = ""
    """object name"""
    interface_name: str = ""
    """fully scoped IDL interface (e.g. actuators::Thruster)"""
    version_hash: str = ""
    """hash of the interface's IDL"""
    host: str = ""
    """logical computer name"""
    pid: Int32 = 0
    """process id on that host"""
    key_prefix: str = ""
    """root of the object keys (e.g. o2ca2/obj/thruster_x1)"""
    state: str = ""
    """running, or unknown (alive but not describable yet)"""
    start_time_s: float = 0.0
    """o2ca2 clock [s]"""


ObjectRecords = list[ObjectRecord]


class NameNotFoundFields(IdlStruct):
    """Members of the IDL exception ``naming::NameNotFound``."""

    name: str = ""
    suggestions: str = ""


class NameNotFound(IdlException):
    """IDL exception ``naming::NameNotFound``."""

    idl_name = "naming::NameNotFound"
    fields_model = NameNotFoundFields
    name: str
    suggestions: str


class _NamingServer_resolve_Args(IdlStruct):
    """Arguments of ``naming::NamingServer::resolve``."""

    name: str


class _NamingServer_resolve_Reply(IdlStruct):
    """Reply of ``naming::NamingServer::resolve``."""

    result: ObjectRecord


class _NamingServer_list_Args(IdlStruct):
    """Arguments of ``naming::NamingServer::list``."""

    pattern: str


class _NamingServer_list_Reply(IdlStruct):
    """Reply of ``naming::NamingServer::list``."""

    result: ObjectRecords


class _NamingServer_get_count_Args(IdlStruct):
    """Arguments of ``naming::NamingServer::_get_count``."""


class _NamingServer_get_count_Reply(IdlStruct):
    """Reply of ``naming::NamingServer::_get_count``."""

    result: Int32


_NAMING_SERVER_IDL = (
    "interface naming::NamingServer {\n"
    "  @timeout(value=1.0) naming::ObjectRecord resolve(in string name) raises (naming::NameNotFound);\n"
    "  @timeout(value=1.0) naming::ObjectRecords list(in string pattern);\n"
    "  readonly attribute int32 count;\n"
    "};\n"
    "exception naming::NameNotFound {\n"
    "  string name;\n"
    "  string suggestions;\n"
    "};\n"
    "struct naming::ObjectRecord {\n"
    "  string name;\n"
    "  string interface_name;\n"
    "  string version_hash;\n"
    "  string host;\n"
    "  int32 pid;\n"
    "  string key_prefix;\n"
    "  string state;\n"
    "  double start_time_s;\n"
    "};\n"
    "typedef sequence<naming::ObjectRecord> naming::ObjectRecords;\n"
)

NAMING_SERVER_INTERFACE = InterfaceSpec(
    name="naming::NamingServer",
    idl_text=_NAMING_SERVER_IDL,
    version_hash="580ddc887403e9aa",
    operations={
        "resolve": OperationSpec(
            name="resolve",
            method="resolve",
            kind="operation",
            parameters=(ParameterSpec("name", "in", str),),
            args_model=_NamingServer_resolve_Args,
            reply_model=_NamingServer_resolve_Reply,
            has_result=True,
            raises=(NameNotFound,),
            timeout_s=1.0,
            doc="The record of a live object.",
        ),
        "list": OperationSpec(
            name="list",
            method="list",
            kind="operation",
            parameters=(ParameterSpec("pattern", "in", str),),
            args_model=_NamingServer_list_Args,
            reply_model=_NamingServer_list_Reply,
            has_result=True,
            timeout_s=1.0,
            doc='Records whose name matches a glob pattern ("*" = all), sorted by name.',
        ),
        "_get_count": OperationSpec(
            name="_get_count",
            method="count",
            kind="getter",
            parameters=(),
            args_model=_NamingServer_get_count_Args,
            reply_model=_NamingServer_get_count_Reply,
            has_result=True,
            allowed_when_disabled=True,
            doc="Number of live objects.",
        ),
    },
    exceptions={
        "naming::NameNotFound": NameNotFound,
    },
)


class NamingServerSkeleton(Skeleton):
    """IDL interface ``naming::NamingServer``."""

    interface = NAMING_SERVER_INTERFACE

    @abstractmethod
    def resolve(self, name: str) -> ObjectRecord:
        """The record of a live object.

        Raises: NameNotFound.
        """

    @abstractmethod
    def list(self, pattern: str) -> ObjectRecords:
        """Records whose name matches a glob pattern ("*" = all), sorted by name."""

    @abstractmethod
    def count(self) -> Int32:
        """Number of live objects."""


class NamingServerStub(Stub):
    """IDL interface ``naming::NamingServer``."""

    interface = NAMING_SERVER_INTERFACE

    def resolve(self, name: str, *, timeout: float | None = None) -> ObjectRecord:
        """The record of a live object.

        Raises: NameNotFound.
        """
        return self._call["resolve"]({"name": name}, timeout).result

    def list(self, pattern: str, *, timeout: float | None = None) -> ObjectRecords:
        """Records whose name matches a glob pattern ("*" = all), sorted by name."""
        return self._call["list"]({"pattern": pattern}, timeout).result

    def count(self, *, timeout: float | None = None) -> Int32:
        """Number of live objects."""
        return self._call["_get_count"]({}, timeout).result
