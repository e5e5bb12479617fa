"""Numba kernels of the forward camera (per-ray loops; compiled once and cached on disk).

Units: metres, radiance in DN (0…255 scale before noise). Arrays are float64 unless noted.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["background_rays", "sphere_patch"]


@numba.njit(cache=True, fastmath=True, nogil=True)
def _bilinear(tex: np.ndarray, col: float, row: float) -> float:
    n0, n1 = tex.shape
    if col < 0.0:
        col = 0.0
    if row < 0.0:
        row = 0.0
    if col > n1 - 1.001:
        col = n1 - 1.001
    if row > n0 - 1.001:
        row = n0 - 1.001
    c0, r0 = int(col), int(row)
    fc, fr = col - c0, row - r0
    top = tex[r0, c0] * (1.0 - fc) + tex[r0, c0 + 1] * fc
    bot = tex[r0 + 1, c0] * (1.0 - fc) + tex[r0 + 1, c0 + 1] * fc
    return top * (1.0 - fr) + bot * fr


@numba.njit(cache=True, fastmath=True, nogil=True)
def background_rays(
    rays: np.ndarray,  # (n, 3) ray directions in {C}, not normalized
    r_tc: np.ndarray,  # (3, 3)
    cam: np.ndarray,  # (3,) focal point in {T}
    radius: float,
    depth: float,
    wall_bgr: np.ndarray,  # (3,)
    floor_tint: np.ndarray,  # (3,)
    floor_tex: np.ndarray,  # (m, m) float32 reflectance ×255, 1 px = floor_px_m
    floor_px_m: float,
    illum_range: float,
    sky: float,
    snell_cos: float,
    atten: np.ndarray,  # (3,) [1/m]
    veil: np.ndarray,  # (3,)
    exposure: np.ndarray,  # (n,) exposure × vignetting [DN]
    out: np.ndarray,  # (n, 3) float32
) -> None:
    """Ray-cast the empty tank (wall, floor with the pattern, surface) for every ray."""
    n = rays.shape[0]
    for k in range(n):
        x = r_tc[0, 0] * rays[k, 0] + r_tc[0, 1] * rays[k, 1] + r_tc[0, 2] * rays[k, 2]
        y = r_tc[1, 0] * rays[k, 0] + r_tc[1, 1] * rays[k, 1] + r_tc[1, 2] * rays[k, 2]
        z = r_tc[2, 0] * rays[k, 0] + r_tc[2, 1] * rays[k, 1] + r_tc[2, 2] * rays[k, 2]
        norm = math.sqrt(x * x + y * y + z * z)
        x, y, z = x / norm, y / norm, z / norm
        a = x * x + y * y
        t_wall = 1e9
        if a > 1e-12:
            b = cam[0] * x + cam[1] * y
            cc = cam[0] * cam[0] + cam[1] * cam[1] - radius * radius
            disc = b * b - a * cc
            if disc < 0.0:
                disc = 0.0
            t_wall = (-b + math.sqrt(disc)) / a
        t_floor = (depth - cam[2]) / z if z > 1e-9 else 1e9
        t_surf = -cam[2] / z if z < -1e-9 else 1e9
        r0 = r1 = r2 = 0.0
        if t_floor <= t_wall and t_floor <= t_surf:
            t = t_floor
            hx, hy = cam[0] + t * x, cam[1] + t * y
            val = _bilinear(
                floor_tex, (hx + radius) / floor_px_m - 0.5, (hy + radius) / floor_px_m - 0.5
            )
            rho2 = (hx * hx + hy * hy) / (radius * radius)
            if rho2 > 1.0:
                rho2 = 1.0
            e = val / 255.0 * (1.0 - illum_range * rho2)
            r0, r1, r2 = e * floor_tint[0], e * floor_tint[1], e * floor_tint[2]
        elif t_surf < t_wall:
            t = t_surf
            if -z > snell_cos:
                r0 = r1 = r2 = sky
            else:
                r0, r1, r2 = 0.35 * wall_bgr[0], 0.35 * wall_bgr[1], 0.35 * wall_bgr[2]
        else:
            t = t_wall
            e = 0.85 * math.exp(-0.4 * (cam[2] + t * z))
            r0, r1, r2 = e * wall_bgr[0], e * wall_bgr[1], e * wall_bgr[2]
        if t > 20.0:
            t = 20.0
        ex = exposure[k]
        tr = math.exp(-atten[0] * t)
        out[k, 0] = ex * (r0 * tr + veil[0] * (1.0 - tr))
        tr = math.exp(-atten[1] * t)
        out[k, 1] = ex * (r1 * tr + veil[1] * (1.0 - tr))
        tr = math.exp(-atten[2] * t)
        out[k, 2] = ex * (r2 * tr + veil[2] * (1.0 - tr))


@numba.njit(cache=True, fastmath=True, nogil=True)
def sphere_patch(
    rx: np.ndarray,  # (h, w) ray slopes X/Z of the patch's pixels
    ry: np.ndarray,  # (h, w) ray slopes Y/Z
    centre: np.ndarray,  # (3,) sphere centre in {C}
    radius: float,
    px_m_per_m: float,  # pixel size at unit distance [m/m]
    up: np.ndarray,  # (3,) "up" in {C}
    ambient: float,
    diffuse: float,
    light_scale: float,
    refl: np.ndarray,  # (3,) BGR
    atten: np.ndarray,
    veil: np.ndarray,
    exposure: np.ndarray,  # (h, w) exposure × vignetting [DN]
    img: np.ndarray,  # (h, w, 3) float32, composited in place
) -> int:
    """Composite an anti-aliased, shaded, attenuated sphere; returns covered pixel count."""
    h, w = rx.shape
    s2 = centre[0] ** 2 + centre[1] ** 2 + centre[2] ** 2
    px_m = math.sqrt(s2) * px_m_per_m
    covered = 0
    for i in range(h):
        for j in range(w):
            dn = math.sqrt(rx[i, j] ** 2 + ry[i, j] ** 2 + 1.0)
            dx, dy, dz = rx[i, j] / dn, ry[i, j] / dn, 1.0 / dn
            proj = dx * centre[0] + dy * centre[1] + dz * centre[2]
            perp2 = s2 - proj * proj
            if perp2 < 0.0:
                perp2 = 0.0
            cover = (radius - math.sqrt(perp2)) / px_m + 0.5
            if cover <= 0.0 or proj <= 0.0:
                continue
            if cover > 1.0:
                cover = 1.0
            disc = radius * radius - perp2
            t = proj - math.sqrt(disc) if disc > 0.0 else proj
            nx = (t * dx - centre[0]) / radius
            ny = (t * dy - centre[1]) / radius
            nz = (t * dz - centre[2]) / radius
            lam = nx * up[0] + ny * up[1] + nz * up[2]
            if lam < 0.0:
                lam = 0.0
            light = (ambient + diffuse * lam) * light_scale
            ex = exposure[i, j]
            for ch in range(3):
                tr = math.exp(-atten[ch] * t)
                val = ex * (light * refl[ch] * tr + veil[ch] * (1.0 - tr))
                img[i, j, ch] = (1.0 - cover) * img[i, j, ch] + cover * val
            covered += 1
    return covered
