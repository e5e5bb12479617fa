"""A deployed run's seed reaches the scenario (simulator) and both SONQL learners."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from objects.supervision.deployed import seed_object

DEPLOYMENT = Path(__file__).resolve().parents[3] / "deployments" / "uris.yaml"


def _objects() -> dict[str, dict]:
    spec = yaml.safe_load(DEPLOYMENT.read_text())
    return {o["name"]: o for host in spec["hosts"].values() for o in host.get("objects", [])}


def test_a_seed_fixes_the_simulator_and_both_learners_as_in_the_fast_mode() -> None:
    objects = _objects()
    before = {name: dict(o.get("parameters", {})) for name, o in objects.items()}
    for obj in objects.values():
        seed_object(obj, 3)
    assert objects["scenario"]["parameters"]["seed"] == 3
    assert objects["sonql_x"]["parameters"] == {"dof": "x", "seed": 1003}
    assert objects["sonql_yaw"]["parameters"] == {"dof": "yaw", "seed": 2003}
    for name, obj in objects.items():  # nothing else changes
        if name not in ("scenario", "sonql_x", "sonql_yaw"):
            assert obj.get("parameters", {}) == before[name], name


def test_an_unknown_learner_dof_is_named() -> None:
    obj = {
        "name": "sonql_z",
        "class": "objects.controllers.sonql_behaviour:SonqlBehaviour",
        "parameters": {"dof": "z"},
    }
    with pytest.raises(ValueError, match=r"sonql_z.*'z'"):
        seed_object(obj, 1)
