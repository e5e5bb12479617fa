"""Shared fixtures: the simulator's true cameras and renderers (built once per test session)."""

from __future__ import annotations

import numpy as np
import pytest

from simulator.camera_model import CameraModel, default_downward_camera, default_forward_camera
from simulator.params import CameraRenderParams, TankParams, TargetParams, WaterParams
from simulator.render_floor import DownwardRenderer
from simulator.render_forward import ForwardRenderer


@pytest.fixture(scope="session")
def downward_camera() -> CameraModel:
    return default_downward_camera()


@pytest.fixture(scope="session")
def forward_camera() -> CameraModel:
    return default_forward_camera()


@pytest.fixture(scope="session")
def floor_renderer(downward_camera: CameraModel) -> DownwardRenderer:
    return DownwardRenderer(
        downward_camera, CameraRenderParams(), WaterParams(), TankParams(), np.random.default_rng(1)
    )


@pytest.fixture(scope="session")
def clean_floor_renderer(downward_camera: CameraModel) -> DownwardRenderer:
    params = CameraRenderParams(noise_sigma_dn=0.0)
    return DownwardRenderer(
        downward_camera, params, WaterParams(), TankParams(), np.random.default_rng(2)
    )


@pytest.fixture(scope="session")
def forward_renderer(forward_camera: CameraModel) -> ForwardRenderer:
    return ForwardRenderer(
        forward_camera,
        CameraRenderParams(),
        WaterParams(),
        TankParams(),
        TargetParams(),
        np.random.default_rng(3),
    )
