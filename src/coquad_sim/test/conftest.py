"""Vehicle models shared by the plant tests (fixtures returning factories)."""

from __future__ import annotations

import pytest

from coquad_model.model import VehicleModel
from coquad_model.vehicle import AgentPlacement, PayloadSpec, QuadrotorSpec, VehicleDescription


def _default_model(lag_s: float = 0.0) -> VehicleModel:
    """The default two-agent vehicle; ``lag_s``: its motors' time constant (0: no lag)."""
    return VehicleModel.from_description(VehicleDescription(
        quad=QuadrotorSpec(motor_time_constant_s=lag_s)))


def _irregular_model(lag_s: float = 0.0) -> VehicleModel:
    """3 agents, yawed, off the beam axis, offset payload CG: full inertia tensor."""
    agents = (AgentPlacement((0.6, 0.05, -0.06), 0.3), AgentPlacement((-0.4, -0.1, -0.08), -0.7),
              AgentPlacement((0.0, 0.15, -0.05), 1.2))
    payload = PayloadSpec(cg_offset_m=(0.3, 0.01, 0.0))
    return VehicleModel.from_description(VehicleDescription(
        quad=QuadrotorSpec(motor_time_constant_s=lag_s), payload=payload, agents=agents))


@pytest.fixture
def default_model():
    """``default_model(lag_s=0.0)``: the default two-agent vehicle."""
    return _default_model


@pytest.fixture
def irregular_model():
    """``irregular_model(lag_s=0.0)``: three yawed agents, offset CG, full inertia tensor."""
    return _irregular_model
