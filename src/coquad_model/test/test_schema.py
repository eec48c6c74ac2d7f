"""The one parameter definition: fields, checks, shared sensor figures."""

from dataclasses import dataclass

import pytest

from coquad_model.schema import (
    check_fields,
    check_value,
    dynamic_names,
    from_parameters,
    param,
    shared,
    specs_of,
)
from coquad_model.sensor_figures import FIGURES
from coquad_model.validation import ConfigError


@dataclass(frozen=True)
class _Cfg:
    rate_hz: float = param(2.0, "[Hz] a rate", 1.0, 10.0, dynamic=True)
    mode: str = param("a", "a mode", choices=("a", "b"))
    offset_m: tuple = param((0.0, 0.0, 0.0), "[m] an offset", name="x.offset_m")
    count: int = param(1, "[-] a count", 0, 5)

    def __post_init__(self):
        check_fields(self)


def test_a_field_defines_its_parameter():
    rate, mode, offset, count = specs_of(_Cfg, "n.")
    assert (rate.name, rate.default, rate.unit, rate.meaning) == ("n.rate_hz", 2.0, "Hz",
                                                                  "a rate")
    assert rate.dynamic and not rate.read_only and mode.read_only
    assert offset.name == "n.x.offset_m" and offset.default == [0.0, 0.0, 0.0]
    assert offset.length == 3 and count.default == 1
    assert dynamic_names(specs_of(_Cfg)) == {"rate_hz"}


def test_from_parameters_fills_fields_by_parameter_name():
    c = from_parameters(_Cfg, {"x.offset_m": [1, 2, 3], "rate_hz": 5, "other": 1})
    assert c.offset_m == (1, 2, 3) and c.rate_hz == 5 and c.mode == "a"


@pytest.mark.parametrize("kwargs, message", [
    ({"rate_hz": 0.5}, "rate_hz: 0.5 is outside \\[1.0, 10.0\\]"),
    ({"rate_hz": float("nan")}, "rate_hz: must be finite"),
    ({"rate_hz": "fast"}, "rate_hz: must be a number"),
    ({"mode": "c"}, "mode: must be one of \\('a', 'b'\\), got 'c'"),
    ({"offset_m": (0.0, 1.0)}, "x.offset_m: must be 3 finite values"),
    ({"count": 1.0}, "count: must be an integer"),
    ({"count": True}, "count: must be an integer"),
    ({"count": 6}, "count: 6 is outside \\[0, 5\\]"),
])
def test_a_field_is_checked_against_its_spec(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        _Cfg(**kwargs)


def test_a_shared_spec_keeps_its_name_and_default_with_local_bounds():
    spec = FIGURES["imu.gyro_bias_std_rad_s"]

    @dataclass(frozen=True)
    class Local:
        bias: float = shared(spec, min_value=1e-9)

    (local,) = specs_of(Local)
    assert local.name == spec.name and local.default == spec.default
    assert local.min_value == 1e-9 and spec.min_value == 0.0
    check_value(spec, 0.0)
    with pytest.raises(ConfigError):
        check_value(local, 0.0)
