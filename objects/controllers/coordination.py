"""Hierarchical hybrid coordination of behaviours (thesis §3.3, Fig. 3.3–3.7).

A behaviour *response* r = (a, v) is an activation level a ∈ [0, 1] and a normalized control action
v (one component per DOF, |v| ≤ 1, no physical units: the high-level controller rescales it to
velocities). A *hierarchical hybrid coordination node* (HHCN) combines a dominant response
(a_d, v_d) and a non-dominant one (a_nd, v_nd) as in Fig. 3.4::

    a_nd' = a_nd (1 - a_d)^k                 reduced non-dominant activation
    a     = min(1, a_d + a_nd')              activation of the node, saturated at 1
    v     = v_d a_d / a + v_nd a_nd' / a     (v = 0 when a = 0)
    v     = v / |v|       if |v| > 1         action magnitude saturated at 1

The action is the activation-weighted mean of both actions. With a_d = 1 the node returns the
dominant response exactly (competitive); with 0 < a_d < 1 both are merged (cooperative); with
a_d = 0 it returns the non-dominant one. The integer k >= 1 sets how fast the non-dominant response
is suppressed (the thesis uses k = 2 everywhere). For inputs in range the two saturations never
act (a_d + a_nd (1 - a_d)^k <= a_d + (1 - a_d) = 1, and a weighted mean of vectors inside the unit
ball stays inside it); they are kept, as Fig. 3.4 prescribes, as guards against rounding.

A :class:`Coordinator` is built from a priority list, highest first, as a chain of nodes (Fig. 3.7,
7.1): the lowest two behaviours meet in the first node, whose response is the non-dominant input of
the next node, whose dominant input is the next behaviour up, and so on.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

__all__ = ["CoordinationResult", "Coordinator", "Response", "hhcn"]


@dataclass(frozen=True)
class Response:
    """A behaviour or node response: activation in [0, 1] and action with |action| ≤ 1."""

    activation: float
    action: tuple[float, ...]

    def __post_init__(self) -> None:
        a = self.activation
        if not (math.isfinite(a) and 0.0 <= a <= 1.0):
            raise ValueError(f"Response.activation: must be in [0, 1], got {a}")
        if not all(math.isfinite(c) for c in self.action):
            raise ValueError(f"Response.action: components must be finite, got {self.action}")
        norm = math.hypot(*self.action)
        if norm > 1.0 + 1e-9:
            raise ValueError(f"Response.action: magnitude must be <= 1, got {norm:.6g}")

    @classmethod
    def inactive(cls, dims: int) -> Response:
        """Activation 0, zero action of ``dims`` components."""
        return cls(0.0, (0.0,) * dims)

    @classmethod
    def saturated(cls, activation: float, action: Sequence[float]) -> Response:
        """Build a response, clipping the activation to [0, 1] and the action magnitude to 1."""
        a = min(1.0, max(0.0, float(activation)))
        return cls(a, _limit_norm(tuple(float(c) for c in action)))

    @property
    def magnitude(self) -> float:
        return math.hypot(*self.action)


def hhcn(dominant: Response, non_dominant: Response, k: int = 2) -> Response:
    """The response of one HHCN (Fig. 3.4) for the given inputs and reduction exponent ``k``."""
    if not (isinstance(k, int) and k >= 1):
        raise ValueError(f"hhcn: k must be an integer >= 1, got {k!r}")
    if len(dominant.action) != len(non_dominant.action):
        raise ValueError(
            "hhcn: actions must have the same number of DOFs, got "
            f"{len(dominant.action)} and {len(non_dominant.action)}"
        )
    a_d = dominant.activation
    a_nd = non_dominant.activation * (1.0 - a_d) ** k
    a = min(1.0, a_d + a_nd)
    if a == 0.0:
        return Response.inactive(len(dominant.action))
    action = tuple(
        (vd * a_d + vnd * a_nd) / a
        for vd, vnd in zip(dominant.action, non_dominant.action, strict=True)
    )
    return Response(a, _limit_norm(action))


@dataclass(frozen=True)
class CoordinationResult:
    """Every response of one coordination step: behaviours by name, nodes from the bottom, final."""

    behaviours: Mapping[str, Response]
    nodes: tuple[Response, ...]
    final: Response


class Coordinator:
    """A chain of HHCNs built from a priority list of behaviour names, highest priority first."""

    def __init__(self, priorities: Sequence[str], dims: int, k: int = 2) -> None:
        if not priorities:
            raise ValueError("Coordinator: at least one behaviour is needed")
        if len(set(priorities)) != len(priorities):
            raise ValueError(f"Coordinator: behaviour names must be unique, got {list(priorities)}")
        if dims < 1:
            raise ValueError(f"Coordinator.dims: must be >= 1, got {dims}")
        hhcn(Response.inactive(1), Response.inactive(1), k)  # validates k
        self.priorities = tuple(priorities)
        self.dims = dims
        self.k = k

    @property
    def node_count(self) -> int:
        """Number of HHCNs in the chain: one fewer than the behaviours."""
        return len(self.priorities) - 1

    def coordinate(self, responses: Mapping[str, Response]) -> CoordinationResult:
        """Combine the behaviour responses; a missing behaviour counts as inactive."""
        unknown = set(responses) - set(self.priorities)
        if unknown:
            raise ValueError(f"Coordinator: unknown behaviours {sorted(unknown)}")
        full: dict[str, Response] = {}
        for name in self.priorities:
            response = responses.get(name, Response.inactive(self.dims))
            if len(response.action) != self.dims:
                raise ValueError(
                    f"Coordinator: {name} action has {len(response.action)} DOFs, "
                    f"expected {self.dims}"
                )
            full[name] = response
        ordered = [full[name] for name in reversed(self.priorities)]  # lowest priority first
        current = ordered[0]
        nodes: list[Response] = []
        for dominant in ordered[1:]:
            current = hhcn(dominant, current, self.k)
            nodes.append(current)
        return CoordinationResult(behaviours=full, nodes=tuple(nodes), final=current)


def _limit_norm(action: tuple[float, ...]) -> tuple[float, ...]:
    norm = math.hypot(*action)
    if norm > 1.0:
        return tuple(c / norm for c in action)
    return action
