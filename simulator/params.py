"""Every simulator parameter, in one place, with its unit in its name and the reason for its value.

Tags in the descriptions: **[thesis]** a fact from the thesis (§6.1–§6.3); **[physics]** derived
from first principles (sphere hydrodynamics); **[assumed]** our choice, consistent with the
thesis but not from it. The identified URIS model of the Girona papers is *not* used.

All groups are frozen pydantic models: ``SimulatorParams().model_copy(update=...)`` or
``SimulatorParams.model_validate(dict)`` make variants, and bad values are rejected with the
field's name. Frames and the tank's geometry are in :mod:`simulator.frames`.
"""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from simulator.frames import ROBOT_RADIUS_M, TANK_DEPTH_M, TANK_RADIUS_M

__all__ = [
    "CameraRenderParams",
    "HullParams",
    "SimulatorParams",
    "TankParams",
    "TargetParams",
    "ThrusterParams",
    "WaterParams",
]

_FROZEN = ConfigDict(frozen=True, extra="forbid")


class HullParams(BaseModel):
    """Rigid body, added mass, damping and restoring terms of URIS (Fossen form)."""

    model_config = _FROZEN

    mass_kg: float = Field(30.0, gt=0, description="[thesis] 30 kg")
    buoyancy_excess_n: float = Field(
        0.05,
        description="B − W [N]. [assumed] trimmed slightly positive (thesis: 'almost neutral');"
        " passive rise ≈ 1.2 cm/s",
    )
    cg_below_cb_m: float = Field(
        0.05,
        ge=0,
        description="BG, centre of gravity below centre of buoyancy [m]. [assumed] batteries at"
        " the bottom (thesis §6.1.1); 5 cm makes full pitch differential thrust tilt ~14°,"
        " 'only a few degrees' for normal commands",
    )
    inertia_kg_m2: tuple[float, float, float] = Field(
        (0.45, 0.45, 0.45),
        description="I_x, I_y, I_z [kg·m²]. [physics+assumed] solid sphere 2/5·m·r² = 0.37"
        " + thrusters",
    )
    added_mass_kg: tuple[float, float, float] = Field(
        (13.5, 13.5, 13.5),
        description="X_u̇, Y_v̇, Z_ẇ [kg]. [physics] sphere ½ρV = 11.2 kg, +20 % for appendages",
    )
    added_inertia_kg_m2: tuple[float, float, float] = Field(
        (0.05, 0.05, 0.05),
        description="K_ṗ, M_q̇, N_ṙ [kg·m²]. [assumed] a sphere has none; appendages only",
    )
    linear_damping: tuple[float, float, float, float, float, float] = Field(
        (3.0, 3.0, 3.0, 1.5, 1.5, 0.5),
        description="X_u, Y_v, Z_w [N·s/m]; K_p, M_q, N_r [N·m·s/rad]. [assumed] BlueROV2-like"
        " translation; roll/pitch ζ ≈ 0.28",
    )
    quadratic_damping: tuple[float, float, float, float, float, float] = Field(
        (30.0, 30.0, 33.0, 0.5, 0.5, 1.0),
        description="X_u|u|, Y_v|v|, Z_w|w| [N·s²/m²] = ½ρC_D A, C_D ≈ 0.5, A = 0.096 m² +"
        " appendages [physics]; K, M, N [N·m·s²/rad²] [assumed]",
    )


class ThrusterParams(BaseModel):
    """The four thrusters X1, X2 (surge, yaw), Z1, Z2 (heave, pitch) and their servo units."""

    model_config = _FROZEN

    max_speed_rpm: float = Field(1500.0, gt=0, description="[thesis] 10 N at 1500 rpm")
    max_thrust_n: float = Field(10.0, gt=0, description="[thesis] thrust at max_speed_rpm")
    reverse_efficiency: float = Field(
        0.8, gt=0, le=1, description="reverse thrust / forward thrust at equal |n|. [assumed]"
    )
    speed_time_constant_s: float = Field(
        0.1, gt=0, description="first-order servo speed loop τ_n [s]. [assumed] (servo + tacho)"
    )
    lost_propeller_time_constant_s: float = Field(
        0.03, gt=0, description="τ_n with no propeller load [s]. [assumed] motor spins up fast"
    )
    lever_arm_m: float = Field(
        0.20,
        gt=0,
        description="distance of each X thruster from the x axis and of each Z thruster from"
        " the z axis [m]. [assumed] just outside the Ø 0.35 m hull",
    )
    supply_voltage_v: float = Field(24.0, gt=0, description="thruster battery [V]. [assumed]")
    no_load_current_a: float = Field(
        0.08, ge=0, description="motor current with no propeller load at full speed [A]. [assumed]"
    )
    full_load_current_a: float = Field(
        0.83,
        gt=0,
        description="current at 1500 rpm with propeller [A]: 20 W / 24 V [thesis power, assumed V]",
    )
    stall_current_a: float = Field(
        2.5, gt=0, description="servo current limit with a blocked rotor [A]. [assumed]"
    )
    speed_noise_rpm: float = Field(4.0, ge=0, description="tacho reading noise σ [rpm]. [assumed]")
    current_noise_a: float = Field(0.01, ge=0, description="current reading noise σ [A]. [assumed]")


