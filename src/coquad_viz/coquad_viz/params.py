"""The viz node's ROS parameters as a pure schema (``coquad_model.schema.ParameterSpec``).

The vehicle parameters say how many agents the graph has (its ``agent_j`` topics), the
control rate how far apart a per-step topic's stamps are; the
launcher sets ``sensing`` from ``--sensing`` and ``port`` from ``--foxglove [PORT]``.
"""

from __future__ import annotations

from coquad_model.params import CONTROL_RATE, VEHICLE_PARAMETERS
from coquad_model.schema import ParameterSpec
from coquad_model.sensing import SENSING_PROFILES

#: the Foxglove WebSocket port clients open by default (Foxglove's and foxglove_bridge's)
DEFAULT_PORT = 8765

VIZ_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("host", "127.0.0.1",
                  "address the WebSocket server binds (0.0.0.0: every interface; the view "
                  "then serves anyone who can reach the host)"),
    ParameterSpec("port", DEFAULT_PORT, "TCP port of the WebSocket server (0: any free port, "
                  "logged)", 0, 65535),
    ParameterSpec("backlog_messages", 1024,
                  "[messages] per client: the server's queue of outgoing messages; when it is "
                  "full the oldest is dropped for that client (a stalled client)", 1, 1_000_000),
    ParameterSpec("status_period_s", 1.0,
                  "[s] wall period of the view's status (drop counts) on /diagnostics",
                  0.05, 3600.0),
    ParameterSpec("sensing", "ideal", "the graph's sensing profile (its topics; the "
                  "launcher sets it from --sensing)", choices=SENSING_PROFILES),
)
#: with the control rate (a per-step topic's stamps are a period apart: a gap is a loss)
VIZ_NODE_PARAMETERS: tuple[ParameterSpec, ...] = (CONTROL_RATE, *VIZ_PARAMETERS,
                                                  *VEHICLE_PARAMETERS)
