"""Set-points older than the maximum age read as zero."""

from __future__ import annotations

import math

import pytest

from objects.controllers.watchdog import SetpointWatchdog


def test_fresh_then_stale() -> None:
    dog = SetpointWatchdog(3, max_age_s=1.0)
    assert dog.read(0.0).stale
    dog.set((0.2, 0.0, -0.1), now_s=10.0)
    fresh = dog.read(10.9)
    assert not fresh.stale and fresh.values == (0.2, 0.0, -0.1)
    assert fresh.age_s == pytest.approx(0.9)
    stale = dog.read(11.01)
    assert stale.stale and stale.values == (0.0, 0.0, 0.0)


def test_clear_and_validation() -> None:
    dog = SetpointWatchdog(2)
    dog.set((1.0, 1.0), 0.0)
    dog.clear()
    assert dog.read(0.0).stale
    with pytest.raises(ValueError, match="expected 2"):
        dog.set((1.0,), 0.0)
    with pytest.raises(ValueError, match="finite"):
        dog.set((math.nan, 0.0), 0.0)
    with pytest.raises(ValueError, match="max_age_s"):
        dog.max_age_s = 0.0