class TankParams(BaseModel):
    """The cylindrical tank and the hull's contact sphere."""

    model_config = _FROZEN

    radius_m: float = Field(TANK_RADIUS_M, gt=0, description="[thesis] Ø 4.5 m")
    depth_m: float = Field(TANK_DEPTH_M, gt=0, description="[thesis] 1.2 m")
    robot_radius_m: float = Field(ROBOT_RADIUS_M, gt=0, description="[thesis] hull Ø 350 mm")
    restitution: float = Field(
        0.0,
        ge=0,
        le=1,
        description="normal velocity kept (reversed) at contact. [assumed] inelastic",
    )


class WaterParams(BaseModel):
    """The water: density and current, and its optics for both cameras."""

    model_config = _FROZEN

    density_kg_m3: float = Field(1000.0, gt=0, description="[physics] fresh-water tank")
    gravity_m_s2: float = Field(9.81, gt=0, description="[physics]")
    current_m_s: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="uniform water current in {T} [m/s]. [assumed] still tank"
    )
    umbilical_force_sigma_n: float = Field(
        0.0,
        ge=0,
        description="σ of the umbilical cable's horizontal pull [N], a Gauss-Markov force in {T}"
        " (thesis §6.1.1: it perturbs the unactuated sway). [assumed] off by default; ~0.3 N"
        " is a realistic light tether",
    )
    umbilical_time_constant_s: float = Field(
        5.0, gt=0, description="correlation time of the umbilical pull [s]. [assumed]"
    )
    attenuation_bgr_per_m: tuple[float, float, float] = Field(
        (0.08, 0.12, 0.45),
        description="attenuation c per channel B, G, R [1/m]. [assumed] clear water; red is"
        " absorbed most (pure water ≈ 0.35 m⁻¹ for red)",
    )
    veil_bgr: tuple[float, float, float] = Field(
        (0.42, 0.30, 0.05),
        description="veiling light B∞ per channel (0..1 of full scale). [assumed] blue water",
    )
    attenuation_mono_per_m: float = Field(
        0.15, ge=0, description="B/W camera attenuation [1/m]. [assumed] panchromatic average"
    )
    veil_mono: float = Field(0.35, ge=0, le=1, description="B/W veiling light. [assumed]")


class TargetParams(BaseModel):
    """The red sphere of thesis §6.2 (Fig. 6.3)."""

    model_config = _FROZEN

    diameter_m: float = Field(0.20, gt=0, description="[assumed] thesis gives no size")
    reflectance_bgr: tuple[float, float, float] = Field(
        (0.06, 0.07, 0.85), description="diffuse reflectance B, G, R. [assumed] matte red paint"
    )
    default_position_m: tuple[float, float, float] = Field(
        (1.5, 0.0, 0.6), description="in {T} [m]. [assumed] near the wall, mid-depth (thesis §7.1)"
    )


class CameraRenderParams(BaseModel):
    """Image formation: sizes, exposure, illumination, vignetting and noise of both cameras."""

    model_config = _FROZEN

    width_px: int = Field(384, gt=15, description="[assumed] half PAL; thesis grabbed 768×576")
    height_px: int = Field(288, gt=11, description="[assumed] half PAL")
    noise_sigma_dn: float = Field(3.0, ge=0, description="sensor noise σ [DN of 255]. [assumed]")
    blur_sigma_px: float = Field(0.7, ge=0, description="optics blur σ [px]. [assumed]")
    vignetting: float = Field(
        0.35, ge=0, le=1, description="relative fall-off at the image corner (cos⁴-like). [assumed]"
    )
    gain: float = Field(1.0, gt=0, description="exposure multiplier of both cameras. [assumed]")
    floor_texture_mm_per_px: float = Field(
        1.0, gt=0, description="resolution of the pre-rendered floor [mm/px]. [assumed]"
    )
    floor_illumination_range: float = Field(
        0.35,
        ge=0,
        le=1,
        description="indirect daylight on the floor: 1 at the tank centre, 1 − range at the"
        " wall. [assumed] thesis §6.3.3 corrects non-uniform illumination",
    )
    robot_shadow_depth: float = Field(
        0.25, ge=0, le=1, description="darkening of the soft shadow under the robot. [assumed]"
    )
    forward_background_scale: int = Field(
        2, ge=1, le=8, description="forward background ray-cast at 1/scale resolution. [assumed]"
    )
    sun_elevation_deg: float = Field(
        60.0, gt=5, le=90, description="sunlight elevation in shadow mode [deg]. [assumed]"
    )
    sun_azimuth_deg: float = Field(
        30.0, description="sunlight azimuth from +x_T towards +y_T in shadow mode [deg]. [assumed]"
    )
    sun_direct_gain: float = Field(
        1.6, ge=0, description="direct sun over indirect light on the floor. [assumed]"
    )


class SimulatorParams(BaseModel):
    """All groups, plus the seed that makes a run deterministic."""

    model_config = _FROZEN

    seed: int = Field(0, description="master seed; each noise source derives its own stream")
    hull: HullParams = HullParams()
    thrusters: ThrusterParams = ThrusterParams()
    tank: TankParams = TankParams()
    water: WaterParams = WaterParams()
    target: TargetParams = TargetParams()
    cameras: CameraRenderParams = CameraRenderParams()
    initial_pose: tuple[float, float, float, float, float, float] = Field(
        (0.0, 0.0, 0.6, 0.0, 0.0, 0.0),
        description="η₀ = (x, y, z [m], roll, pitch, yaw [rad]) in {T}. [assumed] tank centre,"
        " 0.6 m above the floor (thesis: 0.5–0.8 m robot–pattern distance)",
    )
