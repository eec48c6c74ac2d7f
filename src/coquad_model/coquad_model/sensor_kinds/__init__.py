"""The sensor kinds: one module each says everything about a kind but the sim's model of it
and the estimator's fusion (its channels: topic, message type, frame, fill and parse; the
figures the sim and the estimator share; the sim's ``sensing.<kind>.*`` parameters). Pure.

Everything else is derived from ``KINDS``: the topic names (``coquad_ros.topics``), the
messages (``coquad_ros.sensor_messages``), the shared figures
(``coquad_model.sensor_figures``), the sim's schema (``coquad_sim.sensor_params``) and its
generators' order (``coquad_sim.sensors.KINDS``). Which profile samples which kinds is
``coquad_model.sensing.PROFILE_KINDS``.
"""

from __future__ import annotations

from coquad_model.sensor_kinds import baro, gnss, imu, mag, mocap, odometry
from coquad_model.sensor_kinds.kind import Channel, SensorKind

__all__ = ["CHANNELS", "KINDS", "Channel", "SensorKind"]

#: every kind, registered once, in the order of the sim's schema and of its noise generators
#: (a new kind goes at the end, its generators after the IMU biases': ``coquad_sim.sensors``)
KINDS: dict[str, SensorKind] = {k.name: k for k in (
    mocap.KIND,
    imu.KIND,
    gnss.KIND,
    baro.KIND,
    mag.KIND,
    odometry.KIND,
)}

#: every channel of every kind, by its reading's name
CHANNELS: dict[str, Channel] = {ch.name: ch for k in KINDS.values() for ch in k.channels}
