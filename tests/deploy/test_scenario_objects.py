"""Objects marked ``scenario: true`` start only with ``--headless`` (the main job's scenario)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from o2ca2.cli import main

ROOT = Path(__file__).resolve().parents[2]


def _groups(capsys: pytest.CaptureFixture[str], *extra: str) -> set[str]:
    argv = ["launch", str(ROOT / "deployments/uris.yaml"), "--dry-run", "--no-check", *extra]
    assert main(argv) == 0
    out = capsys.readouterr().out
    plan = json.loads(out[out.index("{") :])
    return {p["group"] for p in plan["processes"]}


def test_scenario_only_in_headless_launches(capsys: pytest.CaptureFixture[str]) -> None:
    assert "scenario" not in _groups(capsys)
    assert "scenario" in _groups(capsys, "--headless")
