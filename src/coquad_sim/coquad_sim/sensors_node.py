"""The sim node's sensor publishers (mixin of ``SimNode``): ``coquad_sim.sensors`` -> messages.

With ``sensing.profile`` not ``ideal``, at every step k the sim publishes, in this order: the
sensor samples released at ``t_k`` (each stamped with the time it was taken), every agent's
IMU of ``t_k``, then the manifest ``coquad/sensor_step`` (which topics got how many messages
at step k); the true state goes to ``coquad/ground_truth`` instead of ``coquad/state`` (the
estimator publishes that). Standard messages in REP-103 frames: positions ENU in ``map``,
orientations FLU -> ENU, body vectors FLU in the agent's frame ``agent_j``.
"""

from __future__ import annotations

from geometry_msgs.msg import PoseStamped, TwistStamped
from nav_msgs.msg import Odometry
import numpy as np
from sensor_msgs.msg import FluidPressure, Imu, MagneticField, NavSatFix, NavSatStatus

from coquad_interfaces.msg import SensorStep
from coquad_model.rotations import quat_ned_frd_to_enu_flu
from coquad_ros import qos, topics
from coquad_sim import telemetry
from coquad_sim.sensors import SensorSuite, ned_to_geodetic, sensor_config, truth_of

#: message type and topic of each sensor kind (GNSS: two topics, fix and velocity)
_TOPICS = {"mocap": (topics.agent_mocap,), "imu": (topics.agent_imu,),
           "gnss": (topics.agent_gnss_fix, topics.agent_gnss_velocity),
           "baro": (topics.agent_baro,), "mag": (topics.agent_mag,),
           "odometry": (topics.agent_odometry,)}
_TYPES = {topics.agent_mocap: PoseStamped, topics.agent_imu: Imu,
          topics.agent_gnss_fix: NavSatFix, topics.agent_gnss_velocity: TwistStamped,
          topics.agent_baro: FluidPressure, topics.agent_mag: MagneticField,
          topics.agent_odometry: Odometry}


def _flu(v) -> tuple[float, float, float]:
    """FRD vector -> FLU."""
    return float(v[0]), -float(v[1]), -float(v[2])


def _enu(v) -> tuple[float, float, float]:
    """NED vector -> ENU."""
    return float(v[1]), float(v[0]), -float(v[2])


class SimSensors:
    """Sensor set-up and publication, methods of ``SimNode``."""

    def _setup_sensors(self, values: dict) -> None:
        self.sensing = sensor_config(values)
        self.suite = None
        if not self.sensing.enabled:
            return
        self.suite = SensorSuite(self.model, self.sensing, self.plant_config.control_rate_hz)
        self._sensor_pubs: dict[str, object] = {}
        self._sensor_topics: list[str] = []
        for kind in self.suite.kinds:
            for make in _TOPICS[kind]:
                for j in range(1, self.n_agents + 1):
                    name = make(j)
                    self._sensor_pubs[name] = self.create_publisher(_TYPES[make], name,
                                                                    qos.CONTROL)
                    self._sensor_topics.append(name)
        self._manifest_pub = self.create_publisher(SensorStep, topics.SENSOR_STEP, qos.CONTROL)
        self._manifest = SensorStep()
        self._manifest.header.frame_id = topics.WORLD_FRAME_NED
        self._manifest.topics = list(self._sensor_topics)

    def _publish_sensors(self, k: int, t_ns: int, sec: int, nsec: int) -> None:
        counts = dict.fromkeys(self._sensor_topics, 0)
        c = self.sensing
        for s in self.suite.step(truth_of(self.plant, t_ns)):
            ssec, snsec = divmod(s.stamp_ns, 1_000_000_000)
            j = s.agent + 1
            for make in _TOPICS[s.kind]:
                name = make(j)
                msg = _TYPES[make]()
                msg.header.stamp.sec, msg.header.stamp.nanosec = ssec, snsec
                msg.header.frame_id = (topics.WORLD_FRAME_ENU
                                       if s.kind in ("mocap", "gnss", "odometry")
                                       else topics.agent_frame(j))
                if s.kind == "odometry":
                    msg.child_frame_id = topics.agent_flu_frame(j)
                self._fill(msg, make, s, c)
                self._sensor_pubs[name].publish(msg)
                counts[name] += 1
        m = self._manifest
        m.header.stamp.sec, m.header.stamp.nanosec = sec, nsec
        m.step = k
        m.counts = [counts[n] for n in self._sensor_topics]
        self._manifest_pub.publish(m)

    @staticmethod
    def _fill(msg, make, s, c) -> None:
        d = s.data
        if make is topics.agent_mocap:
            p = msg.pose.position
            p.x, p.y, p.z = _enu(d["position_ned_m"])
            o = msg.pose.orientation
            o.w, o.x, o.y, o.z = (float(v) for v in quat_ned_frd_to_enu_flu(d["quaternion"]))
        elif make is topics.agent_imu:
            msg.orientation_covariance[0] = -1.0          # no orientation (REP-145)
            w = msg.angular_velocity
            w.x, w.y, w.z = _flu(d["gyro_frd_rad_s"])
            a = msg.linear_acceleration
            a.x, a.y, a.z = _flu(d["accel_frd_m_s2"])
        elif make is topics.agent_gnss_fix:
            lat, lon, alt = ned_to_geodetic(d["position_ned_m"], c["gnss.origin_lat_deg"],
                                            c["gnss.origin_lon_deg"], c["gnss.origin_alt_m"])
            msg.latitude, msg.longitude, msg.altitude = lat, lon, alt
            msg.status.status = NavSatStatus.STATUS_FIX
            msg.status.service = NavSatStatus.SERVICE_GPS
            h, v = c["gnss.horizontal_std_m"] ** 2, c["gnss.vertical_std_m"] ** 2
            msg.position_covariance = [h, 0.0, 0.0, 0.0, h, 0.0, 0.0, 0.0, v]
            msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
        elif make is topics.agent_gnss_velocity:
            lin = msg.twist.linear
            lin.x, lin.y, lin.z = _enu(d["velocity_ned_m_s"])
        elif make is topics.agent_baro:
            msg.fluid_pressure = float(d["pressure_pa"])
            msg.variance = c["baro.noise_std_pa"] ** 2
        elif make is topics.agent_mag:
            f = msg.magnetic_field
            f.x, f.y, f.z = _flu(d["field_frd_t"])
        elif make is topics.agent_odometry:
            fill_agent_odometry(msg, d, c)


def fill_agent_odometry(msg: Odometry, d: dict, c) -> None:
    """An agent's odometry sample ``d`` as the PX4 bridge publishes it (REP-103,
    nav_msgs/Odometry: pose in ``map`` (ENU), twist in the child frame, the agent's FLU body),
    covariances the sensing model's variances (``c``, the sim's ``sensing.odometry.*``)."""
    telemetry.fill_odometry_motion(msg, [float(v) for v in d["position_ned_m"]],
                                   [float(v) for v in d["quaternion"]],
                                   [float(v) for v in d["velocity_ned_m_s"]],
                                   [float(v) for v in d["rate_frd_rad_s"]])
    pose_var = [c["odometry.position_std_m"] ** 2] * 3 + [c["odometry.attitude_std_rad"] ** 2] * 3
    twist_var = [c["odometry.velocity_std_m_s"] ** 2] * 3 + [c["odometry.rate_std_rad_s"] ** 2] * 3
    msg.pose.covariance = np.diag(pose_var).ravel().tolist()
    msg.twist.covariance = np.diag(twist_var).ravel().tolist()
