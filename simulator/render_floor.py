"""The downward B/W camera: the coded floor seen through eq. 6.1–6.3, with lighting and noise.

Method (≈ 2–3 ms at 384×288):

1. The floor is painted once into a texture of reflectances (1 mm/px, 4500² uint8), dots
   anti-aliased at sub-pixel precision (:func:`floor_texture`; shared by every renderer).
2. Each pixel's ray (distortion compensated, eq. 6.1–6.3) is constant; per frame the ray →
   floor-texture mapping is one homography (camera pose), applied with one ``remap``; so the
   lens distortion is rendered in the same resampling, without a second interpolation.
3. Radiance ``L = gain · V(u,v) · [ρ · E(x,y) · e^{−c·d} + B∞ (1 − e^{−c·d})]``: ``ρ`` the
   texture, ``E`` the indirect daylight on the floor (weaker towards the wall, a soft shadow
   under the robot), ``d`` the camera–floor range, ``V`` vignetting. The smooth factors are
   computed at ⅛ resolution and upsampled.
4. Optics blur (pre-applied to the texture), then sensor noise from a seeded noise bank,
   then 8-bit quantization.

Sunlight-shadow mode (the thesis's failure case, §6.3.4): direct sun adds caustics that move
with time and the hard shadow of the hull, so no global (or locally corrected) threshold
separates the dots from the background any more.
"""

from __future__ import annotations

import copy
import math
from functools import cache

import cv2
import numpy as np
from numpy.typing import NDArray

from simulator.camera_model import CameraModel
from simulator.imaging import NoiseBank, finish, vignetting_map
from simulator.params import CameraRenderParams, TankParams, WaterParams
from simulator.pattern import DOT_DIAMETER_M, FLOOR_Z_M, REFLECTANCE, Colour, pattern

__all__ = ["DownwardRenderer", "floor_texture", "texture_from_tank"]

_SUB = 16  # sub-pixel precision of cv2.circle (shift = 4)
WALL_REFLECTANCE = 0.30
"""Reflectance painted outside the floor disc (seen only at the rim). [assumed]"""
_CAUSTIC_WAVES = ((52.0, 14.0, 1.3), (-20.0, 61.0, 1.7), (-41.0, -47.0, 1.1))
"""Wave vectors [rad/m] and angular speeds [rad/s] of the caustic line families. [assumed]"""
SHADOW_RADIUS_M = 0.22
"""Radius of the sphere that casts the hard sun shadow (hull + thrusters) [m]. [assumed]"""


@cache
def floor_texture(
    mm_per_px: float = 1.0, radius_m: float = 2.25, blur_px: float = 1.0
) -> NDArray[np.uint8]:
    """Reflectance ×255 of the floor, ``tex[row, col]`` with col ↔ ``x_T``, row ↔ ``y_T``.

    The texture is pre-blurred by ``blur_px`` (Gaussian σ [texture px]): at the usual
    altitudes one texture pixel is about one image pixel, so this stands for the optics blur
    (and saves a per-frame blur).

    Pixel ``k`` covers ``[k s − R, (k + 1) s − R)`` for ``s = mm_per_px/1000`` [m]; see
    :func:`texture_from_tank`. Read-only and cached: built once per process (~0.2 s).
    """
    s = mm_per_px / 1000.0
    n = math.ceil(2 * radius_m / s)
    tex = np.full((n, n), round(255 * WALL_REFLECTANCE), dtype=np.uint8)
    centre = n / 2.0 * _SUB
    rad_px = radius_m / s
    cv2.circle(
        tex,
        (int(centre), int(centre)),
        int(rad_px * _SUB),
        round(255 * REFLECTANCE[Colour.NONE]),
        -1,
        cv2.LINE_AA,
        4,
    )
    p = pattern()
    r_dot = round(DOT_DIAMETER_M / 2 / s * _SUB)
    for (x, y, _), colour in zip(p.dot_xyz_m, p.dot_colours, strict=True):
        col, row = texture_from_tank(x, y, mm_per_px, radius_m)
        value = round(255 * REFLECTANCE[Colour(int(colour))])
        cv2.circle(tex, (round(col * _SUB), round(row * _SUB)), r_dot, value, -1, cv2.LINE_AA, 4)
    if blur_px > 0:
        tex = cv2.GaussianBlur(tex, (0, 0), blur_px)
    tex.setflags(write=False)
    return tex


