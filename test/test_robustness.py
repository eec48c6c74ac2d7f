"""Wind, turbulence and model mismatch flown in-process (coquad_campaign's runner: the
nodes' cores, bit-identical to the lockstep graph, test/test_campaign_identity.py): the
set-point in a 5 m/s wind from 8 directions with moderate Dryden turbulence, the same wind on
the circle, the model mismatch without chatter, a crosswind gust, PD + integral in wind, each
rejected by the integral forms (TLQR LQI + Paparazzi's horizontal integral in the guidance).
Numbers are printed (``pytest -s``). Set-point errors are the mean over the last 5 s, as the
target says. The Dryden seed is the default one (sim:seed 0); docs/robustness.md has seed 1
too.
"""

import math

import numpy as np
import pytest

from coquad_campaign.case import plan_of
from coquad_campaign.profiles import WIND_INTEGRAL, set_args
from coquad_campaign.runner import Flight
from coquad_testing import in_process

#: the integral forms (campaigns/wind.yaml, docs/robustness.md): LQI in the controller,
#: Paparazzi's horizontal integral and a stiffer position loop in the guidance
INTEGRAL = set_args(WIND_INTEGRAL)
GOAL = (50.0, 50.0, -3.0)     # the set-point mission's default goal (NED)


class Sink:
    """Keeps the positions, the agents' moments and the sim's last status (the runner's sink
    protocol)."""

    def __init__(self):
        self.p, self.m, self.sim = [], [], {}

    def state(self, k, ns, x, xl, q, odometry, markers, rotor_thrusts_n=None):
        self.p.append(xl[0:3])

    def agents(self, k, ns, rows, saturated):
        self.m.append([r[1:4] for r in rows])

    def answers(self, *a): ...

    def agent_status(self, *a): ...

    def diagnostics(self, msg):
        for status in msg.status:
            if status.name == "sim: plant":
                self.sim = {kv.key: kv.value for kv in status.values}

    def wind(self, *a): ...


def last_5_s_errors(p: np.ndarray, rate_hz: float) -> tuple[float, float]:
    """Mean horizontal and altitude distance to the goal over the last 5 s of positions."""
    last = p[-round(5.0 * rate_hz):]
    horizontal = float(np.hypot(last[:, 0] - GOAL[0], last[:, 1] - GOAL[1]).mean())
    altitude = float(np.abs(last[:, 2] - GOAL[2]).mean())
    return horizontal, altitude


def fly(*argv, duration=45):
    plan = plan_of(["--scenario", "setpoint", "--duration", str(duration), *argv,
                    "--out", "unused"])
    sink = Sink()
    f = Flight(plan.node_parameters).run(sink)
    # what the launcher's verdict would add in-process (no node can die, no message be lost):
    # every command valid, the sim's failsafe never engaged
    assert f.invalid_commands == 0 and sink.sim.get("failsafe_engaged") == "False", sink.sim
    return *last_5_s_errors(np.array(sink.p), f.rate_hz), np.array(sink.m), f.rate_hz


def wind_from(deg: float, speed: float = 5.0) -> str:
    to = math.radians(deg + 180.0)
    return f"sim:wind.velocity_ned_m_s=[{speed * math.cos(to):.4f},{speed * math.sin(to):.4f},0.0]"


@pytest.mark.parametrize("from_deg", [0, 45, 90, 135, 180, 225, 270, 315])
def test_setpoint_in_5_m_s_wind_and_moderate_turbulence(from_deg):
    h, z, _, _ = fly("--set", wind_from(from_deg), "--set", "sim:wind.turbulence=moderate",
                     *INTEGRAL)
    print(f"wind from {from_deg} deg: horizontal {h:.3f} m, altitude {z:.4f} m (last 5 s)")
    assert h <= 0.10 and z <= 0.05


def max_alternations(m: np.ndarray) -> int:
    """Longest run of period-to-period sign flips of any agent moment (chatter)."""
    s = np.sign(m.reshape(len(m), -1))
    flips = (s[1:] * s[:-1]) < 0
    best = 0
    for col in flips.T:
        run = 0
        for f in col:
            run = run + 1 if f else 0
            best = max(best, run)
    return best


