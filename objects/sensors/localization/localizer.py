"""The localization pipeline of thesis §6.3.3, frame by frame.

correct illumination → binarize → dots (size, aspect) → classify grey/black/unknown →
compensate distortion (eq. 6.1–6.3) → main lines (≥ 6 dots) → neighbourhood network → global
position (global mark, else tracking from the previous estimate) → pose in two phases (LM on Z,
roll, pitch; linear least squares on X, Y, yaw) → robot pose through the camera mount →
plausibility gate → Savitzky–Golay pose and velocity filter.

The camera file (:class:`simulator.camera_model.CameraModel`) gives the intrinsics and the mount;
it should be the calibration tool's output. Nothing here reads ground truth.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from objects.sensors.localization.classification import ClassifyConfig, classify
from objects.sensors.localization.dots import DotConfig, Dots, find_dots
from objects.sensors.localization.filtering import PoseFilter
from objects.sensors.localization.global_marks import LatticeMap, find_mark
from objects.sensors.localization.main_lines import find_main_lines
from objects.sensors.localization.neighbourhood import Network, build_network
from objects.sensors.localization.pose import (
    CameraPose,
    estimate_pose,
    phase1_depth_roll_pitch,
    reprojection_rms,
)
from objects.sensors.localization.preprocessing import (
    BadFrame,
    PreprocessConfig,
    binarize,
    check_frame,
    correct_illumination,
)
from objects.sensors.localization.tracking import track
from objects.sensors.localization.validity import JumpGate, ValidityConfig
from simulator.camera_model import CameraModel
from simulator.frames import euler_from_rotation, rotation_tank_from_robot, wrap_angle
from simulator.pattern import DOT_DIAMETER_M, DOT_SPACING_M, Colour, pattern

__all__ = ["FrameAnalysis", "LocalizationEstimate", "Localizer", "LocalizerConfig"]

log = logging.getLogger("localization")


@dataclass(frozen=True)
class LocalizerConfig:
    """All parameters of the pipeline."""

    preprocess: PreprocessConfig = field(default_factory=PreprocessConfig)
    dots: DotConfig = field(default_factory=DotConfig)
    classify: ClassifyConfig = field(default_factory=ClassifyConfig)
    validity: ValidityConfig = field(default_factory=ValidityConfig)
    lattice_tolerance: float = 0.3  # accepted lattice prediction error [grid steps]
    max_colour_mismatch: float = 0.2  # share of classified dots whose colour may disagree
    track_max_age_s: float = 30.0  # a tracking prior older than this is not used [s]
    extrapolate_max_s: float = 0.25  # older priors are held, not moved on [s]
    static_speed_m_s: float = 0.03  # a held prior needs the vehicle slower than this [m/s]
    sg_window: int = 5  # samples of the SG pose/velocity filter
    period_s: float = 0.08  # sample period [s]


@dataclass(frozen=True)
class LocalizationEstimate:
    """One frame's output. Pose η in {T}, velocity ν in {R}; zeros of ν when invalid."""

    timestamp_s: float
    valid: bool
    pose: NDArray[np.float64]  # filtered η (x, y, z [m], φ, θ, ψ [rad]); last valid one if invalid
    velocity: NDArray[np.float64]  # ν (u, v, w [m/s], p, q, r [rad/s])
    raw_pose: NDArray[np.float64]  # unfiltered η of this frame (NaN when none)
    dots_used: int  # dots that entered the pose estimation
    source: str  # "mark", "tracking" or "" (no global position)
    reason: str  # why invalid ("" when valid)
    reprojection_px: float = float("nan")


@dataclass
class FrameAnalysis:
    """Intermediate results of one frame (for tests, tools and debugging)."""

    dots: Dots | None = None
    colours: NDArray[np.int8] | None = None
    rays: NDArray[np.float64] | None = None
    network: Network | None = None
    mapping: LatticeMap | None = None
    cells: NDArray[np.int32] | None = None
    used: NDArray[np.intp] | None = None  # indices into dots used for the pose
    camera_pose: CameraPose | None = None
    reprojection_px: float = float("nan")
    reason: str = ""


_NAN6 = np.full(6, np.nan)


