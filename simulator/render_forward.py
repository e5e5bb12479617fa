"""The forward colour camera: blue tank, red sphere, water attenuation, shading and noise.

Method (≈ 2–3 ms at 384×288), output ``uint8`` BGR (OpenCV order), (H, W, 3):

1. Background, ray-cast at 1/``forward_background_scale`` resolution and upsampled: each
   pixel's ray (eq. 6.1–6.3, so distortion included) hits the tank wall (light-blue paint),
   the floor (the coded pattern, pre-averaged to 1 cm) or the water surface (bright inside
   Snell's window, the reflected tank outside it). Per channel ``c`` (B, G, R):
   ``L_c = ρ_c · E · e^{−a_c d} + B∞_c (1 − e^{−a_c d})`` with range ``d``.
2. Target: exact per-pixel ray–sphere intersection inside the sphere's projected bounding
   box (so its image has the right size, position and distortion anywhere in the frame),
   anti-aliased silhouette, Lambert shading with daylight from above (the lower half is
   darker), the same attenuation at the hit distance — red is absorbed fastest, so the
   sphere's saturation drops with distance, as the thesis's two-phase segmentation expects.
3. Vignetting, sensor noise from a seeded bank, quantization.
"""

from __future__ import annotations

import copy
import math

import cv2
import numpy as np
from numpy.typing import NDArray

from simulator._kernels import background_rays, sphere_patch
from simulator.camera_model import CameraModel
from simulator.imaging import NoiseBank, finish, vignetting_map
from simulator.params import CameraRenderParams, TankParams, TargetParams, WaterParams
from simulator.render_floor import floor_texture

__all__ = ["ForwardRenderer"]

WALL_BGR = (0.80, 0.62, 0.30)
"""Reflectance of the painted tank wall, B, G, R. [assumed] light blue"""
FLOOR_TINT_BGR = (1.0, 0.97, 0.92)
"""Tint of the (white/grey/black) floor print. [assumed]"""
SKY_RADIANCE = 1.25
"""Radiance of the surface inside Snell's window (relative to a white lit surface). [assumed]"""
SNELL_COS = math.cos(math.asin(1.0 / 1.33))
"""cos of Snell's window half-angle (48.8°) for water n = 1.33."""
AMBIENT, DIFFUSE = 0.6, 0.6
"""Daylight on the target: ambient part and Lambert part (light from straight above). [assumed]"""
DAYLIGHT_FADE_PER_M = 0.25
"""Fall of the daylight on the target with its depth [1/m]. [assumed]"""


