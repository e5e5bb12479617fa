"""What generated IDL modules import besides pydantic: base models and named integer types.

Generated code only refers to the names in ``__all__``; they are part of the compiler's output
contract (see ``docs/idl.md``). Integer kinds are ``int`` with their IDL range; characters are
one-character strings.
"""

from __future__ import annotations

import warnings
from typing import Annotated, Any, ClassVar

from annotated_types import Len, MaxLen
from pydantic import BaseModel, ConfigDict, Field, model_validator
from pydantic._internal._model_construction import ModelMetaclass

__all__ = [
    "Char",
    "IdlStruct",
    "IdlUnion",
    "Int8",
    "Int16",
    "Int32",
    "Int64",
    "Len",
    "MaxLen",
    "Octet",
    "UInt8",
    "UInt16",
    "UInt32",
    "UInt64",
    "WChar",
]

Int8 = Annotated[int, Field(ge=-(2**7), le=2**7 - 1)]
UInt8 = Annotated[int, Field(ge=0, le=2**8 - 1)]
Int16 = Annotated[int, Field(ge=-(2**15), le=2**15 - 1)]
UInt16 = Annotated[int, Field(ge=0, le=2**16 - 1)]
Int32 = Annotated[int, Field(ge=-(2**31), le=2**31 - 1)]
UInt32 = Annotated[int, Field(ge=0, le=2**32 - 1)]
Int64 = Annotated[int, Field(ge=-(2**63), le=2**63 - 1)]
UInt64 = Annotated[int, Field(ge=0, le=2**64 - 1)]
Octet = UInt8
Char = Annotated[str, Field(min_length=1, max_length=1)]
WChar = Annotated[str, Field(min_length=1, max_length=1)]


class _ModelMeta(ModelMetaclass):
    """Creates generated models without pydantic's "shadows an attribute" warning.

    IDL members may be called like pydantic v1's deprecated methods (``json``, ``copy``,
    ``schema``, ``validate``): the field then shadows the method on that model, as the IDL asks.
    """

    def __new__(mcs, name: str, bases: tuple[type, ...], namespace: dict[str, Any], **kwargs: Any):
        with warnings.catch_warnings():
            warnings.filterwarnings(
                "ignore", message=r"Field name .* shadows an attribute", category=UserWarning
            )
            return super().__new__(mcs, name, bases, namespace, **kwargs)


class IdlStruct(BaseModel, metaclass=_ModelMeta):
    """Base of every generated struct, exception-members and operation-argument model.

    Unknown fields are rejected; assignments are validated; a member named like a Python keyword
    is the field ``name_`` with the IDL name as its alias (used in JSON and accepted on input);
    ``sequence<octet>`` travels as base64
    in JSON; infinities and NaN travel as the JSON extensions ``Infinity`` / ``NaN``.
    """

    model_config = ConfigDict(
        extra="forbid",
        validate_assignment=True,
        strict=False,
        ser_json_bytes="base64",
        val_json_bytes="base64",
        ser_json_inf_nan="constants",
        use_attribute_docstrings=True,
        validate_by_name=True,
        validate_by_alias=True,
        serialize_by_alias=True,
    )


class IdlUnion(IdlStruct):
    """Base of every generated discriminated union.

    A union is a model with a ``discriminator`` field and one optional field per branch; exactly
    the branch the discriminator selects is set, every other branch is ``None``. Its JSON form is
    ``{"discriminator": 2, "square": {...}}`` (other branches may be omitted or ``null``).
    Generated subclasses set ``_branches`` (label → branch name) and ``_default_branch``.
    """

    _branches: ClassVar[dict[Any, str]] = {}
    _default_branch: ClassVar[str | None] = None
    _branch_names: ClassVar[tuple[str, ...]] = ()

    @model_validator(mode="before")
    @classmethod
    def _unset_other_branches(cls, data: Any) -> Any:
        """When any branch or the discriminator is given, missing branches are ``None``."""
        if not isinstance(data, dict):
            return data
        fields = cls.model_fields
        keys = {name: fields[name].alias or name for name in cls._branch_names}
        given = set(data)
        if "discriminator" in given or any(n in given or a in given for n, a in keys.items()):
            unset = {a: None for n, a in keys.items() if n not in given and a not in given}
            data = {**unset, **data}
        return data

    @model_validator(mode="after")
    def _check_active_branch(self) -> IdlUnion:
        active = self.active_branch()
        for name in self._branch_names:
            value = getattr(self, name)
            if name == active and value is None:
                raise ValueError(
                    f"branch '{name}' must be set when discriminator is {self.discriminator!r}"
                )
            if name != active and value is not None:
                raise ValueError(
                    f"branch '{name}' must not be set when discriminator is {self.discriminator!r}"
                )
        return self

    def active_branch(self) -> str | None:
        """The name of the branch the discriminator selects (``None``: no branch)."""
        return self._branches.get(self.discriminator, self._default_branch)  # type: ignore[attr-defined]

    def active_value(self) -> Any:
        """The value of the active branch (``None`` when no branch is selected)."""
        active = self.active_branch()
        return getattr(self, active) if active else None
