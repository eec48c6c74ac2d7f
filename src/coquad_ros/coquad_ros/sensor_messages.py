"""The sensor messages of the graph, written once: for each sensor kind its topics, message
types and frames, how a sample becomes a message (the sim, a driver) and how a message becomes
a measurement (the estimator). The sim's node, the estimator's node and the in-process runner
all go through these functions, so a campaign flight reads the very floats the graph does.

Standard messages in REP-103 frames: positions ENU in ``map``, orientations FLU -> ENU, body
vectors FLU in the agent's frame ``agent_j``; inside coquad (samples and measurements) NED and
FRD. A sample's ``data`` keys are ``coquad_sim.sensors.Sample``'s.

The numbers a message carries besides a sample (the GNSS origin, the variances a driver
reports) come from a ``config`` with the attributes of ``SensorMessageConfig``; parsing needs
only the GNSS origin, the sea-level pressure and the odometry variances used where a message
says "unknown".
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import math

from geometry_msgs.msg import PoseStamped, TwistStamped
from nav_msgs.msg import Odometry
import numpy as np
from sensor_msgs.msg import FluidPressure, Imu, MagneticField, NavSatFix, NavSatStatus

from coquad_interfaces.msg import SensorStep
from coquad_model.geodesy import altitude_from_pressure, geodetic_to_ned, ned_to_geodetic
from coquad_model.rotations import (
    quat_enu_flu_to_ned_frd,
    quat_ned_frd_to_enu_flu,
    rotation_from_quat,
)
from coquad_model.sensing import PROFILE_KINDS
from coquad_ros import topics
from coquad_ros.telemetry import fill_odometry_motion


@dataclass(frozen=True)
class SensorMessageConfig:
    """What sensor messages carry besides the samples (each field as the sim's
    ``sensing.*`` parameter of the same dotted name)."""

    gnss_origin_lat_deg: float
    gnss_origin_lon_deg: float
    gnss_origin_alt_m: float
    gnss_horizontal_std_m: float
    gnss_vertical_std_m: float
    baro_sea_level_pressure_pa: float
    baro_noise_std_pa: float
    odometry_position_std_m: float
    odometry_attitude_std_rad: float
    odometry_velocity_std_m_s: float
    odometry_rate_std_rad_s: float

    @classmethod
    def from_sensing(cls, c) -> SensorMessageConfig:
        """From the sim's ``sensing.*`` values (``c[name]`` without the prefix)."""
        return cls(**{f.name: c[f.name.replace("_", ".", 1)]
                      for f in cls.__dataclass_fields__.values()})


def _flu(v) -> tuple[float, float, float]:
    """FRD vector -> FLU."""
    return float(v[0]), -float(v[1]), -float(v[2])


def _enu(v) -> tuple[float, float, float]:
    """NED vector -> ENU."""
    return float(v[1]), float(v[0]), -float(v[2])


def frd(v) -> tuple[float, float, float]:
    """FLU vector message -> FRD."""
    return v.x, -v.y, -v.z


def ned(v) -> tuple[float, float, float]:
    """ENU vector message -> NED."""
    return v.y, v.x, -v.z


def _ned_frd(o) -> np.ndarray:
    """REP-103 orientation message (FLU -> ENU) -> quaternion FRD -> NED."""
    return quat_enu_flu_to_ned_frd(np.array([o.w, o.x, o.y, o.z]))


def stamp_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


# -- sample -> message ------------------------------------------------------------------------
def _fill_mocap(msg: PoseStamped, d: dict, _c) -> None:
    p = msg.pose.position
    p.x, p.y, p.z = _enu(d["position_ned_m"])
    o = msg.pose.orientation
    o.w, o.x, o.y, o.z = (float(v) for v in quat_ned_frd_to_enu_flu(d["quaternion"]))


def _fill_imu(msg: Imu, d: dict, _c) -> None:
    msg.orientation_covariance[0] = -1.0          # no orientation (REP-145)
    w = msg.angular_velocity
    w.x, w.y, w.z = _flu(d["gyro_frd_rad_s"])
    a = msg.linear_acceleration
    a.x, a.y, a.z = _flu(d["accel_frd_m_s2"])


def _fill_gnss_fix(msg: NavSatFix, d: dict, c) -> None:
    msg.latitude, msg.longitude, msg.altitude = ned_to_geodetic(
        d["position_ned_m"], c.gnss_origin_lat_deg, c.gnss_origin_lon_deg, c.gnss_origin_alt_m)
    msg.status.status = NavSatStatus.STATUS_FIX
    msg.status.service = NavSatStatus.SERVICE_GPS
    h, v = c.gnss_horizontal_std_m ** 2, c.gnss_vertical_std_m ** 2
    msg.position_covariance = [h, 0.0, 0.0, 0.0, h, 0.0, 0.0, 0.0, v]
    msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN


