"""The settled circle of a slipping follower and the slip measured from a recorded run."""

import math

import numpy as np
import pytest

from objects.supervision.pursuit import circle_settling, outward_slip_deg, settled_radius_m


def test_without_slip_the_follower_trails_inside_the_circle():
    assert settled_radius_m(0.0, 1.0, 1.4) == pytest.approx(math.sqrt(1.4**2 - 1.0))


@pytest.mark.parametrize("slip_deg", [5.0, 23.0, 40.0])
def test_the_target_is_at_the_distance_straight_ahead_of_the_settled_follower(slip_deg):
    rho = settled_radius_m(slip_deg, 1.0, 1.4)
    beta = math.radians(slip_deg)
    # robot at (rho, 0) moving counter-clockwise (velocity +y); heading beta inside (towards -x)
    heading = np.array([-math.sin(beta), math.cos(beta)])
    target = np.array([rho, 0.0]) + 1.0 * heading
    assert np.hypot(*target) == pytest.approx(1.4)


def test_the_slip_that_puts_the_follower_on_the_targets_circle():
    slip_deg = math.degrees(math.asin(1.0 / (2 * 1.4)))
    assert settled_radius_m(slip_deg, 1.0, 1.4) == pytest.approx(1.4)
    assert settled_radius_m(slip_deg + 2.0, 1.0, 1.4) > 1.4


def test_a_follower_too_far_from_the_target_has_no_settled_circle():
    with pytest.raises(ValueError, match=r"no settled circle for distance 1\.5 m"):
        settled_radius_m(0.0, 1.5, 1.4)
    with pytest.raises(ValueError, match="no settled circle"):  # it would be behind the axis
        settled_radius_m(-60.0, 1.5, 1.4)
    with pytest.raises(ValueError, match="slip_deg must be in"):
        settled_radius_m(95.0, 1.0, 1.4)
    with pytest.raises(ValueError, match="distance_m and circle_radius_m must be > 0"):
        settled_radius_m(10.0, 0.0, 1.4)


def _circle_run(turn: float, slip_deg: float, steps: int = 60):
    """Positions every 0.3 s on a 1.2 m circle at 0.04 m/s, heading slip_deg inside the
    velocity; turn +1 counter-clockwise, -1 clockwise."""
    omega = turn * 0.04 / 1.2
    t = np.arange(steps) * 0.3
    angle = omega * t
    xy = np.column_stack([1.2 * np.cos(angle), 1.2 * np.sin(angle)])
    velocity_dir = angle + turn * math.pi / 2
    return xy, velocity_dir + turn * math.radians(slip_deg)


@pytest.mark.parametrize("turn", [1.0, -1.0])
def test_the_slip_is_measured_positive_outside_the_turn_in_both_directions(turn):
    xy, heading = _circle_run(turn, 20.0)
    # the chord of one step lags the tangent by half a step's turn (0.3 deg here)
    assert outward_slip_deg(xy, heading) == pytest.approx(20.0, abs=0.5)
    xy, heading = _circle_run(turn, -10.0)
    assert outward_slip_deg(xy, heading) == pytest.approx(-10.0, abs=0.5)


def test_a_robot_that_does_not_move_has_no_slip():
    assert math.isnan(outward_slip_deg([(0.5, 0.5)] * 10, [0.3] * 10))
    with pytest.raises(ValueError, match="N \\(x, y\\) positions and N headings"):
        outward_slip_deg([(0.0, 0.0)] * 3, [0.0] * 4)


def test_circle_settling_predicts_and_measures_a_settled_follower():
    xy, heading = _circle_run(1.0, 23.0, steps=100)
    # the target 1.0 m straight ahead of each heading: on a circle of the settled formula's R
    target = xy + np.column_stack([np.cos(heading), np.sin(heading)])
    circle_radius_m = float(np.mean(np.hypot(target[:, 0], target[:, 1])))
    numbers = circle_settling(xy, heading, [1.0] * len(xy), circle_radius_m)
    assert numbers["outward_slip_deg"] == pytest.approx(23.0, abs=0.5)
    assert numbers["settled_radius_m"] == pytest.approx(1.2, abs=0.01)
    assert numbers["reached_radius_m"] == pytest.approx(1.2)


def test_circle_settling_of_a_robot_too_far_or_still_has_no_settled_circle():
    xy, heading = _circle_run(1.0, 10.0)
    assert circle_settling(xy, heading, [3.0] * len(xy), 1.4)["settled_radius_m"] is None
    still = circle_settling([(1.0, 0.0)] * 5, [0.0] * 5, [1.0] * 5, 1.4)
    assert still == {"outward_slip_deg": None, "settled_radius_m": None, "reached_radius_m": 1.0}
