"""The target-following task in one process, on the simulator library (fast, deterministic).

The same control code as the deployed objects, stepped by hand on simulated time:

* every 10 ms: simulator physics (:class:`simulator.world.Simulator`);
* every 80 ms: a forward camera frame is rendered and the real target tracker
  (:class:`~objects.sensors.target_tracking.tracker.TargetTracker`) measures f and fv; the pose
  estimate is the true pose plus the thesis localization noise (σ 6 mm XY, 0.2° yaw) through the
  causal Savitzky–Golay filter (the stand-in of :mod:`benchmarks.low_level_control`'s ``fast``
  feedback: the downward renderer and localizer would cost 5× more and give the same σ);
* every 0.1 s: the low-level law (:class:`~objects.controllers.low_level_law.LowLevelLaw`);
* every 0.3 s: the high-level step, as :class:`~objects.controllers.high_level_controller.
  HighLevelController` does it: both :class:`~objects.controllers.sonql_behaviour.SonqlBehaviour`
  learners get their new state and the executed action, then the behaviour layer coordinates;
* every 50 ms: one learning step of each learner (their periodic thread).

Latency of the deployed system (docs/results/target-following-deployed.md, section 7), default off
(:data:`DEPLOYED_LATENCY` turns it on): ``target_delay_s`` and ``pose_delay_s`` make a target
measurement and a pose estimate (with its body velocity, which the low-level law also feeds back)
available that much later than they were measured, on top of the 0–60 ms the 80 ms frame period
gives here; ``camera_phase_s`` exposes the frames that long after the high-level step's grid
(the deployed threads start at an arbitrary phase); ``setpoint_delay_s`` runs the low-level law
that long after the high-level step, so a new set-point waits for the next low-level step. Each
record carries the ages the high-level step saw.

Ground truth is read only to log the run (:class:`StepRecord`), never by the control code.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from objects.controllers.allocation import THRUSTERS
from objects.controllers.behaviour_layer import BehaviourLayer, LayerConfig, TargetObservation
from objects.controllers.behaviours import TASK_PRIORITIES, Pose2D
from objects.controllers.low_level_law import BodyVelocity, LowLevelLaw
from objects.controllers.sonql_behaviour import SonqlBehaviour
from objects.sensors.target_tracking.filter import VelocityFilter
from objects.sensors.target_tracking.tracker import TargetTracker, TrackerConfig
from objects.supervision.thesis_setup import LEARNER_SEED_BASE
from simulator.world import Simulator

__all__ = ["DEPLOYED_LATENCY", "ClosedLoop", "LoopConfig", "StepRecord"]

_SIGMA = np.array([0.006, 0.006, 0.003, math.radians(0.2), math.radians(0.5), math.radians(0.2)])
_SG = np.array([-2.5, -1.25, 0.0, 1.25, 2.5])  # causal SG derivative, N = 5, dt = 0.08 s [1/s]
_SG_SMOOTH = np.array([-3.0, 12.0, 17.0, 12.0, -3.0]) / 35.0  # quadratic smoothing, N = 5


@dataclass(frozen=True)
class LoopConfig:
    """One run: seed, robot start pose η (x, y, z [m], roll, pitch, yaw [rad]), learners."""

    seed: int = 0
    start: tuple[float, float, float, float, float, float] = (0.0, 0.0, 0.6, 0.0, 0.0, 0.0)
    dofs: tuple[str, ...] = ("x", "yaw")  # DOFs whose learner acts; the others' action is 0
    sonql: dict[str, float] = field(default_factory=dict)  # SonqlBehaviour keyword overrides
    layer: dict[str, float] = field(default_factory=dict)  # LayerConfig overrides
    tracker: dict[str, object] = field(default_factory=dict)  # TrackerConfig overrides
    vision: bool = True  # render frames for the real tracker; False: projected target (fast)
    target_delay_s: float = 0.0  # extra age of a target measurement when it becomes available
    pose_delay_s: float = 0.0  # extra age of a pose and body-velocity estimate (HL and LLC)
    setpoint_delay_s: float = 0.0  # the low-level step runs this long after the high-level step
    camera_phase_s: float = 0.0  # frames (target and pose) are exposed this long after the grid
    pose_noise_scale: float = 1.0  # × the thesis's localization σ (deployed: about 0.02)


DEPLOYED_LATENCY: dict[str, float] = {
    "target_delay_s": 0.02,
    "pose_delay_s": 0.02,
    "setpoint_delay_s": 0.01,
    "camera_phase_s": 0.01,
}
"""Latency options that reproduce the deployed system's ages after its latency work
(docs/results/target-following-deployed.md section 7, runs of 11:17, 11:46 and 12:23): a
measurement reaches the high-level controller 16–34 ms after exposure (here 20 ms for the target
and the pose), the 0.3 s step samples the 12.5 Hz results at a phase fixed per run (here frames
10 ms after the step's grid), so the step uses a target 54–65 ms and a pose 56–70 ms old on
average (here 60 ms both: 10, 30, 50, 70 ms plus the frames missed by the 20 ms transit); a
set-point is applied on arrival (wait 0) by a low-level step of 10–15 ms (here the low-level law
runs 10 ms after the high-level step, its 0.1 s grid re-phased to the set-points as deployed)."""


@dataclass(frozen=True)
class StepRecord:
    """One high-level step (0.3 s): observations, rewards, responses; truth for evaluation."""

    t_s: float
    detected: bool
    f_x: float
    f_y: float
    fv_x: float
    fv_y: float
    reward_x: float
    reward_yaw: float
    responses: dict[str, tuple[float, float, float]]  # name → (activation, surge, yaw)
    final: tuple[float, float, float]
    robot: tuple[float, float, float]  # true x, y [m], yaw [rad]
    target: tuple[float, float]  # true x, y [m]
    contacts: int  # wall contacts so far
    target_age_s: float = 0.0  # age of the target measurement the step used
    pose_age_s: float = 0.0  # age of the pose estimate the step used
    target_contacts: int = 0  # hull-target contacts so far

    @property
    def target_distance(self) -> float:
        """True robot–target distance in the horizontal plane [m] (as ``report.Sample``'s)."""
        return math.hypot(self.target[0] - self.robot[0], self.target[1] - self.robot[1])


class ClosedLoop:
    """Simulator + vision + low-level law + behaviour layer + both SONQL learners."""

    CONTROL_TICKS = 30  # physics steps (10 ms) per high-level period (0.3 s)

    def __init__(self, config: LoopConfig | None = None) -> None:
        self.config = c = config or LoopConfig()
        self.sim = Simulator()
        self.sim.reset(seed=c.seed, eta=np.array(c.start))
        cam = self.sim.params.cameras
        self.tracker = TargetTracker(cam.width_px, cam.height_px, TrackerConfig(**c.tracker))
        self._width_px, self._height_px = cam.width_px, cam.height_px
        self._velocity_filter = VelocityFilter()
        self.law = LowLevelLaw()
        self.layer = BehaviourLayer(LayerConfig(**c.layer))
        self.layer.following_dofs = ("x" in c.dofs, "yaw" in c.dofs)
        self.learners = {
            dof: SonqlBehaviour(dof, seed=base + c.seed, **c.sonql)  # type: ignore[arg-type]
            for dof, base in LEARNER_SEED_BASE.items()
        }
        self._rng = np.random.default_rng(c.seed)
        self._poses: list[np.ndarray] = []
        self._pose: Pose2D | None = None
        self._depth: float | None = None
        self._velocity: BodyVelocity | None = None
        self._target: TargetObservation | None = None
        self._ticks = 0
        self.records: list[StepRecord] = []
        for name in ("target_delay_s", "pose_delay_s", "setpoint_delay_s", "camera_phase_s"):
            value = getattr(c, name)
            if not (0.0 <= value < 1.0):
                raise ValueError(f"ClosedLoop: {name} must be in [0, 1) s, got {value}")
        if not (c.pose_noise_scale >= 0.0 and math.isfinite(c.pose_noise_scale)):
            raise ValueError(f"ClosedLoop: pose_noise_scale must be >= 0, got {c.pose_noise_scale}")
        self._llc_phase = round(c.setpoint_delay_s / 0.01)
        if self._llc_phase >= 10:
            raise ValueError(
                f"ClosedLoop: setpoint_delay_s must be < 0.1 s, got {c.setpoint_delay_s}"
            )
        self._camera_phase = round(c.camera_phase_s / 0.01)
        if self._camera_phase >= 8:
            raise ValueError(
                f"ClosedLoop: camera_phase_s must be < 0.08 s (the frame period), "
                f"got {c.camera_phase_s}"
            )
        # measurements in flight: (time available [s], time measured [s], value)
        self._target_queue: deque[tuple[float, float, TargetObservation]] = deque()
        self._pose_queue: deque[tuple[float, float, tuple[Pose2D, float, BodyVelocity]]] = deque()
        self._target_stamp_s = 0.0
        self._pose_stamp_s = 0.0

    # ------------------------------------------------------------------ sensing
    def _camera(self) -> None:
        sim = self.sim
        if self.config.vision:
            m = self.tracker.process(sim.render_forward().image, sim.time_s)
            f, df, detected = m.f, m.df, m.detected
        else:
            f, size_px, detected = self._projected()
            if detected:
                position = self.tracker.velocity_input(f, size_px)
                df = self._velocity_filter.update(sim.time_s, position)
            else:
                self._velocity_filter.reset()
                f, df = np.zeros(3), np.zeros(3)
        target = TargetObservation(
            bool(detected), float(f[0]), float(f[1]), float(df[0]), float(df[1])
        )
        t = sim.time_s
        self._target_queue.append((t + self.config.target_delay_s, t, target))
        sigma = _SIGMA * self.config.pose_noise_scale
        eta = np.array(sim.ground_truth().eta) + self._rng.normal(0.0, sigma)
        self._poses = [*self._poses[-4:], eta]
        if len(self._poses) < 5:
            return
        h = np.array(self._poses)
        h[:, 3:] = np.unwrap(h[:, 3:], axis=0)
        s, d = _SG_SMOOTH @ h, _SG @ h
        cy, sy = math.cos(h[-1, 5]), math.sin(h[-1, 5])
        pose = Pose2D(float(h[-1, 0]), float(h[-1, 1]), float(math.remainder(s[5], math.tau)))
        velocity = BodyVelocity(cy * d[0] + sy * d[1], float(d[2]), float(d[4]), float(d[5]))
        self._pose_queue.append((t + self.config.pose_delay_s, t, (pose, float(s[2]), velocity)))

    def _deliver(self) -> None:
        """Make the measurements whose latency has passed the current ones."""
        now = self.sim.time_s + 1e-9
        while self._target_queue and self._target_queue[0][0] <= now:
            _, self._target_stamp_s, self._target = self._target_queue.popleft()
        while self._pose_queue and self._pose_queue[0][0] <= now:
            _, self._pose_stamp_s, (self._pose, self._depth, self._velocity) = (
                self._pose_queue.popleft()
            )

    def _projected(self) -> tuple[np.ndarray, float, bool]:
        """f and size [px] of the target projected through the true forward camera, with 0.5 px
        noise on its centre and size (the tracker's σ on rendered frames); not detected when less
        than the whole sphere is in the image or it is out of the tracked size range."""
        sim = self.sim
        truth = sim.ground_truth()
        eta = np.array(truth.eta)
        centre = np.array([truth.target_m])
        cam = sim.forward_camera
        points_c = cam.tank_to_camera(centre, eta)
        distance = float(np.linalg.norm(points_c[0]))
        px, visible = cam.project(points_c)
        size = 2.0 * sim.params.target.diameter_m / 2 * cam.intrinsics.f_mm
        size *= cam.intrinsics.ku_px_per_mm / max(distance, 1e-6)
        size += self._rng.normal(0.0, 0.5)
        u, v = px[0] + self._rng.normal(0.0, 0.5, 2)
        half = size / 2.0
        inside = half <= u <= self._width_px - 1 - half and half <= v <= self._height_px - 1 - half
        normalizer = self.tracker.normalizer
        if not (bool(visible[0]) and inside and normalizer.size_min_px * 0.8 <= size):
            return np.zeros(3), 0.0, False
        return normalizer.normalize((float(u), float(v)), size), size, True

    # ------------------------------------------------------------------ control
    def teleoperate(self, surge: float, yaw: float) -> None:
        """An operator command in [-1, 1] (fresh for the teleoperation behaviour's max age)."""
        self.layer.teleoperation.command(surge, yaw, self.sim.time_s)

    def _high_level(self) -> StepRecord:
        t = self.sim.time_s
        target = self._target
        detected = target is not None and target.usable
        executed_x, _, executed_yaw = self.layer.last_action
        actions: dict[str, float] = {}
        enabled = self.layer.enabled["target_following"]
        if target is not None and enabled:
            for dof, pos, vel, ex in (
                ("x", target.f_x, target.fv_x, executed_x),
                ("yaw", target.f_y, target.fv_y, executed_yaw),
            ):
                if not detected:
                    pos, vel = 0.0, 0.0
                actions[dof] = self.learners[dof].new_sample(pos, vel, detected, ex)
        sonql = (actions["x"], actions["yaw"]) if detected and len(actions) == 2 else None
        step = self.layer.step(t, self._pose, self._depth, target, sonql)
        self.law.set_setpoints(step.surge_mps, step.heave_mps, step.yaw_radps, t)
        truth = self.sim.ground_truth()
        return StepRecord(
            t_s=t,
            detected=detected,
            f_x=target.f_x if target else 0.0,
            f_y=target.f_y if target else 0.0,
            fv_x=target.fv_x if target else 0.0,
            fv_y=target.fv_y if target else 0.0,
            reward_x=self.learners["x"]._last_reward,
            reward_yaw=self.learners["yaw"]._last_reward,
            responses={
                n: (r.activation, r.action[0], r.action[2]) for n, r in step.responses.items()
            },
            final=(step.final.activation, step.final.action[0], step.final.action[2]),
            robot=(truth.eta[0], truth.eta[1], truth.eta[5]),
            target=(truth.target_m[0], truth.target_m[1]),
            contacts=int(truth.contacts.get("wall", 0)),
            target_age_s=t - self._target_stamp_s,
            pose_age_s=t - self._pose_stamp_s,
            target_contacts=int(truth.contacts.get("target", 0)),
        )

    def run_steps(self, n: int) -> list[StepRecord]:
        """Advance ``n`` high-level periods (0.3 s each); the new records."""
        new: list[StepRecord] = []
        for _ in range(n * self.CONTROL_TICKS):
            k = self._ticks
            if k % 8 == self._camera_phase:
                self._camera()
            self._deliver()
            if k % self.CONTROL_TICKS == 0:
                new.append(self._high_level())
            if k % 5 == 0:
                for dof, learner in self.learners.items():
                    if dof in self.config.dofs:
                        learner.step(None)  # type: ignore[arg-type]
            if k % 10 == self._llc_phase:
                out = self.law.step(self.sim.time_s, self._velocity, leak=False)
                for name in THRUSTERS:
                    self.sim.set_thruster(name, out.rpm[name])
            self.sim.step()
            self._ticks += 1
        self.records.extend(new)
        return new


BEHAVIOURS = TASK_PRIORITIES