def _fill_gnss_velocity(msg: TwistStamped, d: dict, _c) -> None:
    lin = msg.twist.linear
    lin.x, lin.y, lin.z = _enu(d["velocity_ned_m_s"])


def _fill_baro(msg: FluidPressure, d: dict, c) -> None:
    msg.fluid_pressure = float(d["pressure_pa"])
    msg.variance = c.baro_noise_std_pa ** 2


def _fill_mag(msg: MagneticField, d: dict, _c) -> None:
    f = msg.magnetic_field
    f.x, f.y, f.z = _flu(d["field_frd_t"])


def fill_agent_odometry(msg: Odometry, d: dict, c) -> None:
    """An agent's odometry sample ``d`` as the PX4 bridge publishes it (REP-103,
    nav_msgs/Odometry: pose in ``map`` (ENU), twist in the child frame, the agent's FLU body),
    covariances the configured variances."""
    fill_odometry_motion(msg, [float(v) for v in d["position_ned_m"]],
                         [float(v) for v in d["quaternion"]],
                         [float(v) for v in d["velocity_ned_m_s"]],
                         [float(v) for v in d["rate_frd_rad_s"]])
    pose_var = [c.odometry_position_std_m ** 2] * 3 + [c.odometry_attitude_std_rad ** 2] * 3
    twist_var = [c.odometry_velocity_std_m_s ** 2] * 3 + [c.odometry_rate_std_rad_s ** 2] * 3
    msg.pose.covariance = np.diag(pose_var).ravel().tolist()
    msg.twist.covariance = np.diag(twist_var).ravel().tolist()


# -- message -> measurement -------------------------------------------------------------------
def _variance(value: float, std: float) -> float:
    """A message's variance, or ``std^2`` where it is unknown (<= 0 or not finite: REP-103
    and nav_msgs say -1 / 0 for unknown); at least 1e-18 (the schema's smallest std
    squared), so that its inverse-variance weight is finite."""
    return max(value, 1e-18) if math.isfinite(value) and value > 0.0 else std * std


def _parse_mocap(m: PoseStamped, _c) -> dict:
    return {"position_ned_m": ned(m.pose.position), "quaternion": _ned_frd(m.pose.orientation)}


def _parse_imu(m: Imu, _c) -> dict:
    return {"gyro_frd_rad_s": frd(m.angular_velocity),
            "accel_frd_m_s2": frd(m.linear_acceleration)}


def _parse_gnss_fix(m: NavSatFix, c) -> dict:
    return {"position_ned_m": geodetic_to_ned(m.latitude, m.longitude, m.altitude,
                                              c.gnss_origin_lat_deg, c.gnss_origin_lon_deg,
                                              c.gnss_origin_alt_m)}


def _parse_gnss_velocity(m: TwistStamped, _c) -> dict:
    return {"velocity_ned_m_s": ned(m.twist.linear)}


def _parse_baro(m: FluidPressure, c) -> dict:
    return {"altitude_m": altitude_from_pressure(m.fluid_pressure, c.baro_sea_level_pressure_pa)}


def _parse_mag(m: MagneticField, _c) -> dict:
    return {"field_frd_t": frd(m.magnetic_field)}


def odometry_data(m: Odometry, c) -> dict | None:
    """``agent_j/odometry`` (REP-103: pose in ENU, twist in the child frame, the agent's FLU
    body) -> the odometry measurement (NED / FRD, variances per axis); None for a sample that
    is not one (a value not finite, an orientation that is no rotation)."""
    p, o = m.pose.pose.position, m.pose.pose.orientation
    t = m.twist.twist
    values = (p.x, p.y, p.z, o.w, o.x, o.y, o.z, t.linear.x, t.linear.y, t.linear.z,
              t.angular.x, t.angular.y, t.angular.z)
    norm = math.sqrt(o.w * o.w + o.x * o.x + o.y * o.y + o.z * o.z)
    if not all(map(math.isfinite, values)) or not 0.5 < norm < 1.5:
        return None
    q = quat_enu_flu_to_ned_frd(np.array([o.w, o.x, o.y, o.z]) / norm)
    v_frd = np.array(frd(t.linear))
    pc, tc = m.pose.covariance, m.twist.covariance
    return {"position_ned_m": np.array(ned(p)),
            "quaternion": q,
            "velocity_ned_m_s": rotation_from_quat(q) @ v_frd,
            "rate_frd_rad_s": np.array(frd(t.angular)),
            # ENU axes -> NED: x and y swap (variances are per axis, signs do not matter)
            "var_position": np.array([_variance(pc[i], c.odometry_position_std_m)
                                      for i in (7, 0, 14)]),
            "var_attitude": max(_variance(pc[i], c.odometry_attitude_std_rad)
                                for i in (21, 28, 35)),
            # body-frame variances, taken as isotropic (the largest) in the world frame
            "var_velocity": np.full(3, max(_variance(tc[i], c.odometry_velocity_std_m_s)
                                           for i in (0, 7, 14))),
            "var_rate": max(_variance(tc[i], c.odometry_rate_std_rad_s) for i in (21, 28, 35))}


