"""Key expressions: the o2ca2 key scheme (docs/protocol.md §2) and Zenoh-style wildcard matching.

Keys are ``/``-separated chunks. ``*`` matches exactly one chunk, ``**`` zero or more chunks; both
may appear on either side (intersection, as Zenoh defines it for whole-chunk wildcards).
"""

from __future__ import annotations

import re
from functools import lru_cache

__all__ = ["Keys", "check_name", "intersects"]

_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.\-]*$")


def check_name(name: str) -> str:
    """Return ``name`` if it is a valid object name (letters, digits, ``_ . -``), else raise."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise ValueError(
            f"invalid object name {name!r}: use letters, digits, '_', '.', '-' (no '/', '*', '@')"
        )
    return name


@lru_cache(maxsize=4096)
def _chunks(key: str) -> tuple[str, ...]:
    return tuple(key.split("/"))


def intersects(a: str, b: str) -> bool:
    """True when key expressions ``a`` and ``b`` have at least one key in common."""
    return _match(_chunks(a), _chunks(b))


@lru_cache(maxsize=8192)
def _match(a: tuple[str, ...], b: tuple[str, ...]) -> bool:
    if not a:
        return all(c == "**" for c in b)
    if not b:
        return all(c == "**" for c in a)
    if a[0] == "**":
        return _match(a[1:], b) or _match(a, b[1:])
    if b[0] == "**":
        return _match(a, b[1:]) or _match(a[1:], b)
    if a[0] == "*" or b[0] == "*" or a[0] == b[0]:
        return _match(a[1:], b[1:])
    return False


class Keys:
    """The key expressions of one system (``prefix``, default ``o2ca2``); see docs/protocol.md."""

    def __init__(self, prefix: str = "o2ca2") -> None:
        self.prefix = prefix

    def object_root(self, name: str) -> str:
        """``<prefix>/obj/<name>``: the key prefix of everything an object serves and publishes."""
        return f"{self.prefix}/obj/{name}"

    def call(self, root: str, operation: str) -> str:
        """Key of an IDL operation: ``<root>/call/<operation>``."""
        return f"{root}/call/{operation}"

    def meta(self, root: str, service: str) -> str:
        """Key of a built-in meta-service: ``<root>/meta/<service>``."""
        return f"{root}/meta/{service}"

    def attribute(self, root: str, attribute: str) -> str:
        """Key a published attribute is put on: ``<root>/attr/<attribute>``."""
        return f"{root}/attr/{attribute}"

    def notification(self, root: str, kind: str) -> str:
        """Key a notification is put on: ``<root>/notify/<kind>``."""
        return f"{root}/notify/{kind}"

    def token(self, name: str) -> str:
        """Liveliness token of a running object: ``<prefix>/alive/<name>``."""
        return f"{self.prefix}/alive/{name}"

    def tokens(self) -> str:
        """Key expression of every object's liveliness token."""
        return f"{self.prefix}/alive/*"

    def name_from_token(self, key: str) -> str:
        """The object name in a liveliness token key."""
        return key.rsplit("/", 1)[-1]

    def warm_up(self) -> str:
        """The key a session's warm-up message goes to (no o2ca2 entity subscribes to it)."""
        return f"{self.prefix}/warm-up"

    def naming_root(self, service_prefix: str = "ns") -> str:
        """Shared root every name-server replica answers on: ``<prefix>/<service_prefix>``."""
        return f"{self.prefix}/{service_prefix}"
