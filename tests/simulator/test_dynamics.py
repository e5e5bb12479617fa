"""URIS physics: terminal speed and rise time, stability, rest, walls, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simulator import Simulator, SimulatorParams
from simulator.thrusters import ThrusterBank


def surge_reference(params: SimulatorParams, duration_s: float) -> tuple[float, float]:
    """Terminal surge speed [m/s] and 63 % rise time [s] of the documented 1-DOF surge model."""
    h, t = params.hull, params.thrusters
    mass = h.mass_kg + h.added_mass_kg[0]
    xu, xuu = h.linear_damping[0], h.quadratic_damping[0]
    thrust = 2 * t.max_thrust_n
    terminal = (-xu + math.sqrt(xu * xu + 4 * xuu * thrust)) / (2 * xuu)
    dt, u, n, time = 1e-4, 0.0, 0.0, 0.0
    rise = math.nan
    while time < duration_s:
        n += dt * (t.max_speed_rpm - n) / t.speed_time_constant_s
        force = thrust * (n / t.max_speed_rpm) ** 2
        u += dt * (force - xu * u - xuu * u * abs(u)) / mass
        time += dt
        if math.isnan(rise) and u >= 0.632 * terminal:
            rise = time
    return terminal, rise


def test_terminal_surge_speed_and_rise_time_match_parameters() -> None:
    sim = Simulator()
    sim.set_pose((-2.0, 0.0, 0.6, 0.0, 0.0, 0.0))
    sim.set_scenario("static", x=0.0, y=1.5, z=0.6)  # out of the way
    sim.set_thruster("x1", 1500)
    sim.set_thruster("x2", 1500)
    speeds = []
    for _ in range(600):
        sim.step()
        speeds.append(sim.ground_truth().nu[0])
    terminal, rise = surge_reference(sim.params, 6.0)
    assert terminal == pytest.approx(0.768, abs=0.005)  # documented: 20 N → 0.77 m/s
    assert speeds[-1] == pytest.approx(terminal, rel=0.01)
    measured_rise = 0.01 * (1 + next(i for i, u in enumerate(speeds) if u >= 0.632 * terminal))
    assert measured_rise == pytest.approx(rise, abs=0.03)
    assert sim.contacts.total == 0


def test_thrust_is_10_n_at_1500_rpm_and_allocation_matches_layout() -> None:
    bank = ThrusterBank(SimulatorParams().thrusters, np.random.default_rng(0))
    bank.speed_rpm[:] = [1500, 1500, -1500, 750]
    thrust = bank.thrusts_n()
    assert thrust == pytest.approx([10.0, 10.0, -8.0, 2.5])
    tau = bank.generalized_force()
    d = SimulatorParams().thrusters.lever_arm_m
    assert tau == pytest.approx([20.0, 0.0, -5.5, 0.0, d * (2.5 + 8.0), 0.0])


@pytest.mark.parametrize("axis", [3, 4])
def test_roll_and_pitch_disturbances_decay(axis: int) -> None:
    sim = Simulator()
    eta = [0.0, 0.0, 0.6, 0.0, 0.0, 0.0]
    eta[axis] = math.radians(20)
    sim.set_pose(eta)
    peaks = []
    for _ in range(5):
        sim.run_for(1.0)
        peaks.append(abs(sim.ground_truth().eta[axis]))
    sim.run_for(5.0)
    assert abs(sim.ground_truth().eta[axis]) < math.radians(0.5)
    assert max(peaks[2:]) < math.radians(5)


def test_zero_thrust_in_still_water_stays_near_rest() -> None:
    sim = Simulator()
    sim.run_for(10.0)
    g = sim.ground_truth()
    assert math.hypot(g.eta[0], g.eta[1]) < 1e-6
    assert abs(g.eta[2] - 0.6) < 0.15  # trimmed slightly positive: rises ≈ 1 cm/s
    assert np.abs(g.nu).max() < 0.02
    assert sim.contacts.total == 0


def test_full_yaw_and_pitch_commands() -> None:
    sim = Simulator()
    sim.set_thruster("x1", 1500)
    sim.set_thruster("x2", -1500)
    sim.run_for(6.0)
    r = sim.ground_truth().nu[5]
    assert 1.0 < r < 2.5  # documented ≈ 1.66 rad/s, turning to starboard
    sim = Simulator()
    sim.set_thruster("z1", -1500)
    sim.set_thruster("z2", 1500)
    sim.run_for(6.0)
    pitch = math.degrees(sim.ground_truth().eta[4])
    assert 8 < pitch < 20  # nose up by "a few degrees" only, thesis §6.1.1


@pytest.mark.parametrize("yaw", [0.0, 1.0, 2.5])
def test_walls_floor_and_surface_cannot_be_crossed(yaw: float) -> None:
    sim = Simulator()
    sim.set_pose((1.5, 0.5, 0.6, 0.0, 0.0, yaw))
    sim.set_thruster("x1", 1500)
    sim.set_thruster("x2", 1500)
    sim.set_thruster("z1", 1500)
    sim.set_thruster("z2", 1500)
    tank = sim.params.tank
    for _ in range(80):
        sim.run_for(0.1)
        x, y, z = sim.ground_truth().eta[:3]
        assert math.hypot(x, y) <= tank.radius_m - tank.robot_radius_m + 1e-9
        assert tank.robot_radius_m - 1e-9 <= z <= tank.depth_m - tank.robot_radius_m + 1e-9
    c = sim.ground_truth().contacts
    assert c["wall"] >= 1 and c["floor"] >= 1
    for name in ("z1", "z2"):
        sim.set_thruster(name, -1500)
    sim.run_for(4.0)
    assert sim.ground_truth().contacts["surface"] >= 1


def _hull_to_target_m(sim: Simulator) -> float:
    truth = sim.ground_truth()
    return float(np.linalg.norm(np.array(truth.eta[:3]) - np.array(truth.target_m)))


def test_the_hull_cannot_enter_the_target_and_each_touch_counts_once() -> None:
    sim = Simulator()
    sim.set_pose((0.0, 0.0, 0.6, 0.0, 0.0, 0.0))
    sim.set_scenario("static", x=1.0, y=0.0, z=0.6)
    contact_m = sim.params.tank.robot_radius_m + sim.params.target.diameter_m / 2
    counts = []
    for surge_rpm, duration_s in ((1500, 2.5), (-1500, 1.0)):
        sim.set_thruster("x1", surge_rpm)
        sim.set_thruster("x2", surge_rpm)
        nearest_m = math.inf
        for _ in range(round(duration_s / 0.01)):
            sim.step()
            nearest_m = min(nearest_m, _hull_to_target_m(sim))
            assert nearest_m >= contact_m - 1e-9
        counts.append(sim.ground_truth().contacts["target"])
        if surge_rpm > 0:  # it touched the target (and may bounce: restitution)
            assert nearest_m == pytest.approx(contact_m, abs=1e-6)
    assert counts[0] >= 1 and counts[1] == counts[0]  # backing off touches nothing
    assert _hull_to_target_m(sim) > contact_m + 0.05


def test_a_target_moved_by_hand_pushes_the_still_hull() -> None:
    sim = Simulator()
    sim.set_pose((-0.5, 0.0, 0.6, 0.0, 0.0, 0.0))
    sim.set_scenario("static", x=0.0, y=0.0, z=0.6)
    sim.set_scenario("moved", x=-1.0, y=0.0, z=0.6, speed=0.1)
    contact_m = sim.params.tank.robot_radius_m + sim.params.target.diameter_m / 2
    for _ in range(100):  # 10 s: the target goes 1 m, through where the hull was
        sim.run_for(0.1)
        assert _hull_to_target_m(sim) >= contact_m - 1e-9
    truth = sim.ground_truth()
    assert truth.contacts["target"] >= 1
    assert truth.eta[0] < -1.0  # pushed ahead of the target, which stopped at x = -1.0


def test_identical_seeds_give_identical_runs() -> None:
    def run(seed: int) -> tuple:
        sim = Simulator(SimulatorParams(seed=seed))
        sim.set_thruster("x1", 900)
        sim.set_thruster("x2", 300)
        sim.set_thruster("z1", -200)
        readings = []
        for _ in range(20):
            sim.step(5)
            readings.append(sim.read_thruster("x1"))
        frame = sim.render_downward().image
        return sim.state.copy(), readings, frame

    a, b, c = run(7), run(7), run(8)
    assert np.array_equal(a[0], b[0]) and a[1] == b[1] and np.array_equal(a[2], b[2])
    assert np.array_equal(a[0], c[0])  # physics has no noise
    assert a[1] != c[1] and not np.array_equal(a[2], c[2])


def test_compiled_step_matches_the_numpy_reference() -> None:
    from simulator.dynamics import HullDynamics

    params = SimulatorParams(water={"current_m_s": (0.05, -0.02, 0.0)})
    dyn = HullDynamics(params.hull, params.water)
    rng = np.random.default_rng(3)
    for _ in range(50):
        x = np.concatenate([rng.normal(0, 0.5, 6), rng.normal(0, 0.4, 6)])
        tau = rng.normal(0, 8, 6)
        assert np.allclose(dyn.step(x, tau, 0.01), dyn.step_reference(x, tau, 0.01), atol=1e-12)


def test_umbilical_pull_perturbs_sway_deterministically() -> None:
    def run(seed: int) -> np.ndarray:
        sim = Simulator(SimulatorParams(seed=seed, water={"umbilical_force_sigma_n": 0.5}))
        sim.run_for(20.0)
        return sim.state.copy()

    a, b = run(1), run(1)
    assert np.array_equal(a, b)
    assert math.hypot(a[0], a[1]) > 0.05  # drifted
    assert not np.array_equal(a, run(2))


def test_a_turn_while_moving_slides_the_hull_outward() -> None:
    """Sway is unactuated: turning while moving, the hull's momentum does not turn with it (the
    Coriolis terms), so it slides to the outside of the turn: about 18° off its heading here,
    23° with the low-level controller in the circle task's turn (docs/controllers.md,
    thirteenth round)."""
    sim = Simulator()
    sim.set_pose((0.0, -1.0, 0.6, 0.0, 0.0, 0.0))  # the turn's circle is about the tank axis
    sim.set_scenario("static", x=0.0, y=1.8, z=0.6)  # out of the way
    sim.set_thruster("x1", 173)  # surge ≈ 0.036 m/s, yaw rate ≈ 0.036 rad/s (circle ≈ 1 m)
    sim.set_thruster("x2", 92)
    sim.run_for(20.0)
    nu = []
    for _ in range(1000):
        sim.step()
        nu.append(sim.ground_truth().nu)
    u, v, r = np.mean(nu, axis=0)[[0, 1, 5]]
    assert u > 0.02 and abs(r) > 0.02
    assert v * r < 0  # to the outside of the turn
    assert math.degrees(math.atan2(abs(v), u)) > 10.0
    assert sim.contacts.total == 0
