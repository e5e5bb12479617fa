"""The host constructs an object from its parameters as its parameter model validates them."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import pytest
from pydantic import BaseModel, Field

from o2ca2.config import SystemConfig
from o2ca2.errors import ConfigError
from o2ca2.runtime.host import ObjectSpec, run_objects
from o2ca2.runtime.parameters import validated_parameters


@dataclass(frozen=True)
class Gains:
    kp: float = 1.0
    ki: float = 0.0


class WithTypes:
    def __init__(
        self,
        gains: Gains | None = None,
        limits: tuple[float, float] = (0.0, 1.0),
        period: float = 0.1,
        label: str = "",
        anything: Any = None,
        **extra: Any,
    ) -> None:
        pass


class Declared:
    class Parameters(BaseModel):
        rate_hz: float = Field(10.0, gt=0)

    def __init__(self, rate_hz: float = 10.0) -> None:
        pass


def test_a_mapping_for_a_dataclass_parameter_arrives_as_the_dataclass() -> None:
    out = validated_parameters(WithTypes, {"gains": {"kp": 2, "ki": 0.5}}, "object 'pid'")
    assert out == {"gains": Gains(kp=2.0, ki=0.5)}
    assert isinstance(out["gains"].kp, float)


def test_values_arrive_as_their_annotations_say_and_nothing_is_added() -> None:
    out = validated_parameters(
        WithTypes, {"limits": [-1, 1], "period": 3, "anything": [1, "a"]}, "object 'pid'"
    )
    assert out == {"limits": (-1.0, 1.0), "period": 3.0, "anything": [1, "a"]}
    assert isinstance(out["limits"], tuple) and isinstance(out["period"], float)


def test_names_the_model_does_not_declare_pass_unchanged() -> None:
    stub = object()
    out = validated_parameters(WithTypes, {"more": {"x": 1}, "camera": stub}, "object 'pid'")
    assert out["more"] == {"x": 1} and out["camera"] is stub


def test_a_declared_parameters_model_keeps_its_constraints() -> None:
    assert validated_parameters(Declared, {"rate_hz": 5}, "object 'd'") == {"rate_hz": 5.0}
    with pytest.raises(ConfigError, match=r"object 'd': parameter rate_hz: .*greater than 0"):
        validated_parameters(Declared, {"rate_hz": 0}, "object 'd'")


def test_a_bad_value_names_the_object_and_the_parameter_path() -> None:
    with pytest.raises(ConfigError, match=r"object 'pid': parameter gains\.kp: .*got 'high'"):
        validated_parameters(WithTypes, {"gains": {"kp": "high"}}, "object 'pid'")
    with pytest.raises(ConfigError, match=r"parameter label: .*string"):
        validated_parameters(WithTypes, {"label": 3}, "object 'pid'")


@pytest.mark.timeout(30)
def test_the_host_refuses_a_bad_parameter_before_serving_anything() -> None:
    spec = ObjectSpec.model_validate(
        {"name": "counter", "class": "o2ca2.testing.demo:Counter", "params": {"limit": "many"}}
    )
    with pytest.raises(ConfigError, match=r"object 'counter' .*parameter limit: .*'many'"):
        run_objects([spec], SystemConfig(transport="memory", priorities="off"))


def test_an_unknown_field_of_a_dataclass_parameter_is_refused_by_name() -> None:
    with pytest.raises(ConfigError, match=r"parameter gains\.kd: unexpected keyword"):
        validated_parameters(WithTypes, {"gains": {"kp": 1, "kd": 3}}, "object 'pid'")
