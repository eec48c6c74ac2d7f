"""PX4 topic names (relative: they resolve in the vehicle's namespace, ``px4_n``), without the
version suffix that PX4 v1.16 and later append (``releases.py``: the name per release line).

From ``src/modules/uxrce_dds_client/dds_topics.yaml`` (``/fmu/in/...`` and ``/fmu/out/...``;
the same entries in v1.15 and in PX4's main branch, the file carries no version suffix; a
namespace ``-n px4_n`` prefixes them).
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
