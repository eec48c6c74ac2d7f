"""From hover, steps in roll, pitch, yaw and altitude references are tracked by TLQR and PD
without steady-state error.

Flown in-process (coquad_campaign's runner: the nodes' cores with the step protocol,
bit-identical to the lockstep graph) with the launcher's parameters; the test is the reference
source in the guidance's place, as a node answering every state with an AttitudeReference of
the same step would be (the controller pairs state k with reference k - 1). Run with ``-s``
to print rise time, overshoot and peak per-agent thrust per step.
"""

import math

import numpy as np
import pytest

from coquad_campaign.runner import Flight
from coquad_model import layout as ly
from coquad_testing.in_process import node_parameters

HOVER_Z_M = -2.0
WINDOW_S = 5.0
# (name, index into (roll, pitch, yaw, z), step size); each held for WINDOW_S then released
STEPS = [("roll", 0, 0.1), ("pitch", 1, 0.1), ("yaw", 2, 0.2), ("altitude", 3, -1.0)]
DURATION_S = WINDOW_S * (2 * len(STEPS) + 1)


def reference_at(t_s: float) -> np.ndarray:
    """(phi, theta, psi, z) references: hover, then each step on for a window, then off."""
    ref = np.array([0.0, 0.0, 0.0, HOVER_Z_M])
    k = int(t_s // WINDOW_S) - 1
    if k >= 0 and k % 2 == 0 and k // 2 < len(STEPS):
        _, i, size = STEPS[k // 2]
        ref[i] += size
    return ref


class StepReference:
    """``Guidance.update``'s contract: the attitude reference (``REF_*`` layout) of the
    schedule, rates and accelerations zero (an AttitudeReference with only its angles and
    altitude set), no position reference."""

    def __init__(self):
        self.attitude = np.zeros(ly.REF_SIZE)
        self.position = np.zeros(ly.POSREF_SIZE)

    def update(self, state, t_s: float):
        r = reference_at(t_s)
        self.attitude[ly.REF_EULER] = r[:3]
        self.attitude[ly.REF_Z] = r[3]
        return self.attitude, self.position


class Sink:
    """The states, each step's largest agent thrust and the sim's last status."""

    def __init__(self):
        self.t, self.y, self.thrust_t, self.thrust, self.sim = [], [], [], [], {}

    def state(self, k, ns, x, xl, q, odometry, markers, rotor_thrusts_n=None):
        self.t.append(ns * 1e-9)
        self.y.append([*xl[6:9], xl[2]])            # (phi, theta, psi, z)

    def agents(self, k, ns, rows, saturated):
        self.thrust_t.append(ns * 1e-9)
        self.thrust.append(max(r[0] for r in rows))

    def diagnostics(self, msg):
        for status in msg.status:
            if status.name == "sim: plant":
                self.sim = {kv.key: kv.value for kv in status.values}

    def answers(self, *a): ...

    def agent_status(self, *a): ...

    def wind(self, *a): ...


def step_metrics(t, y, t0, size):
    """Rise time 10-90 %, overshoot % and final error of the response y - y(t0) to a step."""
    sel = (t >= t0) & (t < t0 + WINDOW_S)
    tt, yy = t[sel] - t0, (y[sel] - y[sel][0]) / size
    rise = tt[np.argmax(yy >= 0.9)] - tt[np.argmax(yy >= 0.1)]
    return rise, max(0.0, (yy.max() - 1.0) * 100.0), (1.0 - yy[-1]) * abs(size)


@pytest.mark.parametrize("controller", ["tlqr", "pd"])
def test_steps_from_hover(controller):
    flight = Flight(node_parameters(
        "--controller", controller, "--duration", str(DURATION_S),
        "--set", f"sim:initial_position_ned_m=[0.0, 0.0, {HOVER_Z_M}]"))
    flight.guidance = StepReference()
    sink = Sink()
    flight.run(sink)
    # as the graph's exit 0: every step flown and answered, no command refused, no failsafe
    assert flight.steps == round(DURATION_S * flight.rate_hz)
    assert len(sink.thrust) == len(sink.t) == flight.steps + 1
    assert flight.invalid_commands == 0
    assert sink.sim.get("failsafe_engaged") in ("False", "false"), sink.sim

    t, y = np.array(sink.t), np.array(sink.y)
    thrust, at = np.array(sink.thrust), np.array(sink.thrust_t)
    for n, (name, i, size) in enumerate(STEPS):
        t_on = WINDOW_S * (2 * n + 1)
        rise, overshoot, final = step_metrics(t, y[:, i], t_on, size)
        peak = thrust[(at >= t_on) & (at < t_on + WINDOW_S)].max()
        print(f"{controller} {name} step {size:+g}: rise {rise:.3f} s, overshoot "
              f"{overshoot:.1f} %, final error {final:.2e}, peak agent thrust {peak:.2f} N")
        assert abs(final) < 0.02 * abs(size), f"{name}: steady-state error {final:.3g}"
        assert math.isfinite(rise) and rise > 0
    assert np.all(np.isfinite(y))


def test_reference_schedule_is_what_the_test_claims():
    """The schedule itself: hover, then each axis stepped in its own window."""
    assert np.allclose(reference_at(0.5), [0, 0, 0, HOVER_Z_M])
    assert np.allclose(reference_at(WINDOW_S + 0.1), [0.1, 0, 0, HOVER_Z_M])
    assert np.allclose(reference_at(2 * WINDOW_S + 0.1), [0, 0, 0, HOVER_Z_M])
    assert np.allclose(reference_at(7 * WINDOW_S + 0.1), [0, 0, 0, HOVER_Z_M - 1.0])
