"""GNSS receiver: each agent's antenna position and velocity, and the NED origin they are
measured about. Pure.

Sample data: ``position_ned_m`` (antenna, world NED), ``velocity_ned_m_s``. Messages: the
position as sensor_msgs/NavSatFix on ``agent_j/gnss/fix`` (latitude/longitude/altitude about
the origin, ``ned_to_geodetic``; diagonal covariance of the configured stds), the velocity
as geometry_msgs/TwistStamped on ``agent_j/gnss/velocity``, linear ENU in ``map``.
"""

from __future__ import annotations

from coquad_model.geodesy import geodetic_to_ned, ned_to_geodetic
from coquad_model.schema import ParameterSpec
from coquad_model.sensor_kinds.kind import Channel, SensorKind, enu, ned, noise, timing


def fill_fix(msg, d: dict, c) -> None:
    msg.latitude, msg.longitude, msg.altitude = ned_to_geodetic(
        d["position_ned_m"], c.gnss_origin_lat_deg, c.gnss_origin_lon_deg, c.gnss_origin_alt_m)
    status = type(msg.status)
    msg.status.status = status.STATUS_FIX
    msg.status.service = status.SERVICE_GPS
    h, v = c.gnss_horizontal_std_m ** 2, c.gnss_vertical_std_m ** 2
    msg.position_covariance = [h, 0.0, 0.0, 0.0, h, 0.0, 0.0, 0.0, v]
    msg.position_covariance_type = type(msg).COVARIANCE_TYPE_DIAGONAL_KNOWN


def parse_fix(m, c) -> dict:
    return {"position_ned_m": geodetic_to_ned(m.latitude, m.longitude, m.altitude,
                                              c.gnss_origin_lat_deg, c.gnss_origin_lon_deg,
                                              c.gnss_origin_alt_m)}


def fill_velocity(msg, d: dict, _c) -> None:
    lin = msg.twist.linear
    lin.x, lin.y, lin.z = enu(d["velocity_ned_m_s"])


def parse_velocity(m, _c) -> dict:
    return {"velocity_ned_m_s": ned(m.twist.linear)}


#: the NED origin both sides assume (no noise: the estimator's bounds are the same)
ORIGIN = (
    ParameterSpec("gnss.origin_lat_deg", 52.0, "[deg] latitude of the NED origin",
                  -89.0, 89.0),
    ParameterSpec("gnss.origin_lon_deg", 4.4, "[deg] longitude of the NED origin",
                  -180.0, 180.0),
    ParameterSpec("gnss.origin_alt_m", 0.0, "[m] altitude of the NED origin"),
)
FIGURES = (
    noise("gnss.horizontal_std_m", 1.0, "[m] GNSS horizontal position noise per axis"),
    noise("gnss.vertical_std_m", 2.0, "[m] GNSS vertical position noise"),
    noise("gnss.velocity_std_m_s", 0.1, "[m/s] GNSS velocity noise per axis"),
    *ORIGIN,
)

KIND = SensorKind(
    "gnss",
    (Channel("gnss", "gnss/fix", "sensor_msgs/msg/NavSatFix", True, fill_fix, parse_fix),
     Channel("gnss_velocity", "gnss/velocity", "geometry_msgs/msg/TwistStamped", True,
             fill_velocity, parse_velocity)),
    FIGURES,
    (
        *timing("gnss", "GNSS", 10.0, (0.1, 100.0), 0.1),
        *FIGURES,
    ),
    message_fields=("gnss.origin_lat_deg", "gnss.origin_lon_deg", "gnss.origin_alt_m",
                    "gnss.horizontal_std_m", "gnss.vertical_std_m"),
)
