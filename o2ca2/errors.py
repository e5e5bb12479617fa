"""Every error o2ca2 raises: one shallow tree, each message names the object and the operation.

O2ca2Error
├── CallError              a call on an object failed (carries object and operation)
│   ├── NotFound           no object of that name (with "did you mean")
│   ├── Unavailable        the object is known but does not answer / went away
│   ├── CallTimeout        no reply within the timeout
│   ├── Busy               the object's request queue is full
│   ├── Disabled           the object is disabled and the operation is not allowed then
│   ├── Stopped            the object is stopped
│   ├── InvalidArgument    an argument failed validation (names the field and the constraint)
│   ├── InterfaceMismatch  the caller's interface version hash differs from the object's
│   ├── NameTaken          the name is already held by a live object
│   └── RemoteError        the operation raised something undeclared (carries the remote traceback)
├── IdlException           base of the exceptions declared in IDL (`raises`); generated classes
├── IdlError               the IDL compiler rejected its input (path:line:col, line, caret)
└── ConfigError            a configuration or deployment file is wrong (names file and field)
"""

from __future__ import annotations

from typing import Any, ClassVar

from pydantic import BaseModel

__all__ = [
    "Busy",
    "CallError",
    "CallTimeout",
    "ConfigError",
    "Disabled",
    "IdlError",
    "IdlException",
    "InterfaceMismatch",
    "InvalidArgument",
    "NameTaken",
    "NotFound",
    "O2ca2Error",
    "RemoteError",
    "Stopped",
    "Unavailable",
]


class O2ca2Error(Exception):
    """Base of every error raised by o2ca2."""


class CallError(O2ca2Error):
    """A call on an object failed; the message starts with ``object.operation:``."""

    code: ClassVar[str] = "error"

    def __init__(self, object_name: str, operation: str, detail: str) -> None:
        self.object_name = object_name
        self.operation = operation
        self.detail = detail
        where = f"{object_name}.{operation}" if operation else object_name
        super().__init__(f"{where}: {detail}")


class NotFound(CallError):
    """No object of that name is registered (the detail suggests close names)."""

    code = "not_found"


class Unavailable(CallError):
    """The object is known but does not answer, or went away."""

    code = "unavailable"


class CallTimeout(CallError):
    """No reply arrived within the call's timeout."""

    code = "timeout"


class Busy(CallError):
    """The object's bounded request queue is full; try again later."""

    code = "busy"


class Disabled(CallError):
    """The object is disabled and this operation is not allowed while disabled."""

    code = "disabled"


class Stopped(CallError):
    """The object has stopped; it answers no more calls."""

    code = "stopped"


class InvalidArgument(CallError):
    """An argument failed validation; the detail names the field and the constraint."""

    code = "invalid_argument"


class InterfaceMismatch(CallError):
    """The caller's interface (name or version hash) differs from the object's."""

    code = "interface_mismatch"


class NameTaken(CallError):
    """An object of that name is already running; a second one may not take the name."""

    code = "name_taken"


class RemoteError(CallError):
    """The operation raised an exception its IDL does not declare.

    ``remote_type`` is the remote exception's class name, ``remote_traceback`` its formatted
    traceback.
    """

    code = "remote_error"

    def __init__(
        self,
        object_name: str,
        operation: str,
        detail: str,
        remote_type: str = "",
        remote_traceback: str = "",
    ) -> None:
        super().__init__(object_name, operation, detail)
        self.remote_type = remote_type
        self.remote_traceback = remote_traceback

    def __str__(self) -> str:
        text = super().__str__()
        if self.remote_traceback:
            text += "\n--- remote traceback ---\n" + self.remote_traceback.rstrip()
        return text


class IdlException(O2ca2Error):
    """Base of every exception declared in IDL.

    A generated subclass sets ``idl_name`` (fully scoped, e.g. ``actuators::OutOfRange``) and
    ``fields_model`` (the pydantic model of its members). Construct it with the members as
    keywords: ``OutOfRange(value=2000.0, limit=1500.0)``; ``exc.fields`` is the validated model
    and each member is also an attribute.
    """

    idl_name: ClassVar[str] = ""
    fields_model: ClassVar[type[BaseModel]]

    def __init__(self, **members: Any) -> None:
        fields = self.fields_model(**members)
        object.__setattr__(self, "fields", fields)
        super().__init__(self._describe(fields))

    def __getattr__(self, name: str) -> Any:
        fields = self.__dict__.get("fields")
        if fields is not None and name in type(fields).model_fields:
            return getattr(fields, name)
        raise AttributeError(name)

    @classmethod
    def _describe(cls, fields: BaseModel) -> str:
        members = ", ".join(f"{k}={v!r}" for k, v in fields.model_dump().items())
        return f"{cls.idl_name or cls.__name__}({members})"


class IdlError(O2ca2Error):
    """The IDL compiler rejected its input.

    ``str(err)`` is ``path:line:col: message`` followed by the offending line and a caret.
    """

    def __init__(
        self,
        message: str,
        path: str = "<string>",
        line: int = 0,
        column: int = 0,
        source_line: str = "",
    ) -> None:
        self.message, self.path, self.line, self.column = message, path, line, column
        self.source_line = source_line
        text = f"{path}:{line}:{column}: {message}"
        if source_line:
            text += f"\n    {source_line}\n    {' ' * max(column - 1, 0)}^"
        super().__init__(text)


class ConfigError(O2ca2Error):
    """A configuration or deployment file is wrong; the message names the file and the field."""
