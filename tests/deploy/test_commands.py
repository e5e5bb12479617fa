"""``o2ca2 deploy certs|config|plan`` in-process: files, modes, redaction, plan."""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path

import pytest

from o2ca2.cli import main
from o2ca2.deploy.certs import read_passwords

DEPLOYMENT = """
system: {name: cmdtest}
security: {enabled: true, certs_dir: keys}
hosts:
  onboard:
    address: 10.1.0.1
    security: {allow: [command]}
    objects:
      - {name: thruster_x1, class: "objects.actuators.thruster:Thruster"}
  vision:
    address: 10.1.0.2
"""


@pytest.fixture
def deployment(tmp_path: Path) -> Path:
    path = tmp_path / "d.yaml"
    path.write_text(DEPLOYMENT)
    return path


def test_certs_are_private_and_idempotent(deployment: Path, capsys) -> None:
    assert main(["deploy", "certs", str(deployment)]) == 0
    keys = deployment.parent / "keys"
    assert stat.S_IMODE(os.stat(keys).st_mode) == 0o700
    for name in ("ca.key", "onboard.key", "vision.key", "users.txt"):
        assert stat.S_IMODE(os.stat(keys / name).st_mode) == 0o600, name
    passwords = read_passwords(keys / "users.txt")
    assert set(passwords) == {"onboard", "vision"}
    first = capsys.readouterr().out
    assert all(p not in first for p in passwords.values())
    assert main(["deploy", "certs", str(deployment)]) == 0  # nothing missing: nothing rewritten
    assert "0 file(s) written" in capsys.readouterr().out
    assert read_passwords(keys / "users.txt") == passwords


def test_config_is_redacted_and_carries_acl(deployment: Path, capsys) -> None:
    main(["deploy", "certs", str(deployment)])
    capsys.readouterr()
    assert main(["deploy", "config", str(deployment), "vision", "--real"]) == 0
    config = json.loads(capsys.readouterr().out)
    assert config["transport"]["auth"]["usrpwd"]["password"] == "***"
    assert config["listen"]["endpoints"] == ["tls/10.1.0.2:7447"]
    assert config["connect"]["endpoints"] == ["tls/10.1.0.1:7447"]
    acl = config["access_control"]
    assert acl["default_permission"] == "deny"
    command = next(r for r in acl["rules"] if r["id"] == "deny_command")
    assert command["key_exprs"] == ["o2ca2/obj/thruster_x1/call/**"]
    assert {"rules": ["deny_command"], "subjects": ["host_vision"]} in acl["policies"]


def test_config_without_certs_says_what_to_run(deployment: Path, capsys) -> None:
    assert main(["deploy", "config", str(deployment), "vision"]) == 2
    assert "run `o2ca2 deploy certs" in capsys.readouterr().err


def test_plan_lists_processes(deployment: Path, capsys) -> None:
    assert main(["deploy", "plan", str(deployment), "--host", "onboard"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert plan["processes"] == [
        {"host": "onboard", "group": "thruster_x1", "objects": ["thruster_x1"]}
    ]
    assert plan["name_servers"] == ["onboard"]
