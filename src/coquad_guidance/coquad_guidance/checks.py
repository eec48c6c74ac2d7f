"""Validation for the guidance cores: ``coquad_model.validation`` raising
``GuidanceConfigError`` (errors name the ROS parameter), plus the guidance's own checks."""

from __future__ import annotations

from functools import partial

from coquad_model import validation, vehicle
from coquad_model.validation import finite

__all__ = ["GRAVITY_M_S2", "GuidanceConfigError", "clamp", "finite", "positive", "require",
           "triple"]

#: [m/s^2] Paparazzi states the vertical limits in g; the guidance works in accelerations and
#: angles and needs no vehicle description, so it uses the vehicle description's default g
GRAVITY_M_S2 = vehicle.GRAVITY_M_S2


class GuidanceConfigError(validation.ConfigError):
    """A guidance parameter is invalid; the message names the parameter."""


#: ``coquad_model.validation`` raising ``GuidanceConfigError``
require = partial(validation.require, error=GuidanceConfigError)
positive = partial(validation.positive, error=GuidanceConfigError)


def triple(value, name: str, check) -> tuple[float, float, float]:
    """Three finite numbers each passing ``check``; returned as a float tuple."""
    require(len(value) == 3 and all(finite(v) and check(v) for v in value), name,
            f"must be three valid values (roll, pitch, yaw), got {list(value)!r}")
    return tuple(float(v) for v in value)


def clamp(value: float, lo: float, hi: float) -> float:
    return lo if value < lo else hi if value > hi else value
