"""What a sensor kind is (``SensorKind``, ``Channel``) and the helpers its module is written
with. Pure: a channel names its message type, and its ``fill``/``parse`` only set and read
the attributes of the message instance they are given (constants through the instance's
type), so no message package is imported here.

Frames (REP-103 outside, coquad inside): message positions ENU in ``map``, orientations
FLU -> ENU, body vectors FLU in the agent's frame; samples and readings NED and FRD.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
import math
from typing import Any

import numpy as np

from coquad_model.rotations import quat_enu_flu_to_ned_frd
from coquad_model.schema import ParameterSpec


@dataclass(frozen=True)
class Channel:
    """One topic per agent of a sensor kind.

    ``name``: the reading's name (the kind, or e.g. ``gnss_velocity`` for a kind's second
    topic); ``path``: agent j's topic is ``agent_j/<path>`` (``coquad_ros.topics.agent_topic``:
    the graph's names are formed there); ``type_name``: the message type
    (``pkg/msg/Type``); ``world``: the header frame is the world's ``map`` (else the agent's
    ``agent_j``); ``body_child``: the message's ``child_frame_id`` is the agent's REP-103 body
    frame (FLU; nav_msgs/Odometry); ``fill(msg, data, config)``: a sample's data into the
    message; ``parse(msg, config)``: the message's reading data (None: not a sample).
    ``config`` has an attribute ``<kind>_<name>`` for each of the kind's ``message_fields``."""

    name: str
    path: str
    type_name: str
    world: bool
    fill: Callable[[Any, dict, Any], None]
    parse: Callable[[Any, Any], dict | None]
    body_child: bool = False


@dataclass(frozen=True)
class SensorKind:
    """One sensor kind: its channels (in publication order), the figures the sim's model and
    the estimator's share (``<kind>.<name>``: ``coquad_model.sensor_figures``), the sim's
    ``sensing.<kind>.*`` parameters in schema order (the shared figures among them, the same
    specs), and ``message_fields``: which of those the channels' fill and parse read from
    their config (``coquad_ros.sensor_messages.SensorMessageConfig``)."""

    name: str
    channels: tuple[Channel, ...]
    figures: tuple[ParameterSpec, ...]
    parameters: tuple[ParameterSpec, ...]
    message_fields: tuple[str, ...] = ()


def noise(name: str, default: float, description: str) -> ParameterSpec:
    """A shared noise figure ``<kind>.<name>``: at least 0 in the sim (0: the noise off; the
    estimator raises its own lower bound, a filter needs a non-zero variance)."""
    return ParameterSpec(name, default, description, 0.0, None)


def timing(kind: str, what: str, rate_hz: float, rate_range_hz: tuple[float, float],
           latency_s: float) -> tuple[ParameterSpec, ParameterSpec]:
    """The sim's ``<kind>.rate_hz`` (bounded by ``rate_range_hz``) and ``<kind>.latency_s``
    (0 .. 1 s) of the sensor ``what``."""
    return (ParameterSpec(f"{kind}.rate_hz", rate_hz, f"[Hz] {what} rate", *rate_range_hz),
            ParameterSpec(f"{kind}.latency_s", latency_s, f"[s] {what} latency", 0.0, 1.0))


def outage(kind: str, what: str) -> tuple[ParameterSpec, ...]:
    """The outage of one agent's (or every agent's) ``kind`` source, for the tests."""
    return (
        ParameterSpec(f"{kind}.outage_agent", 0,
                      f"[-] agent whose {what} is lost during the outage (1-based; 0: none; "
                      "-1: every agent)", -1, 1000),
        ParameterSpec(f"{kind}.outage_start_s", 0.0, "[s] start of the outage", 0.0, None),
        ParameterSpec(f"{kind}.outage_duration_s", 0.0, "[s] duration of the outage",
                      0.0, None))


# -- frames of the message fields ---------------------------------------------------------
def flu(v) -> tuple[float, float, float]:
    """FRD vector -> FLU."""
    return float(v[0]), -float(v[1]), -float(v[2])


def enu(v) -> tuple[float, float, float]:
    """NED vector -> ENU."""
    return float(v[1]), float(v[0]), -float(v[2])


def frd(v) -> tuple[float, float, float]:
    """FLU vector message -> FRD."""
    return v.x, -v.y, -v.z


def ned(v) -> tuple[float, float, float]:
    """ENU vector message -> NED."""
    return v.y, v.x, -v.z


def ned_frd(o) -> np.ndarray:
    """REP-103 orientation message (FLU -> ENU) -> quaternion FRD -> NED."""
    return quat_enu_flu_to_ned_frd(np.array([o.w, o.x, o.y, o.z]))


def variance(value: float, std: float) -> float:
    """A message's variance, or ``std^2`` where it is unknown (<= 0 or not finite: REP-103
    and nav_msgs say -1 / 0 for unknown); at least 1e-18 (the schema's smallest std
    squared), so that its inverse-variance weight is finite."""
    return max(value, 1e-18) if math.isfinite(value) and value > 0.0 else std * std
