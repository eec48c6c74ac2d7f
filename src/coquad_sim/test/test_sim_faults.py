"""Plant faults in the sim core and its driver, pure: the ``faults`` parameter acts at its step,
a lost link holds the last command until the watchdog's timeout and then flies the failsafe,
the agents' reports say what a driver sees (and not an unannounced rotor) on change and at the
heartbeat, and the inject_fault service schedules now as the next step or refuses."""

from __future__ import annotations

import numpy as np
import pytest

from coquad_model.agent_health import HEALTH_DEGRADED, HEALTH_LOST, HEALTH_OK
from coquad_sim.config import SIM_NODE_PARAMETERS
from coquad_sim.core import SimCore
from coquad_sim.driver import SimDriver
from coquad_sim.watchdog import hover_commands

RATE = 250.0


def _core(**values) -> SimCore:
    v = {s.name: s.default for s in SIM_NODE_PARAMETERS}
    v.update({"initial_position_ned_m": [0.0, 0.0, -20.0], "duration_s": 3.0, **values})
    return SimCore(v)


def _fly(core: SimCore, until: int, command=None):
    """Step 0..until with each agent's hover command (or ``command(k)``); the SimSteps."""
    hover = hover_commands(core.model)
    out = [core.start(0.0)]
    while out[-1].step < until:
        k = out[-1].step
        u = hover if command is None else command(k)
        for j in range(core.n_agents):
            core.offer(j, *u[j], k / RATE)
        core.apply(k / RATE)
        out.append(core.advance())
    return out


def test_a_scheduled_fault_acts_from_its_step():
    core = _core(faults=["at 0.4 s: agent 2 off"])
    steps = _fly(core, 99)
    assert (core.plant.rotor_speeds_rad_s > 0).all()           # not yet: step 100 acts
    assert steps[-1].faults_started == ()
    steps += _fly_on(core, 100)
    assert steps[-1].faults_started[0].what == "agent 2 off"
    assert (core.plant.rotor_speeds_rad_s > 0).all()           # state 100: flown without
    core.apply(100 / RATE)
    core.advance()
    assert (core.plant.rotor_speeds_rad_s[1] == 0).all() and (core.plant.rotor_speeds_rad_s[0]
                                                               > 0).all()
    assert dict(core.status(_facts(core)).values)["plant_faults"] == "agent 2 off @ step 100"


def _fly_on(core: SimCore, until: int):
    hover, out = hover_commands(core.model), []
    while core.step < until:
        k = core.step
        for j in range(core.n_agents):
            core.offer(j, *hover[j], k / RATE)
        core.apply(k / RATE)
        out.append(core.advance())
    return out


def _facts(core):
    from coquad_sim.core import SimFacts
    from coquad_sim.lockstep import RealtimeArrivals, StepBarrier
    n = core.n_agents
    return SimFacts("running", RATE, 0, 0, 0, 0, (), (), StepBarrier(n), RealtimeArrivals(n))


def test_a_lost_link_holds_the_last_command_then_flies_the_failsafe():
    core = _core(faults=["at 0.2 s: agent 1 link lost"], failsafe="motors_off",
                 watchdog_timeout_s=0.1)
    hover = hover_commands(core.model)
    # before the loss a slightly stronger command; after it the agent hears nothing
    steps = _fly(core, 120, lambda k: hover * (1.02 if k < 50 else 0.5))
    reports = {s.step: {r.agent: r for r in s.agent_reports} for s in steps}
    assert core.watchdog.unheard[0] == 70 and core.watchdog.rejected == [0, 0]
    # held: the command of step 49 flew until its age exceeded 0.1 s, at step 75
    last = 49 / RATE
    first_failsafe = next(k for k in range(50, 120) if k / RATE - last > 0.1)
    assert first_failsafe == 75
    assert core.watchdog.engaged[0] and core.watchdog.engagements == [1, 0]
    r50 = reports[50][1]
    assert (r50.health, r50.link_ok, r50.failsafe, r50.armed) == (HEALTH_LOST, False, False,
                                                                  True)
    # the failsafe engaged in the period from step 75: the report of step 76 says it
    assert 76 in reports and reports[76][1].failsafe and 2 not in reports[76]
    assert (core.plant.rotor_speeds_rad_s[0] == core.plant.rotors.omega_min_rad_s).all()