class Localizer:
    """Estimates the robot pose from downward-camera frames; call :meth:`process` per frame."""

    def __init__(self, camera: CameraModel, config: LocalizerConfig | None = None) -> None:
        self.camera = camera
        self.config = config or LocalizerConfig()
        i = camera.intrinsics
        self.shape = (i.height_px, i.width_px)
        self._focal_px = i.f_mm * (i.ku_px_per_mm + i.kv_px_per_mm) / 2.0
        self._gate = JumpGate(self.config.validity)
        self._filter = PoseFilter(self.config.sg_window, self.config.period_s)
        self._history: list[tuple[float, NDArray]] = []  # established camera poses (t, 6-vector)
        self._last_valid = np.zeros(6)
        self.last_analysis = FrameAnalysis()

    # ------------------------------------------------------------------ pipeline stages
    def analyse(self, frame: object, timestamp_s: float) -> FrameAnalysis:
        """Run the image stages up to the camera pose (no gate, no filter); never raises."""
        cfg = self.config
        out = FrameAnalysis()
        try:
            img = check_frame(frame, self.shape, cfg.preprocess.min_contrast)
        except BadFrame as exc:
            out.reason = f"bad frame: {exc}"
            return out
        corrected = correct_illumination(img, cfg.preprocess)
        dots = find_dots(corrected, binarize(corrected, cfg.preprocess), cfg.dots)
        out.dots = dots
        if len(dots) < cfg.validity.min_dots:
            out.reason = f"too few dots ({len(dots)})"
            return out
        out.colours = classify(dots.levels, cfg.classify)
        rx, ry = self.camera.intrinsics.pixels_to_rays(dots.centres_px[:, 0], dots.centres_px[:, 1])
        out.rays = np.column_stack([rx, ry])
        lines = find_main_lines(out.rays, cfg.lattice_tolerance)
        if lines is None:
            out.reason = "main lines not found"
            return out
        out.network = net = build_network(out.rays, lines, cfg.lattice_tolerance)
        if len(net) < cfg.validity.min_dots:
            out.reason = f"too few dots in the network ({len(net)})"
            return out
        prior = self._predicted_camera_pose(timestamp_s)
        prior_xy = (float(prior[0]), float(prior[1])) if prior is not None else None
        mapping = find_mark(net, out.colours, prior_xy)
        if mapping is None and prior is not None:
            if self._history and timestamp_s - self._history[-1][0] > cfg.extrapolate_max_s:
                prior = self._fresh_attitude(out, prior)  # after an outage
            r_tc = rotation_tank_from_robot(*prior[3:6])
            mapping = track(net, out.rays, out.colours, r_tc, prior[:3])
        if mapping is None:
            out.reason = "no global position (no mark, no tracking)"
            return out
        out.mapping = mapping
        self._solve(out, prior)
        return out

    def _fresh_attitude(self, out: FrameAnalysis, prior: NDArray) -> NDArray:
        """``prior`` with depth, roll and pitch measured in this frame (phase 1 of §6.3.3).

        Phase 1 needs only the distances between dots, which the neighbourhood network gives
        without knowing which dots they are; so after an outage the altitude and tilt used to
        put the dots on the floor are this frame's, and only x, y and yaw come from the past.
        """
        assert out.network is not None and out.rays is not None and out.dots is not None
        net = out.network
        whole = ~out.dots.cut[net.dot_index]
        if np.count_nonzero(whole) < self.config.validity.min_pose_dots:
            return prior
        floor_z = float(pattern().dot_xyz_m[0, 2])
        lattice = net.lattice[whole].astype(np.float64) * DOT_SPACING_M
        points = np.column_stack([lattice, np.full(len(lattice), floor_z)])
        try:
            z, roll, pitch, _, _ = phase1_depth_roll_pitch(
                out.rays[net.dot_index[whole]], points, (prior[2], prior[3], prior[4])
            )
        except (ValueError, np.linalg.LinAlgError):
            return prior
        if not (np.isfinite(z) and z < floor_z):
            return prior
        fresh = prior.copy()
        fresh[2:5] = z, roll, pitch
        return fresh

    def _solve(self, out: FrameAnalysis, prior: NDArray | None) -> None:
        cfg = self.config
        assert out.network is not None and out.mapping is not None and out.colours is not None
        assert out.rays is not None
        net = out.network
        cells = out.mapping.cells(net.lattice)
        pat = pattern()
        expected = np.array([pat.colour(int(i), int(j)) for i, j in cells], dtype=np.int8)
        seen = out.colours[net.dot_index]
        exists = expected != Colour.NONE
        classified = seen != Colour.UNKNOWN
        mismatch = exists & classified & (seen != expected)
        n_classified = int(np.count_nonzero(exists & classified))
        if n_classified == 0 or np.count_nonzero(mismatch) > cfg.max_colour_mismatch * n_classified:
            out.reason = f"colours disagree with the pattern ({np.count_nonzero(mismatch)} dots)"
            return
        assert out.dots is not None
        keep = exists & ~mismatch & ~out.dots.cut[net.dot_index]  # cut dots: identity only
        out.cells = cells[keep]
        out.used = net.dot_index[keep]
        if len(out.used) < cfg.validity.min_pose_dots:
            out.reason = f"too few whole dots for the pose ({len(out.used)})"
            return
        points = np.column_stack(
            [out.cells * DOT_SPACING_M, np.full(len(out.cells), pat.dot_xyz_m[0, 2])]
        ).astype(np.float64)
        initial = (float(prior[2]), float(prior[3]), float(prior[4])) if prior is not None else None
        v = out.rays[out.used]
        pose = estimate_pose(v, points, initial)
        rms_px = reprojection_rms(pose, v, points) * self._focal_px
        if not np.isfinite(rms_px) and initial is not None:
            pose = estimate_pose(v, points, None)
            rms_px = reprojection_rms(pose, v, points) * self._focal_px
        out.camera_pose = pose
        out.reprojection_px = rms_px
        if not np.isfinite(rms_px) or rms_px > cfg.validity.max_reprojection_px:
            out.reason = f"pose does not fit the dots (reprojection {rms_px:.2f} px)"
            return
        expected = self.expected_dots(float(pattern().dot_xyz_m[0, 2] - pose.position_m[2]))
        if len(out.used) < cfg.validity.min_dot_coverage * expected:
            # shadows, caustics or occlusion hide part of the pattern (thesis §6.3.4)
            out.reason = f"too few dots for the altitude ({len(out.used)} of ~{expected:.0f})"

    def expected_dots(self, altitude_m: float) -> float:
        """Whole dots a level camera sees at ``altitude_m`` [m] (image minus a dot-wide border)."""
        if altitude_m <= 0:
            return float("inf")
        i = self.camera.intrinsics
        dot_px = self._focal_px * DOT_DIAMETER_M / altitude_m
        width = max(i.width_px - dot_px, 0.0) * altitude_m / self._focal_px
        height = max(i.height_px - dot_px, 0.0) * altitude_m / self._focal_px
        return width * height / DOT_SPACING_M**2

    # ------------------------------------------------------------------ state
    def _predicted_camera_pose(self, t_s: float) -> NDArray | None:
        """The camera pose expected at ``t_s`` from the last established ones, or ``None``.

        Within ``extrapolate_max_s`` of the last estimate the pose is moved on at the velocity of
        the last two estimates. After a longer outage the last pose is only trusted (held) when
        the vehicle was static (a moving vehicle may have gone more than half a grid step);
        otherwise a global mark is needed again.
        """
        cfg = self.config
        if not self._history:
            return None
        t1, p1 = self._history[-1]
        age = t_s - t1
        if age > cfg.track_max_age_s:
            return None
        rate = None
        if len(self._history) >= 2:
            t0, p0 = self._history[-2]
            if 0 < t1 - t0 <= 3 * cfg.period_s:
                d = p1 - p0
                d[3:6] = [wrap_angle(float(x)) for x in d[3:6]]
                rate = d / (t1 - t0)
        if age <= cfg.extrapolate_max_s:
            return p1 if rate is None else p1 + rate * age
        static = rate is not None and float(np.linalg.norm(rate[:3])) <= cfg.static_speed_m_s
        return p1 if static else None

    def robot_pose(self, pose: CameraPose) -> NDArray[np.float64]:
        """Robot η in {T} from a camera pose, through the camera mount."""
        r_tr = pose.rotation @ self.camera.mount.rotation.T
        position = pose.position_m - r_tr @ self.camera.mount.translation
        return np.array([*position, *euler_from_rotation(r_tr)])

    def reset(self) -> None:
        """Forget every previous frame (tracking prior, gate and filter)."""
        self._gate.reset()
        self._filter.reset()
        self._history.clear()

    # ------------------------------------------------------------------ one frame
    def process(self, frame: object, timestamp_s: float) -> LocalizationEstimate:
        """Localize from one downward frame taken at ``timestamp_s`` [s]; never raises."""
        try:
            analysis = self.analyse(frame, timestamp_s)
        except Exception as exc:  # a pipeline bug must not stop the vision computer
            log.exception("localization failed on a frame")
            analysis = FrameAnalysis(reason=f"internal error: {exc}")
        self.last_analysis = analysis
        pose = analysis.camera_pose
        used = 0 if analysis.used is None else len(analysis.used)
        source = analysis.mapping.source if analysis.mapping is not None else ""
        if pose is None or analysis.reason:
            return self._invalid(
                timestamp_s,
                analysis.reason or "no pose",
                _NAN6,
                used,
                source,
                analysis.reprojection_px,
            )
        self._history = [*self._history[-1:], (timestamp_s, pose.as_vector())]
        eta = self.robot_pose(pose)
        if not self._gate.check(timestamp_s, eta):
            return self._invalid(
                timestamp_s, "implausible jump", eta, used, source, analysis.reprojection_px
            )
        if self._gate.recovered:
            self._filter.reset()
        filtered, nu = self._filter.update(timestamp_s, eta)
        self._last_valid = filtered
        return LocalizationEstimate(
            timestamp_s, True, filtered, nu, eta, used, source, "", analysis.reprojection_px
        )

    def _invalid(
        self, t_s: float, reason: str, raw: NDArray, used: int, source: str, rms_px: float
    ) -> LocalizationEstimate:
        return LocalizationEstimate(
            t_s, False, self._last_valid.copy(), np.zeros(6), raw, used, source, reason, rms_px
        )
