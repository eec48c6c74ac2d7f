"""PX4 topic names (relative: they resolve in the vehicle's namespace, ``px4_n``).

From ``src/modules/uxrce_dds_client/dds_topics.yaml`` of PX4 v1.15 (``/fmu/in/...`` and
``/fmu/out/...``; a namespace ``-n px4_n`` prefixes them). ``VehicleStatus``'s name is a
parameter of the bridge (``status_topic``): v1.16 renamed it ``fmu/out/vehicle_status_v1``.
"""

OFFBOARD_CONTROL_MODE = "fmu/in/offboard_control_mode"
THRUST_SETPOINT = "fmu/in/vehicle_thrust_setpoint"
TORQUE_SETPOINT = "fmu/in/vehicle_torque_setpoint"
VEHICLE_COMMAND = "fmu/in/vehicle_command"
VEHICLE_COMMAND_ACK = "fmu/out/vehicle_command_ack"
VEHICLE_STATUS = "fmu/out/vehicle_status"
VEHICLE_ODOMETRY = "fmu/out/vehicle_odometry"


def vehicle_namespace(n: int) -> str:
    """PX4's multi-vehicle namespace of instance ``n`` (>= 1): ``px4_n``."""
    if n < 1:
        raise ValueError(f"PX4 instance {n}: coquad uses instances from 1 (namespace px4_n)")
    return f"px4_{n}"
