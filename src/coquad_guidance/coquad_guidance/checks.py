"""Validation helpers shared by the guidance cores: errors name the ROS parameter."""

from __future__ import annotations

import math

#: [m/s^2] standard gravity. Paparazzi states the vertical limits in g; the guidance works in
#: accelerations and angles and needs no vehicle description, so it uses the standard value.
GRAVITY_M_S2 = 9.81


class GuidanceConfigError(ValueError):
    """A guidance parameter is invalid; the message names the parameter."""


def require(ok: bool, name: str, message: str) -> None:
    """Raise ``GuidanceConfigError("name: message")`` unless ``ok``."""
    if not ok:
        raise GuidanceConfigError(f"{name}: {message}")


def finite(value) -> bool:
    """True for a finite real number (bool excluded)."""
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


def positive(value, name: str) -> None:
    require(finite(value) and value > 0.0, name, f"must be a finite number > 0, got {value!r}")


def triple(value, name: str, check) -> tuple[float, float, float]:
    """Three finite numbers each passing ``check``; returned as a float tuple."""
    require(len(value) == 3 and all(finite(v) and check(v) for v in value), name,
            f"must be three valid values (roll, pitch, yaw), got {list(value)!r}")
    return tuple(float(v) for v in value)


def clamp(value: float, lo: float, hi: float) -> float:
    return lo if value < lo else hi if value > hi else value
