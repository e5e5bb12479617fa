"""The name server's interface (``idl/naming/naming.idl``), written in the generated shape.

Hand-written until the IDL compiler generates ``idl/naming/naming.py``; the two must agree.
"""

from __future__ import annotations

import abc
from typing import ClassVar

from pydantic import BaseModel

from o2ca2.errors import IdlException
from o2ca2.interface import InterfaceSpec, Skeleton, Stub
from o2ca2.testing.spec import attribute, interface, op

__all__ = ["NAMING", "NameNotFound", "NamingServerSkeleton", "NamingServerStub", "ObjectRecord"]


class ObjectRecord(BaseModel):
    """naming::ObjectRecord: where a live object runs."""

    name: str
    interface_name: str
    version_hash: str
    host: str
    pid: int
    key_prefix: str
    state: str
    start_time_s: float


class _NameNotFoundFields(BaseModel):
    name: str
    suggestions: str


class NameNotFound(IdlException):
    """naming::NameNotFound"""

    idl_name = "naming::NameNotFound"
    fields_model = _NameNotFoundFields


NAMING = interface(
    "naming::NamingServer",
    [
        op("resolve", (("name", "in", str),), ObjectRecord, raises=(NameNotFound,), timeout_s=1.0),
        op("list", (("pattern", "in", str),), list[ObjectRecord], timeout_s=1.0),
        *attribute("count", int),
    ],
    exceptions=(NameNotFound,),
)


class NamingServerSkeleton(Skeleton):
    interface: ClassVar[InterfaceSpec] = NAMING

    @abc.abstractmethod
    def resolve(self, name: str) -> ObjectRecord: ...
    @abc.abstractmethod
    def list(self, pattern: str) -> list[ObjectRecord]: ...
    @abc.abstractmethod
    def count(self) -> int: ...


class NamingServerStub(Stub):
    interface: ClassVar[InterfaceSpec] = NAMING

    def resolve(self, name: str, *, timeout: float | None = None) -> ObjectRecord:
        return self._invoke("resolve", timeout, name=name)

    def list(self, pattern: str = "*", *, timeout: float | None = None) -> list[ObjectRecord]:
        return self._invoke("list", timeout, pattern=pattern)

    @property
    def count(self) -> int:
        return self._invoke("_get_count", None)
