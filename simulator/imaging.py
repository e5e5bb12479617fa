"""Image-formation helpers shared by both cameras: noise bank, vignetting, finishing to uint8."""

from __future__ import annotations

import threading
from typing import ClassVar

import cv2
import numpy as np
from numpy.typing import NDArray

from simulator.camera_model import Intrinsics

__all__ = ["NoiseBank", "finish", "vignetting_map"]


class NoiseBank:
    """Pre-drawn Gaussian noise, sliced at a random offset per frame (deterministic per seed).

    Drawing ``standard_normal`` for every frame costs ~20× more than slicing a bank twice the
    frame's size; consecutive frames still get different noise. The bank itself depends only on
    the frame shape and σ (drawn once per process from a fixed stream and shared); the seeded
    ``rng`` chooses the offsets, so two seeds give different noise sequences and building a
    bank for a new seed (a simulator reset) costs nothing.
    """

    CHUNK = 1 << 15
    """Values drawn per numpy call when a bank is first made (each call holds the GIL ~0.5 ms,
    so it never delays another thread of the process by more than the switch interval)."""
    _banks: ClassVar[dict[tuple[tuple[int, ...], float], NDArray[np.float32]]] = {}
    _lock: ClassVar[threading.Lock] = threading.Lock()

    def __init__(self, shape: tuple[int, ...], sigma: float, rng: np.random.Generator) -> None:
        self.shape, self.size = shape, int(np.prod(shape))
        self._rng = rng
        self._bank = self._shared(shape, float(sigma))

    @classmethod
    def _shared(cls, shape: tuple[int, ...], sigma: float) -> NDArray[np.float32]:
        key = (tuple(int(n) for n in shape), sigma)
        with cls._lock:
            bank = cls._banks.get(key)
            if bank is None:
                n = 2 * int(np.prod(shape))
                stream = np.random.default_rng(np.random.SeedSequence([0x0B5E, *key[0]]))
                bank = np.empty(n, np.float32)
                for start in range(0, n, cls.CHUNK):
                    stop = min(n, start + cls.CHUNK)
                    bank[start:stop] = stream.standard_normal(stop - start) * sigma
                bank.setflags(write=False)
                cls._banks[key] = bank
            return bank

    def sample(self) -> NDArray[np.float32]:
        """A noise image of ``shape`` (a read-only view into the bank)."""
        off = int(self._rng.integers(0, self.size))
        return self._bank[off : off + self.size].reshape(self.shape)


def vignetting_map(intr: Intrinsics, strength: float, scale: int = 1) -> NDArray[np.float32]:
    """Relative sensitivity (1 at the centre, ``1 − strength`` at the corners), cos⁴-shaped.

    ``scale`` > 1 returns the map at 1/scale resolution (for smooth low-resolution gain maps).
    """
    w, h = -(-intr.width_px // scale), -(-intr.height_px // scale)
    u = (np.arange(w) + 0.5) * scale - 0.5
    v = (np.arange(h) + 0.5) * scale - 0.5
    uu, vv = np.meshgrid(u, v)
    x, y = intr.pixels_to_rays(uu, vv)
    cos4 = 1.0 / (1.0 + x * x + y * y) ** 2
    xc, yc = intr.pixels_to_rays(np.array([-0.5]), np.array([-0.5]))
    corner = 1.0 / (1.0 + xc[0] ** 2 + yc[0] ** 2) ** 2
    t = (1.0 - cos4) / (1.0 - corner)
    return (1.0 - strength * t).astype(np.float32)


def finish(image: NDArray[np.float32], noise: NDArray[np.float32] | None) -> NDArray[np.uint8]:
    """Add sensor noise and quantize to uint8 with saturation."""
    if noise is not None:
        cv2.add(image, noise, dst=image)
    return np.clip(image, 0.0, 255.0, out=image).astype(np.uint8)
