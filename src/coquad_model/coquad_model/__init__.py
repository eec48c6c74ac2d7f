"""coquad_model: the pure-python vehicle model shared by the coquad packages.

Never imports rclpy or message types (principle 1): vehicle description, rotations, mass
properties, mixing matrices and parameter files.
"""

from coquad_model.model import VehicleModel
from coquad_model.vehicle import (
                                  AgentPlacement,
                                  PayloadSpec,
                                  QuadrotorSpec,
                                  VehicleConfigError,
                                  VehicleDescription,
)

__all__ = ["AgentPlacement", "PayloadSpec", "QuadrotorSpec", "VehicleConfigError",
           "VehicleDescription", "VehicleModel"]
