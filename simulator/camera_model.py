"""Camera model of thesis eq. 6.1–6.3, camera mounts, and the camera parameter file.

Model (thesis §6.3.1, Fig. 6.7): a pinhole with first-order radial distortion. For a pixel
``(x_p, y_p)`` (columns, rows; pixel centres at integers, OpenCV convention):

* distorted sensor coordinates [mm]: ``x_d = (x_p − u0)/k_u``, ``y_d = (y_p − v0)/k_v``,
  ``r = hypot(x_d, y_d)`` (eq. 6.3);
* the ray through that pixel, in the camera frame {C}: ``X/Z = x_d (1 + k1 r²)/f`` and
  ``Y/Z = y_d (1 + k1 r²)/f`` (eq. 6.1–6.2).

So pixel → ray (distortion *compensation*) is closed form: :meth:`Intrinsics.pixels_to_rays`.
Ray → pixel (*projection*) solves ``r (1 + k1 r²) = f · hypot(X/Z, Y/Z)`` for ``r`` by Newton's
method: :meth:`Intrinsics.rays_to_pixels`. ``k1 > 0`` is barrel distortion (the usual case
for a wide underwater lens). Refraction at the port is not modelled separately: like the
thesis's underwater calibration, the parameters describe the camera *in water*.

Mounts: a camera's pose in the robot frame {R} is ``p_R = R_RC p_C + t_RC``
(:class:`Mount`). Frames and Euler angles are defined in :mod:`simulator.frames`:

* downward B/W camera: looks along ``+z_R``; its {C} axes are parallel to {R} (as eq. 6.4
  assumes), so image ``u`` (columns) runs along robot ``+x`` (forward) and image ``v`` (rows)
  along robot ``+y`` (starboard);
* forward colour camera: looks along ``+x_R``; image ``u`` runs along robot ``+y``
  (starboard, right in the picture) and image ``v`` along robot ``+z`` (down in the picture).

Parameter file: JSON written by :meth:`CameraModel.save`, read by :meth:`CameraModel.load`::

    {"format": "o2ca2.camera/1", "name": "downward", "colour": false,
     "intrinsics": {"width_px": 384, "height_px": 288, "u0_px": ..., "v0_px": ...,
                    "ku_px_per_mm": 80.0, "kv_px_per_mm": 80.0, "f_mm": ..., "k1_per_mm2": ...},
     "mount": {"position_m": [x, y, z], "rotation_robot_from_camera": [[...], [...], [...]]}}

The simulator renders with the *true* models (:func:`default_forward_camera`,
:func:`default_downward_camera`); a calibration tool may write a file with estimated ones,
which is what vision objects should load.
"""

from __future__ import annotations

import json
import math
from functools import cached_property
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field, field_validator

from simulator.frames import rotation_tank_from_robot

__all__ = [
    "FORMAT",
    "CameraModel",
    "Intrinsics",
    "Mount",
    "default_downward_camera",
    "default_forward_camera",
    "intrinsics_for_fov",
]

FORMAT = "o2ca2.camera/1"

SENSOR_WIDTH_MM = 4.8
"""Assumed sensor: 1/3" CCD, 4.8 × 3.6 mm (the thesis's analog cameras; size not given)."""
SENSOR_HEIGHT_MM = 3.6
HFOV_DEG = 57.0
"""Horizontal field of view [deg] (thesis §6.2, §6.3.1: "about 57° by 43°")."""
VFOV_DEG = 43.0
"""Vertical field of view [deg] (thesis)."""