class ForwardRenderer:
    """Renders frames of one forward camera."""

    def __init__(
        self,
        camera: CameraModel,
        render: CameraRenderParams,
        water: WaterParams,
        tank: TankParams,
        target: TargetParams,
        rng: np.random.Generator,
    ) -> None:
        self.camera, self.render_params, self.water, self.tank = camera, render, water, tank
        self.target_params = target
        intr = camera.intrinsics
        self._w, self._h = intr.width_px, intr.height_px
        sc = render.forward_background_scale
        lw, lh = -(-self._w // sc), -(-self._h // sc)
        u = (np.arange(lw) + 0.5) * sc - 0.5
        v = (np.arange(lh) + 0.5) * sc - 0.5
        uu, vv = np.meshgrid(u, v)
        xl, yl = intr.pixels_to_rays(uu, vv)
        self._low_shape = (lh, lw)
        self._rays_low = np.stack([xl, yl, np.ones_like(xl)], axis=-1).reshape(-1, 3)
        self._exposure = 255.0 * render.gain
        self._exp_low = (self._exposure * vignetting_map(intr, render.vignetting, sc)).ravel()
        self._exp_low = self._exp_low.astype(np.float64)
        self._rx, self._ry = intr.ray_grid()
        self._exp_full = (self._exposure * vignetting_map(intr, render.vignetting)).astype(
            np.float64
        )
        self._wall, self._tint = np.array(WALL_BGR), np.array(FLOOR_TINT_BGR)
        self._refl = np.array(target.reflectance_bgr, dtype=float)
        self._atten = np.array(water.attenuation_bgr_per_m)
        self._veil = np.array(water.veil_bgr)
        tex = floor_texture(render.floor_texture_mm_per_px, tank.radius_m)
        n = max(8, round(tex.shape[0] * render.floor_texture_mm_per_px / 10.0))  # 1 cm/px
        self._floor_cm = cv2.resize(tex, (n, n), interpolation=cv2.INTER_AREA).astype(np.float32)
        self._floor_cm_mm = tex.shape[0] * render.floor_texture_mm_per_px / n
        self._noise = (
            NoiseBank((self._h, self._w, 3), render.noise_sigma_dn, rng)
            if render.noise_sigma_dn > 0
            else None
        )
        self._warm_up()

    def _warm_up(self) -> None:
        """Load (or compile) the sphere kernel for both array layouts a frame can pass it.

        The target's box is a view of the per-pixel arrays: strided when it is narrower than the
        image, contiguous when it spans the full width (a close target), and numba compiles one
        version per layout. Compiled lazily, the contiguous one was built during the first frame
        of a close target: that frame took 1.4 s (measured; the simulator's process held the GIL
        meanwhile). Two 2-row patches, rendered into scratch, make both exist beforehand.
        """
        scratch = np.zeros((2, self._w, 3), dtype=np.float32)
        centre, up = np.array([0.0, 0.0, 1.0]), np.array([0.0, -1.0, 0.0])
        for cols in (slice(0, 2), slice(0, self._w)):
            sphere_patch(
                self._rx[0:2, cols],
                self._ry[0:2, cols],
                centre,
                0.1,
                1e-3,
                up,
                AMBIENT,
                DIFFUSE,
                1.0,
                self._refl,
                self._atten,
                self._veil,
                self._exp_full[0:2, cols],
                scratch[:, cols],
            )

    def reseeded(self, rng: np.random.Generator) -> ForwardRenderer:
        """A renderer of the same camera and scene whose sensor noise comes from ``rng`` (what a
        new one built with ``rng`` would render, without recomputing the camera geometry)."""
        other = copy.copy(self)
        if self._noise is not None:
            other._noise = NoiseBank(self._noise.shape, self.render_params.noise_sigma_dn, rng)
        return other

    # ------------------------------------------------------------------ background
    def _background(self, r_tc: NDArray, c: NDArray) -> NDArray:
        """Low-resolution background radiance [DN], (lh·lw, 3) float32 BGR."""
        out = np.empty((len(self._rays_low), 3), dtype=np.float32)
        background_rays(
            self._rays_low,
            r_tc,
            c,
            self.tank.radius_m,
            self.tank.depth_m,
            self._wall,
            self._tint,
            self._floor_cm,
            self._floor_cm_mm / 1000.0,
            self.render_params.floor_illumination_range,
            SKY_RADIANCE,
            SNELL_COS,
            self._atten,
            self._veil,
            self._exp_low,
            out,
        )
        return out

    # ------------------------------------------------------------------ target
    def _target_box(self, centre_c: NDArray, radius: float) -> tuple[int, int, int, int] | None:
        """Pixel bounding box (u0, v0, u1, v1), exclusive ends, of the sphere's image."""
        dist = float(np.linalg.norm(centre_c))
        if dist <= radius * 1.001 or centre_c[2] <= 0:
            return None
        axis = centre_c / dist
        half = math.asin(radius / dist)
        helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        e1 = np.cross(axis, helper)
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(axis, e1)
        ang = np.linspace(0.0, 2 * math.pi, 24, endpoint=False)
        rim = math.cos(half) * axis[None, :] + math.sin(half) * (
            np.cos(ang)[:, None] * e1 + np.sin(ang)[:, None] * e2
        )
        if np.any(rim[:, 2] <= 1e-3):  # silhouette reaches behind the camera: whole image
            return 0, 0, self._w, self._h
        u, v = self.camera.intrinsics.rays_to_pixels(rim[:, 0] / rim[:, 2], rim[:, 1] / rim[:, 2])
        u0 = max(0, math.floor(u.min()) - 2)
        v0 = max(0, math.floor(v.min()) - 2)
        u1 = min(self._w, math.ceil(u.max()) + 3)
        v1 = min(self._h, math.ceil(v.max()) + 3)
        return (u0, v0, u1, v1) if u0 < u1 and v0 < v1 else None

    def _draw_target(self, img: NDArray, r_tc: NDArray, c: NDArray, target_t: NDArray) -> int:
        """Composite the sphere into ``img`` (float32 BGR [DN]) in place; returns its pixels."""
        radius = self.target_params.diameter_m / 2
        s = r_tc.T @ (np.asarray(target_t, dtype=float) - c)  # centre in {C}
        box = self._target_box(s, radius)
        if box is None:
            return 0
        u0, v0, u1, v1 = box
        intr = self.camera.intrinsics
        up = r_tc.T @ np.array([0.0, 0.0, -1.0])  # "up" ({T} −z) in {C}
        return int(
            sphere_patch(
                self._rx[v0:v1, u0:u1],
                self._ry[v0:v1, u0:u1],
                s,
                radius,
                1.0 / (intr.f_mm * intr.ku_px_per_mm),
                up,
                AMBIENT,
                DIFFUSE,
                math.exp(-DAYLIGHT_FADE_PER_M * float(target_t[2])),
                self._refl,
                self._atten,
                self._veil,
                self._exp_full[v0:v1, u0:u1],
                img[v0:v1, u0:u1],
            )
        )

    # ------------------------------------------------------------------ frame
    def render(self, eta: NDArray, target_t: NDArray | None) -> NDArray[np.uint8]:
        """One BGR frame for pose ``η`` and target centre ``target_t`` in {T} (None: no target)."""
        r_tc, c = self.camera.pose_in_tank(eta)
        bg = self._background(r_tc, c).astype(np.float32).reshape(*self._low_shape, 3)
        img = cv2.resize(bg, (self._w, self._h), interpolation=cv2.INTER_LINEAR)
        if target_t is not None:
            self._draw_target(img, r_tc, c, np.asarray(target_t, dtype=float))
        if self.render_params.blur_sigma_px > 0:
            img = cv2.GaussianBlur(img, (3, 3), self.render_params.blur_sigma_px)
        return finish(img, self._noise.sample() if self._noise is not None else None)
