"""Shared fixtures: the simulator's true cameras and renderers (built once per test session), and
the fresh implementations the generated stub tests drive (``*_impl``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from objects.sensors.localization.service import LocalizationObject
from objects.sensors.target_tracking.service import TargetTrackingObject
from objects.sensors.water_leakage import WaterLeakage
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


# ---------------------------------------------------------------- generated stub tests


@dataclass
class _WaterSensors:
    """A water-sensors device double: five dry sensors."""

    wet: list[bool] = field(default_factory=lambda: [False] * 5)

    def read(self) -> Any:
        return self


class _NoCamera:
    """A camera device double that is never asked (the stub tests disable ``step``)."""

    def grab(self) -> Any:
        raise RuntimeError("no camera in the stub tests")


@pytest.fixture
def water_leakage_impl() -> WaterLeakage:
    return WaterLeakage(_WaterSensors())


@pytest.fixture
def localization_impl() -> LocalizationObject:
    return LocalizationObject(camera=_NoCamera())


@pytest.fixture
def target_tracking_impl() -> TargetTrackingObject:
    return TargetTrackingObject(camera=_NoCamera())
