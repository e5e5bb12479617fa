"""``o2ca2 deploy``'s parameter check refuses what the host would refuse, naming the field."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from o2ca2.deploy.loader import load_deployment
from o2ca2.deploy.params import check_parameters


@dataclass(frozen=True)
class Gains:
    kp: float = 1.0
    ki: float = 0.0


class WithKwargs:
    def __init__(self, gains: Gains | None = None, **extra: Any) -> None:
        pass


class Strict:
    def __init__(self, gains: Gains | None = None, limit: int = 3) -> None:
        pass


def _problems(tmp_path: Path, klass: str, parameters: str) -> list[str]:
    path = tmp_path / "demo.yaml"
    path.write_text(
        "system: {name: demo}\n"
        "hosts:\n"
        "  onboard:\n"
        "    address: 10.9.0.1\n"
        "    objects:\n"
        f'      - {{name: pid, class: "{__name__}:{klass}", parameters: {parameters}}}\n'
    )
    return check_parameters(load_deployment(path))


def test_an_unknown_field_of_a_dataclass_parameter_is_named_even_with_kwargs(
    tmp_path: Path,
) -> None:
    problems = _problems(tmp_path, "WithKwargs", "{gains: {kp: 2, kd: 3}, colour: red}")
    assert problems == [
        "demo.yaml: hosts.onboard.objects[0].parameters.gains.kd: unknown parameter, got 3"
    ]  # colour goes to **extra, as at the host


def test_unknown_names_and_bad_values_without_kwargs(tmp_path: Path) -> None:
    problems = _problems(tmp_path, "Strict", "{gains: {kp: high, kd: 3}, limit: 2, colour: red}")
    where = "demo.yaml: hosts.onboard.objects[0].parameters"
    assert f"{where}.gains.kd: unknown parameter, got 3" in problems
    assert f"{where}.colour: unknown parameter, got 'red'" in problems
    assert any(p.startswith(f"{where}.gains.kp: ") and "'high'" in p for p in problems)
    assert len(problems) == 3


def test_good_parameters_have_no_problem(tmp_path: Path) -> None:
    assert _problems(tmp_path, "WithKwargs", "{gains: {kp: 2}, anything: [1, 2]}") == []
    assert _problems(tmp_path, "Strict", "{gains: {kp: 2, ki: 1}, limit: 5}") == []