def test_the_reports_say_what_a_driver_sees():
    core = _core(faults=["at 0.1 s: agent 1 rotor 2 stops, reported",
                         "at 0.1 s: agent 2 rotor 3 thrust 0.2",        # unannounced
                         "at 0.2 s: agent 2 off"], status_period_s=0.5)
    steps = _fly(core, 140)
    released = [(s.step, r.agent, r.health, r.armed, r.rotor_failed, r.reason, s.health_changed)
                for s in steps for r in s.agent_reports]
    assert released == [
        (0, 1, HEALTH_OK, True, (False,) * 4, "", False),          # the first heartbeat
        (0, 2, HEALTH_OK, True, (False,) * 4, "", False),
        (25, 1, HEALTH_DEGRADED, True, (False, True, False, False), "rotor 2 failed (ESC)",
         True),                                   # agent 2's broken propeller: no report
        (50, 2, HEALTH_LOST, False, (False,) * 4, "motors off", True),
        (125, 1, HEALTH_DEGRADED, True, (False, True, False, False), "rotor 2 failed (ESC)",
         False),                                  # the heartbeat: every agent
        (125, 2, HEALTH_LOST, False, (False,) * 4, "motors off", False)]
    assert all(r.step == s.step for s in steps for r in s.agent_reports)


def test_inject_now_acts_at_the_next_step_and_bad_text_is_refused():
    core = _core()
    d = SimDriver(core, _Graph(), _Output(), wall=lambda: 0.0)
    assert d.inject("agent 1 rotor 1 thrust 0.5") == (
        True, "agent 1 rotor 1 thrust 0.5: acts from step 0 (t = 0 s)")  # before the start
    d.start()
    hover = hover_commands(core.model)
    for k in range(10):
        for j in range(2):
            d.command(j, k, *hover[j])
    assert core.step == 10
    ok, message = d.inject("agent 2 link lost")
    assert ok and message == "agent 2 link lost: acts from step 11 (t = 0.044 s)"
    assert d.inject("at 0.02 s: agent 2 off") == (
        False, "refused: 'at 0.02 s: agent 2 off': step 5 (t = 0.02 s) is past: the sim is at "
               "step 10 (t = 0.04 s)")
    assert d.inject("agent 3 off")[1].startswith("refused: 'agent 3 off': agent 3: outside")
    assert d.inject("at 1 s: agent 2 rotor 9 stops")[1].endswith("rotor 9: outside 1..4")
    for j in range(2):
        d.command(j, 10, *hover[j])
    assert core.step == 11 and core.watchdog.link_lost == [False, True]
    np.testing.assert_array_equal(core.plant.rotor_factors[0], [0.5, 1, 1, 1])


@pytest.mark.parametrize("faults, named", [
    (["agent 3 off"], r"faults\[0\]: 'agent 3 off': agent 3: outside 1..2"),
    (["agent 1 off", 7], r"faults: must be a list of strings"),
])
def test_the_faults_parameter_is_refused_by_name(faults, named):
    with pytest.raises(ValueError, match=named):
        _core(faults=faults)


class _Graph:
    def recorder_present(self):
        return False

    def connected(self):
        return True

    def unmatched(self):
        return []

    def unrecorded(self):
        return []

    def conflicts(self):
        return []


class _Output:
    def __init__(self):
        self.events = []

    def publish(self, out):
        pass

    def telemetry(self, out):
        pass

    def diagnostics(self, status, stamp_ns):
        pass

    def log(self, event):
        self.events.append(event)

    def ticking(self, on):
        pass
