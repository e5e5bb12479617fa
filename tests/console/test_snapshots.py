"""Snapshots of the four main screens as plain text, on a system with no objects (so the screens
are deterministic). Regenerate after an intended layout change with

    O2CA2_UPDATE_SNAPSHOTS=1 pytest tests/console/test_snapshots.py
"""

from __future__ import annotations

import asyncio
import os
import re
import time
from pathlib import Path

import pytest
from console_helpers import screen_text

from o2ca2.console.app import ConsoleApp
from o2ca2.console.backend import Backend
from o2ca2.testing import memory_system

SNAPSHOTS = Path(__file__).with_name("snapshots")
_CLOCK = re.compile(r"\d\d:\d\d:\d\d")


def _normalize(text: str) -> str:
    return "\n".join(_CLOCK.sub("HH:MM:SS", line.rstrip()) for line in text.splitlines()) + "\n"


@pytest.mark.timeout(60)
def test_main_screens_match_their_snapshots() -> None:
    screens: dict[str, str] = {}

    async def run(backend: Backend) -> None:
        app = ConsoleApp(backend, refresh_s=0.1)
        async with app.run_test(size=(120, 36)) as pilot:
            deadline = time.monotonic() + 10.0
            while backend.naming_ok is None:
                assert time.monotonic() < deadline
                await pilot.pause(0.05)
            for key, tab in (("1", "objects"), ("2", "control"), ("3", "teleop"), ("4", "monitor")):
                await pilot.press(key)
                await pilot.pause(0.4)
                screens[tab] = _normalize(screen_text(app))

    with memory_system() as harness:
        asyncio.run(run(Backend(harness.client, poll_s=0.1)))
    update = os.environ.get("O2CA2_UPDATE_SNAPSHOTS") == "1"
    for tab, text in screens.items():
        path = SNAPSHOTS / f"{tab}.txt"
        if update or not path.exists():
            path.parent.mkdir(exist_ok=True)
            path.write_text(text, encoding="utf-8")
        assert text == path.read_text(encoding="utf-8"), f"{tab} screen changed (see {path})"
