"""Shared helpers of the SONQL tests."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from objects.controllers.sonql import SONQL, SONQLConfig


def agents_after_same_steps(kernel_a: str | None, kernel_b: str) -> tuple[SONQL, SONQL]:
    """Two mountain-car agents (same seed; ``None`` = the default kernel) after the same 60
    random steps, for comparing kernels through the agent API."""
    base = dict(state_low=(-1.2, -0.07), state_high=(0.5, 0.07), actions=(-1.0, 0.0, 1.0), seed=1)
    a = SONQL(SONQLConfig(**base) if kernel_a is None else SONQLConfig(**base, kernel=kernel_a))  # type: ignore[arg-type]
    b = SONQL(SONQLConfig(**base, kernel=kernel_b))  # type: ignore[arg-type]
    rng = np.random.default_rng(0)
    for _ in range(60):
        s = (float(rng.uniform(-1.2, 0.5)), float(rng.uniform(-0.07, 0.07)))
        a.step(s, -1.0)
        b.step(s, -1.0)
    return a, b


@pytest.fixture
def kernel_pair() -> Callable[[str | None, str], tuple[SONQL, SONQL]]:
    """:func:`agents_after_same_steps`, for tests."""
    return agents_after_same_steps