def test_circle_in_5_m_s_wind_and_moderate_turbulence(tmp_path, from_deg=45):
    """The full 110 s circle (the report's circle metrics, as the launcher judges it), the
    wind from the north-east. docs/robustness.md has 8 directions, 2 seeds."""
    r = in_process.fly(tmp_path / "circle", "--scenario", "circle", "--set", wind_from(from_deg),
                       "--set", "sim:wind.turbulence=moderate", *INTEGRAL, "--no-report",
                       record=False)
    assert r.code in (0, 6), r.output
    c = r.metrics["circle"]
    print(f"circle, wind from {from_deg} deg: RMS radial {c['rms_radial_error_m']:.3f} m, "
          f"altitude {c['rms_altitude_error_m']:.4f} m")
    assert c["joined"] and c["rms_radial_error_m"] <= 0.20 and c["rms_altitude_error_m"] <= 0.05


def test_the_wind_campaigns_fly_the_documented_profile():
    """campaigns/wind.yaml and wind_sweep.yaml repeat coquad_campaign.profiles.WIND_INTEGRAL:
    kept equal."""
    from pathlib import Path

    import yaml
    campaigns = Path(__file__).parents[1] / "campaigns"
    wind = yaml.safe_load((campaigns / "wind.yaml").read_text())
    (form,) = [f for f in wind["factors"]["form"] if f["name"] == "integral"]
    assert {k: v for k, v in form["set"].items() if k != "controller:pd.ki"} == WIND_INTEGRAL
    sweep = yaml.safe_load((campaigns / "wind_sweep.yaml").read_text())["base"]["set"]
    assert {k: v for k, v in sweep.items() if k in WIND_INTEGRAL} == WIND_INTEGRAL


MISMATCH = ("--set", "sim:truth.payload_mass_scale=1.2",
            "--set", "sim:truth.payload_cg_shift_m=[0.2,0.0,0.0]",
            "--set", "sim:truth.motor_time_constant_s=0.02", *INTEGRAL)


def test_mismatch_within_tolerance_and_no_chatter(tmp_path):
    """Plant: payload 20 % heavier, CG 0.2 m along the beam, motors lag 20 ms; the nodes
    believe the default vehicle: in tolerance (the launcher's verdict, exit 0: every command
    valid, no failsafe), run.json reports the plant's vehicle, no chatter."""
    r = in_process.fly(tmp_path / "m", "--scenario", "setpoint", "--duration", "45",
                       *MISMATCH, record=False)
    assert r.code == 0, r.output
    assert r.flight.diagnostics["sim: plant"]["values"]["failsafe_engaged"] is False
    assert r.run_info["truth_vehicle"]["vehicle.payload.mass_kg"] == [1.0, 1.2]
    state = r.flight.state
    rate = round(1.0 / (state.t_s[1] - state.t_s[0]))
    h, z = last_5_s_errors(state["position_ned_m"], rate)
    m = np.stack([np.column_stack([a[f"moment_{i}_nm"] for i in "xyz"])
                  for _, a in sorted(r.flight.agents.items())], axis=1)
    run = max_alternations(m[-round(20 * rate):])
    print(f"mismatch: horizontal {h:.4f} m, altitude {z:.4f} m, longest sign-flip run {run}")
    assert h < 0.10 and z < 0.05
    assert run < 3


def test_gust_rejected():
    """A 5 m/s 1-cosine crosswind gust of 2 s while holding at the goal (t = 30 s)."""
    h, z, _, _ = fly("--set", "sim:wind.gust_amplitude_ned_m_s=[0.0,5.0,0.0]",
                     "--set", "sim:wind.gust_start_s=30.0", *INTEGRAL)
    print(f"gust: horizontal {h:.4f} m, altitude {z:.4f} m (last 5 s)")
    assert h <= 0.10 and z <= 0.05


def test_pd_with_integral_rejects_a_steady_wind_the_paper_pd_does_not():
    wind = ("--set", wind_from(0.0), "--controller", "pd")
    h_paper, _, _, _ = fly(*wind)
    h_int, z_int, _, _ = fly(*wind, "--set", "controller:pd.ki=[3.0,10.0,0.7,5.0]", *INTEGRAL)
    print(f"PD in 5 m/s wind: {h_paper:.3f} m; PD + integral: {h_int:.4f} m, {z_int:.4f} m")
    assert h_int <= 0.10 and z_int <= 0.05
    assert h_paper > 3 * h_int