class Intrinsics(BaseModel):
    """Intrinsic parameters of eq. 6.1–6.3 (image size, centre, scales, focal length, k1)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    width_px: int = Field(gt=0, description="image width [px]")
    height_px: int = Field(gt=0, description="image height [px]")
    u0_px: float = Field(description="image centre column u0 [px]")
    v0_px: float = Field(description="image centre row v0 [px]")
    ku_px_per_mm: float = Field(gt=0, description="horizontal scale k_u [px/mm]")
    kv_px_per_mm: float = Field(gt=0, description="vertical scale k_v [px/mm]")
    f_mm: float = Field(gt=0, description="focal distance f [mm]")
    k1_per_mm2: float = Field(description="first-order radial distortion k1 [1/mm²]")

    def pixels_to_rays(self, u_px: NDArray, v_px: NDArray) -> tuple[NDArray, NDArray]:
        """Eq. 6.1–6.3: pixels → ray slopes ``(X/Z, Y/Z)`` in {C} (distortion compensated)."""
        xd = (np.asarray(u_px, dtype=float) - self.u0_px) / self.ku_px_per_mm
        yd = (np.asarray(v_px, dtype=float) - self.v0_px) / self.kv_px_per_mm
        scale = (1.0 + self.k1_per_mm2 * (xd * xd + yd * yd)) / self.f_mm
        return xd * scale, yd * scale

    def rays_to_pixels(self, x_over_z: NDArray, y_over_z: NDArray) -> tuple[NDArray, NDArray]:
        """Inverse of :meth:`pixels_to_rays`: ray slopes → distorted pixels ``(u, v)`` [px]."""
        xu = np.asarray(x_over_z, dtype=float) * self.f_mm
        yu = np.asarray(y_over_z, dtype=float) * self.f_mm
        rho_u = np.hypot(xu, yu)
        rho = self._distorted_radius(rho_u)
        with np.errstate(invalid="ignore", divide="ignore"):
            s = np.where(rho_u > 0, rho / np.where(rho_u > 0, rho_u, 1.0), 1.0)
        return self.u0_px + self.ku_px_per_mm * xu * s, self.v0_px + self.kv_px_per_mm * yu * s

    def undistort_pixels(self, u_px: NDArray, v_px: NDArray) -> tuple[NDArray, NDArray]:
        """Distorted pixels → ideal-pinhole pixels ``u0 + f k_u X/Z`` (straight lines stay so)."""
        x, y = self.pixels_to_rays(u_px, v_px)
        return self.u0_px + self.f_mm * self.ku_px_per_mm * x, self.v0_px + (
            self.f_mm * self.kv_px_per_mm * y
        )

    def _distorted_radius(self, rho_u: NDArray) -> NDArray:
        """Solve ``r (1 + k1 r²) = rho_u`` for the distorted radius ``r`` [mm] (Newton)."""
        k1 = self.k1_per_mm2
        r = rho_u / (1.0 + k1 * rho_u * rho_u) if k1 > 0 else rho_u.copy()
        for _ in range(8):
            g = r * (1.0 + k1 * r * r) - rho_u
            dg = 1.0 + 3.0 * k1 * r * r
            r = r - g / np.where(np.abs(dg) > 1e-9, dg, 1e-9)
        return r

    def fov_deg(self) -> tuple[float, float]:
        """Horizontal and vertical field of view [deg] through the image-edge midpoints."""
        xl, _ = self.pixels_to_rays(np.array([-0.5, self.width_px - 0.5]), np.zeros(2) + self.v0_px)
        _, yt = self.pixels_to_rays(
            np.zeros(2) + self.u0_px, np.array([-0.5, self.height_px - 0.5])
        )
        h = math.degrees(math.atan(-xl[0]) + math.atan(xl[1]))
        v = math.degrees(math.atan(-yt[0]) + math.atan(yt[1]))
        return h, v

    @cached_property
    def _ray_grid(self) -> tuple[NDArray, NDArray]:
        u, v = np.meshgrid(
            np.arange(self.width_px, dtype=np.float64), np.arange(self.height_px, dtype=np.float64)
        )
        x, y = self.pixels_to_rays(u, v)
        x.setflags(write=False)
        y.setflags(write=False)
        return x, y

    def ray_grid(self) -> tuple[NDArray, NDArray]:
        """Ray slopes ``(X/Z, Y/Z)`` of every pixel centre, each (height, width), cached."""
        return self._ray_grid


def intrinsics_for_fov(
    width_px: int = 384,
    height_px: int = 288,
    hfov_deg: float = HFOV_DEG,
    vfov_deg: float = VFOV_DEG,
    principal_offset_px: tuple[float, float] = (0.0, 0.0),
) -> Intrinsics:
    """Intrinsics whose edge-midpoint fields of view are exactly ``hfov × vfov``.

    The sensor is :data:`SENSOR_WIDTH_MM` × :data:`SENSOR_HEIGHT_MM` whatever the resolution
    (so ``k_u = width_px / 4.8``); ``f`` and ``k1`` are solved from the two angles, which for
    57° × 43° on a 4:3 sensor gives a mild barrel distortion (k1 ≈ 0.014 mm⁻²).
    ``principal_offset_px`` moves (u0, v0) from the geometric centre, in pixels at this size.
    """
    a, b = SENSOR_WIDTH_MM / 2, SENSOR_HEIGHT_MM / 2
    ta, tb = math.tan(math.radians(hfov_deg / 2)), math.tan(math.radians(vfov_deg / 2))
    # a (1 + k a²) / f = ta and b (1 + k b²) / f = tb  → linear in (k, f)
    k1 = (ta * b - tb * a) / (tb * a**3 - ta * b**3)
    f = a * (1 + k1 * a * a) / ta
    return Intrinsics(
        width_px=width_px,
        height_px=height_px,
        u0_px=(width_px - 1) / 2 + principal_offset_px[0],
        v0_px=(height_px - 1) / 2 + principal_offset_px[1],
        ku_px_per_mm=width_px / SENSOR_WIDTH_MM,
        kv_px_per_mm=height_px / SENSOR_HEIGHT_MM,
        f_mm=f,
        k1_per_mm2=k1,
    )


class Mount(BaseModel):
    """Pose of a camera in {R}: ``p_R = rotation_robot_from_camera · p_C + position_m``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    position_m: tuple[float, float, float] = Field(description="focal point in {R} [m]")
    rotation_robot_from_camera: tuple[
        tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]
    ] = Field(description="R_RC, columns = camera x, y, z axes in {R}")

    @field_validator("rotation_robot_from_camera")
    @classmethod
    def _orthonormal(cls, value: tuple) -> tuple:
        r = np.asarray(value, dtype=float)
        if not np.allclose(r @ r.T, np.eye(3), atol=1e-6) or np.linalg.det(r) < 0:
            raise ValueError("rotation_robot_from_camera must be a proper rotation matrix")
        return value

    @property
    def rotation(self) -> NDArray:
        """``R_RC`` as a (3, 3) array."""
        return np.asarray(self.rotation_robot_from_camera, dtype=float)

    @property
    def translation(self) -> NDArray:
        """``t_RC`` [m] as a (3,) array."""
        return np.asarray(self.position_m, dtype=float)


