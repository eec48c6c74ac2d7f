"""Named parameter profiles: the settings a documented result was flown with, in one place.

``WIND_INTEGRAL`` is the integral form of docs/robustness.md: the LQI Tracking LQR,
Paparazzi's horizontal integral in the guidance (bounded at 0.25 rad, added after the bank
limit), a stiffer position loop (``kp`` 0.65 rad/m, ``kd`` 0.4 rad s/m: about 2.5 rad/s,
damping 0.8; 0.8 and 0.5 reject the turbulence better but oscillate with 20 ms motor lag) and
the 40 deg bank limit (the guidance's hard cap). In a 5 m/s wind with
moderate Dryden turbulence the gusts reach 11 to 12 m/s: at the default 20 deg (28.6 deg with
the integral) the bank saturates for tens of seconds and the circle leaves its track by up to
27 m. ``campaigns/wind.yaml`` repeats it (a test keeps the two equal).
"""

from __future__ import annotations

import json

WIND_INTEGRAL: dict[str, object] = {
    "controller:tlqr.integral": True,
    "guidance:pd.kp_rad_m": 0.65,
    "guidance:pd.kd_rad_s_m": 0.4,
    "guidance:pd.ki_1_s": 0.6,
    "guidance:pd.max_integral_rad": 0.25,
    "guidance:pd.max_bank_rad": 0.6981,
}


def set_args(profile: dict[str, object]) -> tuple[str, ...]:
    """The profile as launcher arguments: ``("--set", "node:name=value", ...)``."""
    out: list[str] = []
    for key, value in profile.items():
        out += ["--set", f"{key}={json.dumps(value)}"]
    return tuple(out)
