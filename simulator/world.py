"""The simulated world: URIS, its thrusters, the tank, the target, the leak inputs and both cameras.

Headless library mode: :meth:`Simulator.step` advances physics by whole 10 ms steps as fast
as the CPU allows; :meth:`Simulator.render_forward` / :meth:`render_downward` make camera
frames of the current state. The o2ca2 object wraps this class and paces it in real time.

Determinism: one master seed; each noise source draws from its own child stream of
``numpy.random.SeedSequence(seed)``, so adding a sensor never changes another's noise, and two
simulators with the same seed and the same inputs produce identical trajectories and frames.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simulator.camera_model import CameraModel, default_downward_camera, default_forward_camera
from simulator.dynamics import HullDynamics
from simulator.frames import CAMERA_TICKS, PHYSICS_TICKS, TICK_S, rotation_tank_from_robot
from simulator.leaks import LeakSensors
from simulator.params import SimulatorParams
from simulator.render_floor import DownwardRenderer
from simulator.render_forward import ForwardRenderer
from simulator.tank import ContactCounter, Tank
from simulator.target import CirclePath, Target
from simulator.thrusters import MotorReading, PropellerFault, ThrusterBank

__all__ = ["Frame", "GroundTruth", "Simulator"]

_STREAMS = ("thrusters", "forward", "downward", "umbilical")


@dataclass(frozen=True)
class Frame:
    """One camera frame: image, time [s] of exposure, frame number (0, 1, …) and camera name."""

    image: NDArray[np.uint8]
    """``uint8``: (H, W, 3) BGR for the forward camera, (H, W) for the downward one."""
    timestamp_s: float
    number: int
    camera: str


@dataclass(frozen=True)
class GroundTruth:
    """The true state, for evaluation, plots and the console only (never for control)."""

    time_s: float
    eta: tuple[float, ...]
    """Pose (x, y, z [m], roll, pitch, yaw [rad]) in {T}."""
    nu: tuple[float, ...]
    """Velocity (u, v, w [m/s], p, q, r [rad/s]) in {R}."""
    target_m: tuple[float, float, float]
    """Target centre in {T} [m]."""
    thrust_n: tuple[float, ...]
    """Thrust of X1, X2, Z1, Z2 [N]."""
    speed_rpm: tuple[float, ...]
    """True rotor speed of X1, X2, Z1, Z2 [rpm]."""
    contacts: dict[str, int]
    """Contacts so far with the wall, floor and surface [count]."""


class Simulator:
    """URIS in its tank, stepped at 10 ms (RK4)."""

    def __init__(
        self,
        params: SimulatorParams | None = None,
        forward_camera: CameraModel | None = None,
        downward_camera: CameraModel | None = None,
    ) -> None:
        self.params = params or SimulatorParams()
        cam = self.params.cameras
        self.forward_camera = forward_camera or default_forward_camera(cam.width_px, cam.height_px)
        self.downward_camera = downward_camera or default_downward_camera(
            cam.width_px, cam.height_px
        )
        self.dynamics = HullDynamics(self.params.hull, self.params.water)
        self.tank = Tank(self.params.tank)
        self.sunlight = False
        self.reset()

    # ------------------------------------------------------------------ lifecycle
    def reset(self, seed: int | None = None, eta: NDArray | None = None) -> None:
        """Back to the initial state (optionally with a new seed and initial pose)."""
        p = self.params
        if seed is not None:
            self.params = p = p.model_copy(update={"seed": int(seed)})
        rngs = dict(
            zip(
                _STREAMS,
                (
                    np.random.default_rng(s)
                    for s in np.random.SeedSequence(p.seed).spawn(len(_STREAMS))
                ),
                strict=True,
            )
        )
        self.ticks = 0
        self.state = np.zeros(12)
        self.state[:6] = self.check_pose(p.initial_pose if eta is None else eta)
        self.thrusters = ThrusterBank(p.thrusters, rngs["thrusters"])
        self.target = Target(p.target, p.tank)
        self.leaks = LeakSensors()
        self.contacts = ContactCounter()
        previous = getattr(self, "_renderers_for", None)
        scene = (p.cameras, p.water, p.tank, p.target)
        if previous is not None and previous == scene:  # same scene: only the noise is new
            self._forward = self._forward.reseeded(rngs["forward"])
            self._downward = self._downward.reseeded(rngs["downward"])
        else:
            self._forward = ForwardRenderer(
                self.forward_camera, p.cameras, p.water, p.tank, p.target, rngs["forward"]
            )
            self._downward = DownwardRenderer(
                self.downward_camera, p.cameras, p.water, p.tank, rngs["downward"]
            )
        self._renderers_for = scene
        self._frame_numbers = {"forward": 0, "downward": 0}
        self._umbilical_rng = rngs["umbilical"]
        self.umbilical_force_n = np.zeros(2)  # horizontal pull in {T} [N]

    def check_pose(self, eta: NDArray | tuple[float, ...]) -> NDArray:
        """``η`` as a (6,) array; ValueError when not finite or the hull would leave the tank."""
        e = np.asarray(eta, dtype=float).reshape(6)
        if not np.all(np.isfinite(e)):
            raise ValueError(f"pose must be finite, got {e.tolist()}")
        t = self.tank
        if math.hypot(e[0], e[1]) > t.max_radius_m or not t.min_depth_m <= e[2] <= t.max_depth_m:
            raise ValueError(f"pose {e[:3].tolist()} m puts the hull outside the tank")
        return e

    def set_pose(self, eta: NDArray | tuple[float, ...]) -> None:
        """Teleport the robot to pose ``η`` and stop it (for experiments and tests)."""
        self.state[:6] = self.check_pose(eta)
        self.state[6:] = 0.0

    # ------------------------------------------------------------------ time
    @property
    def time_s(self) -> float:
        """Simulation time [s] since the last reset."""
        return self.ticks * TICK_S

    @property
    def dt_s(self) -> float:
        """Physics step [s]."""
        return PHYSICS_TICKS * TICK_S

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps of 10 ms: thrusters, hull (RK4), target, contacts."""
        dt = self.dt_s
        water = self.params.water
        sigma, tc = water.umbilical_force_sigma_n, water.umbilical_time_constant_s
        for _ in range(n):
            self.thrusters.advance(dt)
            tau = self.thrusters.generalized_force()
            if sigma > 0:
                tau = tau + self._umbilical_tau(sigma, tc, dt)
            self.state = self.dynamics.step(self.state, tau, dt)
            self.target.advance(dt)
            self.state = self.tank.enforce_target(self.state, self.target, self.contacts)
            self.state = self.tank.enforce(self.state, self.contacts)
            self.ticks += PHYSICS_TICKS

    def _umbilical_tau(self, sigma: float, tc: float, dt: float) -> NDArray:
        """Gauss-Markov horizontal pull in {T}, applied at the hull centre, as τ in {R}."""
        a = math.exp(-dt / tc)
        kick = self._umbilical_rng.standard_normal(2) * sigma * math.sqrt(1.0 - a * a)
        self.umbilical_force_n = a * self.umbilical_force_n + kick
        r_tr = rotation_tank_from_robot(*self.state[3:6])
        tau = np.zeros(6)
        tau[:3] = r_tr.T @ np.array([*self.umbilical_force_n, 0.0])
        return tau

    def run_for(self, duration_s: float) -> None:
        """Advance by ``duration_s`` [s], rounded to whole physics steps."""
        if not (math.isfinite(duration_s) and duration_s >= 0):
            raise ValueError(f"duration must be a non-negative number, got {duration_s}")
        self.step(round(duration_s / self.dt_s))

    def camera_due(self) -> bool:
        """Whether the current tick is a camera instant (every 80 ms)."""
        return self.ticks % CAMERA_TICKS == 0

    # ------------------------------------------------------------------ devices
    def set_thruster(self, name: str, rpm: float) -> None:
        """Speed set-point of thruster ``name`` (x1, x2, z1, z2) [rpm], |rpm| ≤ 1500."""
        self.thrusters.set_setpoint(name, rpm)

    def read_thruster(self, name: str) -> MotorReading:
        """Measured speed [rpm] and current [A] of thruster ``name``."""
        return self.thrusters.read(name)

    def inject_fault(self, name: str, fault: PropellerFault | str) -> None:
        """Propeller fault of thruster ``name``: ``"blocked"``, ``"lost"`` or ``"none"``."""
        self.thrusters.set_fault(name, fault)

    def render_forward(self, eta: NDArray | None = None, target_m: NDArray | None = None) -> Frame:
        """A forward colour frame of the current state (or of pose ``eta``, target ``target_m``)."""
        pose = self.state[:6] if eta is None else np.asarray(eta, dtype=float)
        target = self.target.position_m if target_m is None else np.asarray(target_m, dtype=float)
        return self._frame("forward", self._forward.render(pose, target))

    def render_downward(self, eta: NDArray | None = None, time_s: float | None = None) -> Frame:
        """A downward B/W frame of the current state (sunlight shadows if :attr:`sunlight`)."""
        pose = self.state[:6] if eta is None else np.asarray(eta, dtype=float)
        t = self.time_s if time_s is None else time_s
        return self._frame("downward", self._downward.render(pose, t, self.sunlight), t)

    def _frame(self, camera: str, img: NDArray[np.uint8], time_s: float | None = None) -> Frame:
        n = self._frame_numbers[camera]
        self._frame_numbers[camera] = n + 1
        return Frame(img, self.time_s if time_s is None else time_s, n, camera)

    # ------------------------------------------------------------------ scenarios
    def set_scenario(self, name: str, **kwargs: float) -> None:
        """Target scenario: ``static`` (x, y, z), ``moved`` (x, y, z, speed) or ``circle``
        (radius, depth, speed, phase); missing values keep their defaults."""
        allowed = {
            "static": {"x", "y", "z"},
            "moved": {"x", "y", "z", "speed"},
            "circle": {"radius", "depth", "speed", "phase"},
        }
        if name not in allowed:
            raise ValueError(f"unknown scenario {name!r}; expected static, moved or circle")
        unknown = set(kwargs) - allowed[name]
        if unknown:
            raise ValueError(f"{name} scenario: unknown parameters {sorted(unknown)}")
        if name == "static":
            pos = [kwargs.get(k) for k in ("x", "y", "z")]
            self.target.set_static(None if None in pos else np.array(pos, dtype=float))
        elif name == "moved":
            missing = {"x", "y", "z"} - set(kwargs)
            if missing:
                raise ValueError(f"moved scenario: missing {sorted(missing)}")
            pos = np.array([kwargs[k] for k in ("x", "y", "z")], dtype=float)
            self.target.move_to(pos, kwargs.get("speed"))
        else:
            keys = {
                "radius": "radius_m",
                "depth": "depth_m",
                "speed": "speed_m_s",
                "phase": "phase_rad",
            }
            self.target.follow_circle(CirclePath(**{keys[k]: float(v) for k, v in kwargs.items()}))

    def ground_truth(self) -> GroundTruth:
        """The true state now."""
        return GroundTruth(
            time_s=self.time_s,
            eta=tuple(float(v) for v in self.state[:6]),
            nu=tuple(float(v) for v in self.state[6:]),
            target_m=tuple(float(v) for v in self.target.position_m),  # type: ignore[arg-type]
            thrust_n=tuple(float(v) for v in self.thrusters.thrusts_n()),
            speed_rpm=tuple(float(v) for v in self.thrusters.speed_rpm),
            contacts=dict(self.contacts.counts),
        )