class CameraModel(BaseModel):
    """One camera: name, colour or B/W, intrinsics and mount; reads and writes its JSON file."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    format: Literal["o2ca2.camera/1"] = FORMAT
    name: str
    colour: bool
    intrinsics: Intrinsics
    mount: Mount

    def pose_in_tank(self, eta: NDArray) -> tuple[NDArray, NDArray]:
        """``(R_TC, t_TC)``: the camera's rotation and focal point in {T} for robot pose ``η``."""
        eta = np.asarray(eta, dtype=float)
        r_tr = rotation_tank_from_robot(eta[3], eta[4], eta[5])
        return r_tr @ self.mount.rotation, eta[:3] + r_tr @ self.mount.translation

    def tank_to_camera(self, points_t: NDArray, eta: NDArray) -> NDArray:
        """Points (n, 3) in {T} [m] → the same points in {C} [m] for robot pose ``η``."""
        r_tc, t_tc = self.pose_in_tank(eta)
        return (np.asarray(points_t, dtype=float) - t_tc) @ r_tc

    def project(self, points_c: NDArray) -> tuple[NDArray, NDArray]:
        """Points (n, 3) in {C} → pixels (n, 2) and a mask of points in front and in the image."""
        p = np.asarray(points_c, dtype=float).reshape(-1, 3)
        z = p[:, 2]
        front = z > 1e-6
        zs = np.where(front, z, 1.0)
        u, v = self.intrinsics.rays_to_pixels(p[:, 0] / zs, p[:, 1] / zs)
        i = self.intrinsics
        inside = front & (u >= -0.5) & (u <= i.width_px - 0.5) & (v >= -0.5)
        inside &= v <= i.height_px - 0.5
        return np.column_stack([u, v]), inside

    def project_tank_points(self, points_t: NDArray, eta: NDArray) -> tuple[NDArray, NDArray]:
        """Points in {T} → pixels (n, 2) and visibility mask, for robot pose ``η``."""
        return self.project(self.tank_to_camera(points_t, eta))

    def to_json(self) -> str:
        """The parameter file's text."""
        return json.dumps(self.model_dump(mode="json"), indent=2) + "\n"

    def save(self, path: str | Path) -> None:
        """Write the parameter file (JSON)."""
        Path(path).write_text(self.to_json(), encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path) -> CameraModel:
        """Read a parameter file written by :meth:`save` (validation errors name the field)."""
        return cls.model_validate_json(Path(path).read_text(encoding="utf-8"))


_FORWARD_R_RC = ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
_DOWNWARD_R_RC = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

FORWARD_POSITION_M = (0.21, 0.0, 0.05)
"""Forward camera focal point in {R} [m]: in front of the hull (r = 0.175 m), slightly low.
Assumed from thesis Fig. 6.2."""
DOWNWARD_POSITION_M = (0.08, 0.0, 0.19)
"""Downward camera focal point in {R} [m]: under the front of the hull. Assumed."""


def default_forward_camera(width_px: int = 384, height_px: int = 288) -> CameraModel:
    """The simulator's true forward colour camera (looks along +x_R)."""
    s = width_px / 384
    return CameraModel(
        name="forward",
        colour=True,
        intrinsics=intrinsics_for_fov(width_px, height_px, principal_offset_px=(-1.2 * s, 0.8 * s)),
        mount=Mount(position_m=FORWARD_POSITION_M, rotation_robot_from_camera=_FORWARD_R_RC),
    )


def default_downward_camera(width_px: int = 384, height_px: int = 288) -> CameraModel:
    """The simulator's true downward B/W camera (looks along +z_R)."""
    s = width_px / 384
    return CameraModel(
        name="downward",
        colour=False,
        intrinsics=intrinsics_for_fov(width_px, height_px, principal_offset_px=(1.5 * s, -1.0 * s)),
        mount=Mount(position_m=DOWNWARD_POSITION_M, rotation_robot_from_camera=_DOWNWARD_R_RC),
    )
