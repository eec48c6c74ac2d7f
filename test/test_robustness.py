"""Wind, turbulence and model mismatch flown in-process (coquad_campaign's runner: the
nodes' cores, bit-identical to the lockstep graph, test/test_campaign_identity.py): the
set-point in a 5 m/s wind from 8 directions with moderate Dryden turbulence, the same wind on
the circle, the model mismatch without chatter, a crosswind gust, PD + integral in wind, each
rejected by the integral forms (TLQR LQI + Paparazzi's horizontal integral in the guidance).
Numbers are printed (``pytest -s``). Set-point errors are the mean over the last 5 s, as the
target says. The Dryden seed is the default one (sim:seed 0); docs/robustness.md has seed 1
too. The integral forms are flown by name (``--profile wind``); one test flies the profile
against the documented form's six parameters.
"""

import json
import math

import numpy as np
import pytest

from coquad_campaign.case import plan_of
from coquad_campaign.profiles import WIND, profile_args, set_args, sets_of
from coquad_campaign.runner import Flight
from coquad_testing import in_process

#: the integral forms (campaigns/wind.yaml, docs/robustness.md): LQI in the controller,
#: Paparazzi's horizontal integral and a stiffer position loop in the guidance
INTEGRAL = profile_args([WIND])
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


def test_the_wind_campaigns_fly_the_profile_by_name():
    """campaigns/wind.yaml's integral forms and every case of wind_sweep.yaml fly
    ``--profile wind`` and set none of its parameters themselves (no second copy)."""
    from pathlib import Path

    from coquad_campaign import spec
    campaigns = Path(__file__).parents[1] / "campaigns"
    own = set(sets_of(WIND))

    def flies_it(case) -> bool:
        profiles = [case.argv[i + 1] for i, a in enumerate(case.argv) if a == "--profile"]
        sets = {case.argv[i + 1].partition("=")[0] for i, a in enumerate(case.argv)
                if a == "--set"}
        assert not sets & own, case.argv
        return profiles == [WIND]

    wind = spec.load(campaigns / "wind.yaml").cases
    assert {c.factors["form"]: flies_it(c) for c in wind} == {"integral": True, "paper": False}
    sweep = spec.load(campaigns / "wind_sweep.yaml").cases
    assert len(sweep) == 32 and all(flies_it(c) for c in sweep)
    # docs/robustness.md explains each of the profile's values: the profile's
    doc = (campaigns.parent / "docs" / "robustness.md").read_text()
    for key, value in sets_of(WIND).items():
        assert f"`{key}: {json.dumps(value)}`" in doc, key


#: the robustness table's integral form as docs/robustness.md states it, parameter by
#: parameter: what ``--profile wind`` must fly
DOCUMENTED_INTEGRAL = {"controller:tlqr.integral": True, "guidance:pd.ki_1_s": 0.6,
                       "guidance:pd.max_integral_rad": 0.25, "guidance:pd.kp_rad_m": 0.65,
                       "guidance:pd.kd_rad_s_m": 0.4, "guidance:pd.max_bank_rad": 0.6981}


def test_profile_wind_flies_the_documented_integral_form_bit_for_bit(tmp_path):
    """The table's "TLQR + I, wind + turbulence" case (seed 1) flown with ``--profile wind``
    and with the six ``--set``s: every state, system command and agent command equal (over
    its first 15 s: the two plan the same parameters, so a longer flight shows no more)."""
    from coquad_campaign.case import fly_with_rows
    air = ("--scenario", "setpoint", "--duration", "15", "--set", "sim:seed=1",
           "--set", wind_from(0.0), "--set", "sim:wind.turbulence=moderate")
    flights = {}
    for name, form in (("profile", INTEGRAL), ("sets", set_args(DOCUMENTED_INTEGRAL)),
                       ("paper", ())):
        result, flights[name] = fly_with_rows([*air, *form], tmp_path / name, record=False)
        print(f"{name}: final horizontal {result['final_horizontal_error_m']!r} m")
    by_profile, by_sets, paper = flights["profile"], flights["sets"], flights["paper"]

    def series(f):
        return [f.state, f.system_command, *(a for _, a in sorted(f.agents.items()))]

    assert len(by_profile.agents) == len(by_sets.agents) == 2
    for a, b in zip(series(by_profile), series(by_sets), strict=True):
        assert np.array_equal(a.step, b.step) and np.array_equal(a.t_s, b.t_s)
        assert a.fields.keys() == b.fields.keys()
        for k in a.fields:
            assert np.array_equal(a.fields[k], b.fields[k]), k
    # the form is not the paper's: the comparison above compares different flights
    assert not np.array_equal(by_profile.state["position_ned_m"], paper.state["position_ned_m"])
    assert by_profile.run["profiles"][0]["set"] == DOCUMENTED_INTEGRAL     # run.json
    report = (tmp_path / "profile" / "report.md").read_text()
    assert "## Profiles" in report and "| wind |" in report and \
        "guidance:pd.max_bank_rad = 0.6981" in report
    assert "## Profiles" not in (tmp_path / "sets" / "report.md").read_text()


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
