"""HHCN maths (thesis Fig. 3.4), the cooperative and competitive cases of Fig. 3.6, the chain."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from objects.controllers.coordination import Coordinator, Response, hhcn


def test_fig_3_6_a_cooperative() -> None:
    """Dominant partially active: the action mainly follows it but is bent by the other."""
    dominant = Response(0.5, (1.0, 0.0))
    non_dominant = Response(1.0, (0.0, 1.0))
    node = hhcn(dominant, non_dominant, k=2)
    # a_nd' = 1 * (1 - 0.5)^2 = 0.25 ; a = 0.75 ; v = (0.5/0.75, 0.25/0.75)
    assert node.activation == pytest.approx(0.75)
    assert node.action == pytest.approx((2 / 3, 1 / 3))
    assert node.action[0] > node.action[1] > 0.0  # mainly dominant, but affected


def test_fig_3_6_b_competitive() -> None:
    """Dominant fully active: the node's response is exactly the dominant one."""
    dominant = Response(1.0, (0.6, -0.8))
    non_dominant = Response(1.0, (0.0, 1.0))
    node = hhcn(dominant, non_dominant, k=2)
    assert node.activation == 1.0
    assert node.action == pytest.approx((0.6, -0.8))


def test_dominant_inactive_passes_non_dominant_through() -> None:
    non_dominant = Response(0.4, (0.3, 0.2))
    node = hhcn(Response(0.0, (1.0, 0.0)), non_dominant)
    assert node.activation == pytest.approx(0.4)
    assert node.action == pytest.approx((0.3, 0.2))


def test_both_inactive_gives_zero() -> None:
    node = hhcn(Response(0.0, (1.0, 0.0)), Response(0.0, (0.0, 1.0)))
    assert node == Response(0.0, (0.0, 0.0))


@pytest.mark.parametrize(("k", "reduced"), [(1, 0.7), (2, 0.49), (3, 0.343)])
def test_reduction_factor_depends_on_k(k: int, reduced: float) -> None:
    node = hhcn(Response(0.3, (0.0,)), Response(1.0, (1.0,)), k=k)
    assert node.activation == pytest.approx(0.3 + reduced)
    assert node.action == pytest.approx((reduced / (0.3 + reduced),))


@given(
    a_d=st.floats(0.0, 1.0),
    a_nd=st.floats(0.0, 1.0),
    angle_d=st.floats(-math.pi, math.pi),
    angle_nd=st.floats(-math.pi, math.pi),
    mag_d=st.floats(0.0, 1.0),
    mag_nd=st.floats(0.0, 1.0),
    k=st.integers(1, 5),
)
def test_node_response_is_always_a_valid_response(
    a_d: float,
    a_nd: float,
    angle_d: float,
    angle_nd: float,
    mag_d: float,
    mag_nd: float,
    k: int,
) -> None:
    d = Response.saturated(a_d, (mag_d * math.cos(angle_d), mag_d * math.sin(angle_d)))
    nd = Response.saturated(a_nd, (mag_nd * math.cos(angle_nd), mag_nd * math.sin(angle_nd)))
    node = hhcn(d, nd, k)
    assert 0.0 <= node.activation <= 1.0
    assert node.magnitude <= 1.0 + 1e-9
    assert node.activation >= d.activation - 1e-12


def test_response_validation() -> None:
    with pytest.raises(ValueError, match="activation"):
        Response(1.5, (0.0,))
    with pytest.raises(ValueError, match="magnitude"):
        Response(0.5, (1.0, 1.0))
    with pytest.raises(ValueError, match="finite"):
        Response(0.5, (math.nan,))
    assert Response.saturated(2.0, (3.0, 4.0)) == Response(1.0, (0.6, 0.8))
    with pytest.raises(ValueError, match="k must"):
        hhcn(Response(0.0, (0.0,)), Response(0.0, (0.0,)), k=0)
    with pytest.raises(ValueError, match="same number"):
        hhcn(Response(0.0, (0.0,)), Response(0.0, (0.0, 0.0)))


def test_chain_of_three_nodes_for_four_behaviours() -> None:
    """Fig. 7.1: wall > teleop > recovery > following, built bottom-up."""
    coordinator = Coordinator(["wall", "teleop", "recovery", "following"], dims=2, k=2)
    assert coordinator.node_count == 3
    responses = {
        "wall": Response(0.5, (-1.0, 0.0)),
        "teleop": Response(0.0, (0.0, 0.0)),
        "following": Response(1.0, (1.0, 0.0)),
    }  # recovery missing: inactive
    result = coordinator.coordinate(responses)
    assert len(result.nodes) == 3
    assert result.behaviours["recovery"].activation == 0.0
    # node1 = following, node2 = following (teleop inactive), node3 = hhcn(wall, following)
    expected = hhcn(Response(0.5, (-1.0, 0.0)), Response(1.0, (1.0, 0.0)))
    assert result.final.activation == pytest.approx(expected.activation)
    assert result.final.action == pytest.approx(expected.action)
    # a_f' = 0.25, a = 0.75, v = (-0.5 + 0.25) / 0.75
    assert result.final.action[0] == pytest.approx(-1 / 3)


def test_chain_highest_priority_fully_active_wins() -> None:
    coordinator = Coordinator(["a", "b", "c"], dims=1)
    result = coordinator.coordinate(
        {"a": Response(1.0, (-0.2,)), "b": Response(1.0, (1.0,)), "c": Response(1.0, (0.5,))}
    )
    assert result.final == Response(1.0, (-0.2,))


def test_coordinator_validation() -> None:
    with pytest.raises(ValueError, match="unique"):
        Coordinator(["a", "a"], dims=1)
    coordinator = Coordinator(["a", "b"], dims=2)
    with pytest.raises(ValueError, match="unknown"):
        coordinator.coordinate({"z": Response(0.0, (0.0, 0.0))})
    with pytest.raises(ValueError, match="DOFs"):
        coordinator.coordinate({"a": Response(0.0, (0.0,))})
