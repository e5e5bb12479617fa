"""Deployment files: validation messages name the file and the field; plan order and endpoints."""

from __future__ import annotations

from pathlib import Path

import pytest

from o2ca2.deploy.loader import load_deployment
from o2ca2.deploy.plan import dependency_order, network_plan, process_groups
from o2ca2.errors import ConfigError

GOOD = """
system: {name: demo, lease_s: 2}
hosts:
  onboard:
    address: 10.9.0.1
    objects:
      - {name: sim, class: "simulator.app:Simulator", period: 0.01}
      - {name: thruster_x1, class: "objects.actuators.thruster:Thruster", depends_on: [sim]}
      - {name: low, class: "objects.controllers.low:Low", depends_on: [thruster_x1], group: ctl}
      - {name: high, class: "objects.controllers.high:High", depends_on: [low], group: ctl}
  vision:
    address: 10.9.0.2
    objects:
      - {name: tracking, class: "objects.sensors.tracking:Tracking", depends_on: [sim]}
"""


def _load(tmp_path: Path, text: str, name: str = "uris.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return load_deployment(path)


def test_error_names_file_path_and_expectation(tmp_path: Path) -> None:
    bad = GOOD.replace('depends_on: [sim]}\n"""', "").replace(
        '{name: tracking, class: "objects.sensors.tracking:Tracking", depends_on: [sim]}',
        '{name: a, class: "m:A"}\n      - {name: b, class: "m:B"}\n'
        '      - {name: c, class: "m:C", period: -0.1}',
    )
    with pytest.raises(ConfigError) as err:
        _load(tmp_path, bad)
    assert str(err.value) == "uris.yaml: hosts.vision.objects[2].period: must be > 0, got -0.1"


def test_unknown_field_suggests(tmp_path: Path) -> None:
    with pytest.raises(
        ConfigError, match=r"objects\[0\]\.perod: unknown field \(did you mean 'period'"
    ):
        _load(tmp_path, GOOD.replace("period: 0.01", "perod: 0.01"))


def test_bad_class_and_yaml_syntax(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"objects\[0\]\.class: must look like"):
        _load(tmp_path, GOOD.replace("simulator.app:Simulator", "simulator.app.Simulator"))
    with pytest.raises(ConfigError, match=r"^bad\.yaml:\d+:\d+: invalid YAML"):
        _load(tmp_path, "system: {name: x\nhosts: [", "bad.yaml")


def test_references_and_cycles(tmp_path: Path) -> None:
    with pytest.raises(
        ConfigError, match=r"depends_on\[0\]: unknown object 'smi' \(did you mean 'sim'"
    ):
        _load(tmp_path, GOOD.replace("depends_on: [sim]}", "depends_on: [smi]}", 1))
    cyclic = GOOD.replace('Simulator", period: 0.01}', 'Simulator", depends_on: [high]}')
    with pytest.raises(ConfigError, match="dependency cycle: sim -> ctl -> thruster_x1 -> sim"):
        _load(tmp_path, cyclic)
    with pytest.raises(ConfigError, match=r"system.name_servers\[0\]: unknown host 'boat'"):
        _load(tmp_path, GOOD.replace("lease_s: 2}", "lease_s: 2, name_servers: [boat]}"))


def test_groups_and_order(tmp_path: Path) -> None:
    spec = _load(tmp_path, GOOD).spec
    groups = {g.name: g for g in process_groups(spec)}
    assert [o.name for o in groups["ctl"].objects] == ["low", "high"]
    assert groups["ctl"].depends_on == ("thruster_x1",)
    assert [g.name for g in dependency_order(spec)] == ["sim", "thruster_x1", "ctl", "tracking"]
    assert [g.name for g in dependency_order(spec, only=["tracking"])] == ["sim", "tracking"]


def test_network_plan_local_and_host(tmp_path: Path) -> None:
    spec = _load(tmp_path, GOOD).spec
    local = network_plan(spec, "local")
    assert local["onboard"].listen == ("tcp/127.0.0.1:7447",)
    assert local["vision"].listen == ("tcp/127.0.0.1:7448",)
    assert local["vision"].connect == ("tcp/127.0.0.1:7447",)
    real = network_plan(spec, "host")
    assert real["vision"].listen == ("tcp/10.9.0.2:7447",)
    assert real["vision"].connect == ("tcp/10.9.0.1:7447",)
    assert real["vision"].client == "tcp/10.9.0.2:7447"
    assert "10.9.0.2" in real["vision"].addresses and "127.0.0.1" in real["vision"].addresses


def test_uris_deployment_is_valid() -> None:
    path = Path(__file__).parents[2] / "deployments" / "uris.yaml"
    if not path.exists():
        pytest.skip("deployments/uris.yaml not written yet")
    loaded = load_deployment(path)
    assert set(loaded.spec.hosts) == {"onboard", "vision", "supervision"}


def test_connect_parameters_are_dependencies(tmp_path: Path) -> None:
    text = GOOD.replace(
        '"objects.sensors.tracking:Tracking", depends_on: [sim]}',
        '"objects.sensors.tracking:Tracking",\n'
        '         parameters: {cam: {"$connect": thruster_x1, stub: "m:Stub"}}}',
    )
    spec = _load(tmp_path, text).spec
    groups = {g.name: g for g in process_groups(spec)}
    assert groups["tracking"].depends_on == ("thruster_x1",)
    with pytest.raises(
        ConfigError, match=r"parameters\.cam\.\$connect: unknown object 'thruster_y1'"
    ):
        _load(tmp_path, text.replace('"$connect": thruster_x1', '"$connect": thruster_y1'))


def test_acl_roles(tmp_path: Path) -> None:
    from o2ca2.deploy.acl import acl_section, actuator_objects

    spec = _load(
        tmp_path,
        GOOD.replace("address: 10.9.0.2", "address: 10.9.0.2\n    security: {allow: [supervise]}"),
    ).spec
    assert actuator_objects(spec) == ["thruster_x1"]
    acl = acl_section(spec)
    rules = {r["id"]: r for r in acl["rules"]}
    onboard_denied = rules["deny_supervise_onboard"]["key_exprs"]
    assert "o2ca2/obj/tracking/meta/disable" in onboard_denied  # another host's object
    assert not any("/obj/sim/" in k for k in onboard_denied)  # its own objects stay its own
    assert "o2ca2/obj/naming$*/meta/shutdown" in onboard_denied
    assert "deny_supervise_vision" not in rules  # vision has the supervise role here
    assert {"rules": ["deny_command"], "subjects": ["host_onboard", "host_vision"]} in acl[
        "policies"
    ]