# -- the registry -----------------------------------------------------------------------------
@dataclass(frozen=True)
class Channel:
    """One topic per agent of a sensor kind.

    ``name``: the measurement's name (the kind, or ``gnss_velocity`` for GNSS's second topic);
    ``topic(j)``: the topic of agent j (1-based); ``world``: the header frame is the world's
    ``map`` (else the agent's ``agent_j``); ``fill(msg, data, config)``: a sample's data into
    the message; ``parse(msg, config)``: the message's measurement data (None: not a sample)."""

    name: str
    topic: Callable[[int], str]
    msg_type: type
    world: bool
    fill: Callable
    parse: Callable

    @property
    def type_name(self) -> str:
        return f"{self.msg_type.__module__.split('.')[0]}/msg/{self.msg_type.__name__}"


#: the channels of each sensor kind (coquad_sim.sensors.KINDS)
KINDS: dict[str, tuple[Channel, ...]] = {
    "mocap": (Channel("mocap", topics.agent_mocap, PoseStamped, True, _fill_mocap,
                      _parse_mocap),),
    "imu": (Channel("imu", topics.agent_imu, Imu, False, _fill_imu, _parse_imu),),
    "gnss": (Channel("gnss", topics.agent_gnss_fix, NavSatFix, True, _fill_gnss_fix,
                     _parse_gnss_fix),
             Channel("gnss_velocity", topics.agent_gnss_velocity, TwistStamped, True,
                     _fill_gnss_velocity, _parse_gnss_velocity)),
    "baro": (Channel("baro", topics.agent_baro, FluidPressure, False, _fill_baro,
                     _parse_baro),),
    "mag": (Channel("mag", topics.agent_mag, MagneticField, False, _fill_mag, _parse_mag),),
    "odometry": (Channel("odometry", topics.agent_odometry, Odometry, True,
                         fill_agent_odometry, odometry_data),),
}


@dataclass(frozen=True)
class SensorTopic:
    """One agent's topic of one channel."""

    name: str           # topic name (relative)
    channel: Channel
    agent: int          # 0-based


def sensor_topics(profile: str, n_agents: int) -> list[SensorTopic]:
    """Every sensor topic of ``profile`` in publication order: kind, channel, agent."""
    return [SensorTopic(ch.topic(j), ch, j - 1) for kind in PROFILE_KINDS[profile]
            for ch in KINDS[kind] for j in range(1, n_agents + 1)]


def sample_messages(samples, config) -> list[tuple[str, object]]:
    """``(topic, message)`` of each sample (``coquad_sim.sensors.Sample``), in order: a kind
    with several channels gives one message on each."""
    out = []
    for s in samples:
        sec, nsec = divmod(s.stamp_ns, 1_000_000_000)
        j = s.agent + 1
        for ch in KINDS[s.kind]:
            msg = ch.msg_type()
            msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nsec
            msg.header.frame_id = topics.WORLD_FRAME_ENU if ch.world else topics.agent_frame(j)
            if s.kind == "odometry":
                msg.child_frame_id = topics.agent_flu_frame(j)
            ch.fill(msg, s.data, config)
            out.append((ch.topic(j), msg))
    return out


def new_manifest(topic_names: list[str]) -> SensorStep:
    """The manifest ``coquad/sensor_step`` of a sim publishing ``topic_names`` (in order)."""
    m = SensorStep(topics=list(topic_names))
    m.header.frame_id = topics.WORLD_FRAME_NED
    return m


def fill_manifest(m: SensorStep, step: int, stamp_ns_: int, messages) -> SensorStep:
    """Step ``step``'s manifest: how many of ``messages`` (``(topic, message)``, as
    ``sample_messages`` gives them) went to each of its topics."""
    counts = dict.fromkeys(m.topics, 0)
    for name, _msg in messages:
        counts[name] += 1
    m.header.stamp.sec, m.header.stamp.nanosec = divmod(stamp_ns_, 1_000_000_000)
    m.step = step
    m.counts = list(counts.values())
    return m