def texture_from_tank(
    x_m: float, y_m: float, mm_per_px: float = 1.0, radius_m: float = 2.25
) -> tuple[float, float]:
    """Texture coordinates ``(col, row)`` [px] of floor point ``(x_T, y_T)`` (pixel centres)."""
    s = mm_per_px / 1000.0
    return (x_m + radius_m) / s - 0.5, (y_m + radius_m) / s - 0.5


class DownwardRenderer:
    """Renders frames of one downward camera (B/W, ``uint8`` (H, W))."""

    LOW = 8  # resolution divider of the smooth gain maps

    def __init__(
        self,
        camera: CameraModel,
        render: CameraRenderParams,
        water: WaterParams,
        tank: TankParams,
        rng: np.random.Generator,
    ) -> None:
        self.camera, self.render_params, self.water, self.tank = camera, render, water, tank
        intr = camera.intrinsics
        self._size = (intr.width_px, intr.height_px)
        self._s = render.floor_texture_mm_per_px / 1000.0
        self._tex = floor_texture(render.floor_texture_mm_per_px, tank.radius_m)
        x, y = intr.ray_grid()
        self._rays = np.dstack([x, y]).astype(np.float32)
        lw, lh = -(-intr.width_px // self.LOW), -(-intr.height_px // self.LOW)
        u = (np.arange(lw) + 0.5) * self.LOW - 0.5
        v = (np.arange(lh) + 0.5) * self.LOW - 0.5
        uu, vv = np.meshgrid(u, v)
        xl, yl = intr.pixels_to_rays(uu, vv)
        self._rays_low = np.stack([xl, yl, np.ones_like(xl)], axis=-1).reshape(-1, 3)
        self._low_shape = (lh, lw)
        self._vig_low = vignetting_map(intr, render.vignetting, self.LOW).ravel()
        self._noise = (
            NoiseBank((intr.height_px, intr.width_px), render.noise_sigma_dn, rng)
            if render.noise_sigma_dn > 0
            else None
        )

    def reseeded(self, rng: np.random.Generator) -> DownwardRenderer:
        """A renderer of the same camera and scene whose sensor noise comes from ``rng`` (what a
        new one built with ``rng`` would render, without recomputing the camera geometry)."""
        other = copy.copy(self)
        if self._noise is not None:
            other._noise = NoiseBank(self._noise.shape, self.render_params.noise_sigma_dn, rng)
        return other

    def floor_homography(self, eta: NDArray) -> NDArray:
        """3×3 map from a pixel's ray slopes ``(X/Z, Y/Z, 1)`` to texture ``(col, row, 1)``."""
        r_tc, c = self.camera.pose_in_tank(eta)
        h = FLOOR_Z_M - c[2]
        to_floor = np.vstack([h * r_tc[0] + c[0] * r_tc[2], h * r_tc[1] + c[1] * r_tc[2], r_tc[2]])
        s, rad = self._s, self.tank.radius_m
        to_tex = np.array([[1 / s, 0, rad / s - 0.5], [0, 1 / s, rad / s - 0.5], [0, 0, 1]])
        return to_tex @ to_floor

    def _gain_maps(self, eta: NDArray, sun: bool) -> tuple[NDArray, NDArray]:
        """Low-resolution multiplicative gain and additive veil maps [DN]."""
        p, w = self.render_params, self.water
        r_tc, c = self.camera.pose_in_tank(eta)
        d = self._rays_low @ r_tc.T  # (n, 3) directions in {T} of the (x, y, 1) rays
        t = (FLOOR_Z_M - c[2]) / np.maximum(d[:, 2], 1e-3)
        fx = c[0] + t * d[:, 0]
        fy = c[1] + t * d[:, 1]
        trans = np.exp(-w.attenuation_mono_per_m * t * np.sqrt((d * d).sum(axis=1)))
        rho2 = np.minimum((fx * fx + fy * fy) * (1.0 / self.tank.radius_m**2), 1.0)
        sigma = 0.12 + 0.35 * (FLOOR_Z_M - float(eta[2]))
        d2 = (fx - eta[0]) ** 2 + (fy - eta[1]) ** 2
        shade = 1.0 - p.robot_shadow_depth * np.exp(d2 * (-0.5 / (sigma * sigma)))
        exposure = 255.0 * p.gain / ((1.0 + 0.5 * p.sun_direct_gain) if sun else 1.0)
        common = exposure * self._vig_low
        gain = common * (1.0 - p.floor_illumination_range * rho2) * shade * trans
        veil = common * (w.veil_mono * (1.0 - trans))
        shape = self._low_shape
        return gain.reshape(shape).astype(np.float32), veil.reshape(shape).astype(np.float32)

    def _sunlight(self, mapx: NDArray, mapy: NDArray, eta: NDArray, time_s: float) -> NDArray:
        """Full-resolution direct-sun factor: caustics outside the hull's hard shadow."""
        p = self.render_params
        s, rad = self._s, self.tank.radius_m
        fx = (mapx + 0.5) * s - rad
        fy = (mapy + 0.5) * s - rad
        el, az = math.radians(p.sun_elevation_deg), math.radians(p.sun_azimuth_deg)
        sun = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        # caustics: a network of thin bright lines (three families of travelling, warped
        # wave crests, ~8-14 cm apart) over a dimmer base
        wx = fx + 0.025 * np.sin(23.0 * fy + 0.9 * time_s)
        wy = fy + 0.025 * np.sin(19.0 * fx - 0.7 * time_s)
        caustic = np.full_like(fx, 0.35)
        for k, (kx, ky, om) in enumerate(_CAUSTIC_WAVES):
            crest = 1.0 - np.cos(kx * wx + ky * wy + om * time_s + 2.1 * k)
            caustic += 0.9 * np.exp(crest * -6.0)
        # hard shadow: floor points whose ray towards the sun passes through the hull
        wx, wy, wz = eta[0] - fx, eta[1] - fy, eta[2] - FLOOR_Z_M
        along = -(wx * sun[0] + wy * sun[1] + wz * sun[2])
        d2 = wx * wx + wy * wy + wz * wz - along * along
        lit = ~((d2 < SHADOW_RADIUS_M**2) & (along > 0))
        return 1.0 + p.sun_direct_gain * caustic * lit

    def render(
        self, eta: NDArray, time_s: float = 0.0, sunlight: bool = False
    ) -> NDArray[np.uint8]:
        """One frame for robot pose ``η`` (``uint8``, (H, W)); ``sunlight`` for shadow mode."""
        hom = self.floor_homography(eta)
        pts = cv2.perspectiveTransform(self._rays.reshape(1, -1, 2), hom).reshape(self._rays.shape)
        mapx, mapy = pts[..., 0], pts[..., 1]
        wall = round(255 * WALL_REFLECTANCE)
        img = cv2.remap(self._tex, mapx, mapy, cv2.INTER_LINEAR, borderValue=wall)
        gain, veil = self._gain_maps(eta, sunlight)
        gain = cv2.resize(gain, self._size, interpolation=cv2.INTER_LINEAR)
        veil = cv2.resize(veil, self._size, interpolation=cv2.INTER_LINEAR)
        out = img.astype(np.float32)
        out *= gain * (1.0 / 255.0)
        if sunlight:
            out *= self._sunlight(mapx, mapy, eta, time_s).astype(np.float32)
        out += veil
        return finish(out, self._noise.sample() if self._noise is not None else None)
