"""Motion capture: each agent's pose from an external tracking system. Pure.

Sample data: ``position_ned_m`` (the agent's origin, world NED), ``quaternion`` (agent FRD ->
NED). Message: geometry_msgs/PoseStamped on ``agent_j/mocap/pose``, the agent frame in
``map`` (ENU/FLU).
"""

from __future__ import annotations

from coquad_model.rotations import quat_ned_frd_to_enu_flu
from coquad_model.schema import ParameterSpec
from coquad_model.sensor_kinds.kind import (
    Channel,
    SensorKind,
    enu,
    ned,
    ned_frd,
    noise,
    outage,
    timing,
)


def fill(msg, d: dict, _c) -> None:
    p = msg.pose.position
    p.x, p.y, p.z = enu(d["position_ned_m"])
    o = msg.pose.orientation
    o.w, o.x, o.y, o.z = (float(v) for v in quat_ned_frd_to_enu_flu(d["quaternion"]))


def parse(m, _c) -> dict:
    return {"position_ned_m": ned(m.pose.position), "quaternion": ned_frd(m.pose.orientation)}


FIGURES = (
    noise("mocap.position_std_m", 0.0005, "[m] motion-capture position noise per axis"),
    noise("mocap.attitude_std_rad", 0.002,
          "[rad] motion-capture attitude noise per axis (rotation vector, agent frame)"),
)

KIND = SensorKind(
    "mocap",
    (Channel("mocap", "mocap/pose", "geometry_msgs/msg/PoseStamped", True, fill, parse),),
    FIGURES,
    (
        *timing("mocap", "motion-capture", 120.0, (1.0, 1000.0), 0.008),
        *FIGURES,
        ParameterSpec("mocap.dropout_probability", 0.01,
                      "[-] probability that one sample of one agent is lost", 0.0, 1.0),
        *outage("mocap", "mocap body"),
        ParameterSpec("mocap.outlier_agent", 0,
                      "[-] agent whose first sample at or after outlier_time_s is offset "
                      "(0: none)", 0, 1000),
        ParameterSpec("mocap.outlier_time_s", 0.0, "[s] time of the injected outlier",
                      0.0, None),
        ParameterSpec("mocap.outlier_offset_ned_m", [1.0, 0.0, 0.0],
                      "[m] position offset of the injected outlier, world NED", length=3),
    ),
)
