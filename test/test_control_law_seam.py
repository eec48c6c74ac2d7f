"""A control law registered by name (coquad_control.registry) is taken by the launcher's
``--controller`` and flown by the in-process runner, with no change to either (no ROS)."""

import pytest

from coquad_campaign.case import plan_of
from coquad_campaign.runner import Flight
from coquad_control import registry
from coquad_control.law import LawOutput

NAME = "zero_standin"


class ZeroLaw:
    """Stand-in: zero thrust and moments (the vehicle stays on the ground), zero errors."""

    def __init__(self, model, config):
        self.steps = 0

    def step(self, t_s, dt_s, x, ref):
        self.steps += 1
        return LawOutput((0.0, 0.0, 0.0, 0.0), (0.0,) * 8)

    def reset(self):
        pass

    def take_state(self, previous):
        pass

    def describe(self):
        return f"controller {NAME}"


@pytest.fixture
def zero_law():
    registry.register(NAME, ZeroLaw)
    yield NAME
    registry.unregister(NAME)


def test_the_launcher_and_the_runner_take_a_registered_law(zero_law):
    plan = plan_of(["--controller", zero_law, "--duration", "1"])
    assert plan.controller == zero_law
    assert plan.node_parameters["controller"]["controller"] == zero_law
    flight = Flight(plan.node_parameters).run()
    assert isinstance(flight.controller.law, ZeroLaw)
    assert flight.controller.law.steps > 0                 # it flew every referenced step
    assert flight.sim.plant.true_state()[2] == pytest.approx(0.0, abs=1e-6)   # still on the ground


def test_an_unregistered_law_is_refused_by_the_launcher():
    with pytest.raises(ValueError, match="--controller"):
        plan_of(["--controller", NAME])
