"""LatencyLog: one summary line every ``every`` samples, readable back by parse_line."""

from __future__ import annotations

import logging

import pytest

from objects.controllers.latency import LatencyLog, parse_line


def test_summary_every_n_samples_and_parsed_back() -> None:
    latency = LatencyLog(3, "frames")
    assert latency.add({"result": 0.010}) == ""
    assert latency.add({"result": 0.030, "skipped": float("nan")}) == ""
    line = latency.add({"result": 0.020})
    assert line == "last 3 frames: result mean 20 ms max 30 ms (n 3)"
    assert parse_line(line) == {"result": (20.0, 30.0, 3)}
    assert latency.add({"result": 0.5}) == ""  # a new window starts


def test_log_writes_the_due_line_with_the_object_name(caplog: pytest.LogCaptureFixture) -> None:
    latency = LatencyLog(2)
    logger = logging.getLogger("test.latency")
    with caplog.at_level(logging.INFO, logger="test.latency"):
        latency.log({"wait": 0.001}, logger, "low_level_controller")
        assert caplog.messages == []
        latency.log({"wait": 0.003}, logger, "low_level_controller")
    assert caplog.messages == ["low_level_controller: last 2 steps: wait mean 2 ms max 3 ms (n 2)"]
