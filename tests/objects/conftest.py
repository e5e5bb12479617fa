"""Fixtures shared by the object tests."""

from __future__ import annotations

import time
from typing import Any

import pytest


class SlowSystem:
    """A system double that counts subscriptions (``watch``); each takes a while, like a
    transport round trip, so that threads subscribing together overlap."""

    def __init__(self) -> None:
        self.watches = 0

    def watch(self, target: str, topic: str, callback: Any, interface: Any) -> Any:
        self.watches += 1
        time.sleep(0.05)
        return self

    def undeclare(self) -> None:
        pass


@pytest.fixture
def slow_system() -> SlowSystem:
    return SlowSystem()
