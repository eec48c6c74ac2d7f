"""Wind, turbulence and model mismatch, rejected by the integral forms (TLQR LQI +
Paparazzi's horizontal integral in the guidance), flown in-process as the launcher plans them
(coquad_campaign's runner, bit-identical to the lockstep graph; the run directory is the
launcher's). The 8-direction sweep, the gust and PD + integral are in test/test_robustness.py.
Numbers are printed (``pytest -s``); errors are the mean over the last 5 s of the record."""

import math

import numpy as np

from coquad_campaign.profiles import WIND_INTEGRAL, set_args
from coquad_testing.in_process import fly
from coquad_tools.recording import read_run

#: the integral forms (campaigns/wind.yaml, docs/robustness.md)
INTEGRAL = set_args(WIND_INTEGRAL)


def last_5_s_errors(out):
    f = read_run(out)
    goal = np.asarray(f.run["goal_ned_m"])
    t, p = f.state.t_s, f.state["position_ned_m"]
    last = t >= t[-1] - 5.0
    return (float(np.hypot(p[last, 0] - goal[0], p[last, 1] - goal[1]).mean()),
            float(np.abs(p[last, 2] - goal[2]).mean()))


def test_setpoint_in_5_m_s_wind_and_moderate_turbulence(tmp_path):
    to = math.radians(45.0 + 180.0)        # from the north-east
    wind = f"[{5.0 * math.cos(to):.4f},{5.0 * math.sin(to):.4f},0.0]"
    r = fly(tmp_path / "w", "--scenario", "setpoint", "--duration", "45",
            "--set", f"sim:wind.velocity_ned_m_s={wind}",
            "--set", "sim:wind.turbulence=moderate", *INTEGRAL)
    assert r.code in (0, 6), r.output
    horizontal, altitude = last_5_s_errors(tmp_path / "w")
    print(f"wind from 45 deg: horizontal {horizontal:.3f} m, altitude {altitude:.4f} m "
          f"(last 5 s), exit {r.code}")
    assert horizontal <= 0.10 and altitude <= 0.05


def test_setpoint_with_a_heavier_offset_payload_and_lagging_motors(tmp_path):
    """Plant: payload 20 % heavier, CG 0.2 m along the beam, motors lag 20 ms; the controller
    believes the default vehicle (run.json reports it)."""
    r = fly(tmp_path / "m", "--scenario", "setpoint", "--duration", "45",
            "--set", "sim:truth.payload_mass_scale=1.2",
            "--set", "sim:truth.payload_cg_shift_m=[0.2,0.0,0.0]",
            "--set", "sim:truth.motor_time_constant_s=0.02", *INTEGRAL)
    horizontal, altitude = last_5_s_errors(tmp_path / "m")
    print(f"mismatch: horizontal {horizontal:.4f} m, altitude {altitude:.4f} m (last 5 s)")
    assert r.code == 0, r.output
    assert horizontal < 0.10 and altitude < 0.05
    assert read_run(tmp_path / "m").run["truth_vehicle"]["vehicle.payload.mass_kg"] == [1.0, 1.2]
