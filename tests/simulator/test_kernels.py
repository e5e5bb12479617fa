"""The forward camera's numba kernels: they let the other threads of the process run while they
work, and no frame waits for one to be compiled.

The simulator's 10 ms physics thread shares its interpreter with both cameras' renders; a kernel
holding the GIL would keep it waiting for the whole ray loop. Each test runs a kernel on a large
input in a thread, with a switch interval far longer than the call, and checks that the main
thread, woken when the kernel starts, ran while the kernel was still working: a kernel holding
the GIL would give the main thread the interpreter only after the call had returned.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Iterator

import numpy as np
import pytest

from simulator._kernels import background_rays, sphere_patch
from simulator.camera_model import default_forward_camera
from simulator.params import CameraRenderParams, TankParams, TargetParams, WaterParams
from simulator.render_forward import ForwardRenderer

SWITCH_INTERVAL_S = 30.0
"""Longer than any kernel call here: the interpreter never takes the GIL from a running thread."""


@pytest.fixture
def long_switch_interval() -> Iterator[None]:
    before = sys.getswitchinterval()
    sys.setswitchinterval(SWITCH_INTERVAL_S)
    try:
        yield
    finally:
        sys.setswitchinterval(before)


def _main_thread_ran_during(kernel: Callable[[], object]) -> bool:
    """Start ``kernel`` in a thread; True if this thread got the interpreter before it ended."""
    started = threading.Event()
    returned = threading.Event()

    def run() -> None:
        started.set()  # wakes the main thread, which then needs the GIL
        kernel()
        returned.set()

    worker = threading.Thread(target=run)
    worker.start()
    started.wait()
    ran_during = not returned.is_set()
    worker.join()
    return ran_during


def _kernel_inputs_background(n_rays: int) -> tuple[Callable[[], object], np.ndarray]:
    rng = np.random.default_rng(0)
    rays = np.column_stack([rng.uniform(-0.5, 0.5, (n_rays, 2)), np.ones(n_rays)])
    out = np.empty((n_rays, 3), dtype=np.float32)
    args = (
        rays,
        np.eye(3),
        np.array([0.0, 0.0, 0.6]),
        2.25,
        1.5,
        np.array([0.8, 0.62, 0.3]),
        np.array([1.0, 0.97, 0.92]),
        np.full((450, 450), 200.0, dtype=np.float32),
        0.01,
        0.3,
        1.25,
        0.66,
        np.array([0.3, 0.1, 0.6]),
        np.array([0.3, 0.2, 0.1]),
        np.full(n_rays, 200.0),
        out,
    )
    return (lambda: background_rays(*args)), out


def test_background_rays_lets_other_threads_run(long_switch_interval: None) -> None:
    warm, _ = _kernel_inputs_background(10)
    warm()  # compiled or loaded before the measured call
    kernel, out = _kernel_inputs_background(2_000_000)
    assert _main_thread_ran_during(kernel)
    assert np.isfinite(out).all() and out.max() > 0  # the call did its work


def test_sphere_patch_lets_other_threads_run(long_switch_interval: None) -> None:
    def inputs(side_px: int) -> tuple[Callable[[], object], np.ndarray]:
        slopes = np.linspace(-0.3, 0.3, side_px)
        rx, ry = np.meshgrid(slopes, slopes)
        img = np.zeros((side_px, side_px, 3), dtype=np.float32)
        args = (
            rx,
            ry,
            np.array([0.0, 0.0, 1.0]),  # a sphere 1 m ahead, filling the patch's centre
            0.15,
            1e-3,
            np.array([0.0, -1.0, 0.0]),
            0.6,
            0.6,
            1.0,
            np.array([0.1, 0.1, 0.8]),
            np.array([0.3, 0.1, 0.6]),
            np.array([0.3, 0.2, 0.1]),
            np.full((side_px, side_px), 200.0),
            img,
        )
        return (lambda: sphere_patch(*args)), img

    warm, _ = inputs(4)
    warm()
    kernel, img = inputs(1500)
    assert _main_thread_ran_during(kernel)
    assert img.max() > 0  # the sphere was drawn


def test_no_frame_compiles_a_kernel() -> None:
    """Built, the forward renderer has every kernel version its frames use: a far target (a
    strided patch), one filling the image (a contiguous patch) and none compile anything new."""
    renderer = ForwardRenderer(
        default_forward_camera(),
        CameraRenderParams(),
        WaterParams(),
        TankParams(),
        TargetParams(),
        np.random.default_rng(0),
    )
    eta = np.array([0.0, 0.0, 0.6, 0.0, 0.0, 0.0])
    r_tc, camera_t = renderer.camera.pose_in_tank(eta)
    before = (len(sphere_patch.signatures), len(background_rays.signatures))
    renderer.render(eta, None)  # the background only, as at the warm-up of a live world
    for distance_m in (2.0, 1.0, 0.3, 0.2, 0.16):  # from a small patch to the whole image
        renderer.render(eta, camera_t + r_tc[:, 2] * distance_m)
    assert (len(sphere_patch.signatures), len(background_rays.signatures)) == before
