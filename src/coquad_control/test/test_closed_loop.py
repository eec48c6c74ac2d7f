"""The attitude and altitude steps without ROS: coquad_sim's plant + controller core + allocator.

From hover at 2 m, a step in roll, pitch, yaw and altitude reference for TLQR and PD; every
step must be tracked without steady-state error. ``python test_closed_loop.py`` prints the
table (rise time 10-90 %, overshoot, peak per-agent thrust) quoted in the README.
"""

import math

import numpy as np
import pytest

from coquad_control.allocator import Allocator
from coquad_control.controller_core import ControllerConfig, ControllerCore
from coquad_control.tune_pd import response_metrics
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.vehicle import VehicleDescription

plant_mod = pytest.importorskip("coquad_sim.plant")
from coquad_sim.config import PlantConfig  # noqa: E402

MODEL = VehicleModel.from_description(VehicleDescription())
RATE_HZ = 250.0
STEPS = {"roll": 0.1, "pitch": 0.1, "yaw": 0.2, "altitude": 1.0}
DURATION_S = {"tlqr": 8.0, "pd": 5.0}


def fly(controller: str, axis: str, duration_s: float | None = None) -> dict:
    plant = plant_mod.Plant(MODEL, PlantConfig(control_rate_hz=RATE_HZ, physics_rate_hz=500.0,
                                               initial_position_ned_m=(0.0, 0.0, -2.0)))
    core = ControllerCore(MODEL, ControllerConfig(controller=controller, rate_hz=RATE_HZ))
    alloc = Allocator(MODEL)
    ref = ly.make_reference(z_ned_m=-2.0)
    step = STEPS[axis]
    if axis == "altitude":
        ref[ly.REF_Z] -= step                 # climb: z is down
    else:
        ref[("roll", "pitch", "yaw").index(axis)] = step
    n = int(round((duration_s or DURATION_S[controller]) * RATE_HZ))
    y = np.empty(n)
    peak = 0.0
    saturated = 0
    for k in range(n):
        x = plant.true_state()
        core.update(k / RATE_HZ, x, ref)
        res = alloc.allocate(np.array(core.command))
        saturated += res.any_saturated
        peak = max(peak, float(res.u[:, 0].max()))
        plant.advance(res.u)
        xn = plant.true_state()
        y[k] = -(xn[2] + 2.0) if axis == "altitude" else xn[6 + ("roll", "pitch",
                                                                  "yaw").index(axis)]
    m = response_metrics(y, step, 1.0 / RATE_HZ)
    return m | {"peak_agent_thrust_n": peak, "saturated_steps": saturated,
                "final_error_pct": 100.0 * abs(m["final_error"]) / step}


@pytest.mark.parametrize("controller", ["tlqr", "pd"])
@pytest.mark.parametrize("axis", list(STEPS))
def test_step_tracked_without_steady_state_error(controller, axis):
    m = fly(controller, axis)
    assert m["final_error_pct"] < 1.0, m
    assert math.isfinite(m["rise_time_s"]) and m["overshoot_pct"] < 10.0, m
    assert m["peak_agent_thrust_n"] <= MODEL.vehicle.quad.thrust_max_n + 1e-9


if __name__ == "__main__":
    print("| controller | axis | step | rise 10-90 % [s] | overshoot [%] | final error [%] "
          "| peak agent thrust [N] | saturated steps |")
    print("|---|---|---|---|---|---|---|---|")
    for c in ("tlqr", "pd"):
        for a, s in STEPS.items():
            m = fly(c, a, 10.0)
            print(f"| {c} | {a} | {s:g} | {m['rise_time_s']:.3f} | {m['overshoot_pct']:.2f} | "
                  f"{m['final_error_pct']:.3f} | {m['peak_agent_thrust_n']:.2f} | "
                  f"{m['saturated_steps']} |")
