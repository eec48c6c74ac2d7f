"""The ``px4_bridge`` parameters (one schema: defaults, bounds, choices) and what is built
from them (pure, no rclpy). The node declares them with their descriptors
(``coquad_ros.parameters.declare_specs``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from coquad_model.schema import ParameterSpec, check_value
from coquad_model.vehicle import QuadrotorSpec
from coquad_px4.normalisation import AXIS_UP_FRD, RotorGeometry, geometry_from_quadrotor
from coquad_px4.offboard import STALE_ACTIONS, SequencerConfig
from coquad_px4.releases import DEFAULT_LINE, LINES, Release, release

ODOMETRY_STAMPS = ("px4", "receipt")

#: the bridge's own parameters (all read-only: the bridge is configured at start)
BRIDGE_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("agent_index", 1, "[-] j of agent_j/cmd this bridge serves (1-based)",
                  1, None),
    ParameterSpec("graph_namespace", "", "namespace of the coquad graph ('' = root): the "
                  "bridge runs in its vehicle's namespace (px4_n) and reaches agent_j/cmd, "
                  "agent_j/odometry and diagnostics under this one"),
    ParameterSpec("target_system", 0, "[-] PX4's MAV_SYS_ID; 0: agent_index + 1 (PX4's "
                  "multi-vehicle convention: instance n, namespace px4_n, MAV_SYS_ID n + 1)",
                  0, 255),
    ParameterSpec("source_system", 255, "[-] VehicleCommand.source_system of the bridge",
                  0, 255),
    ParameterSpec("source_component", 190, "[-] VehicleCommand.source_component", 0, 255),
    ParameterSpec("arm", False, "engage (offboard, then arm) by itself once the heartbeat "
                  "flows; false: only on the ~/engage service. Never arms otherwise"),
    ParameterSpec("heartbeat_rate_hz", 20.0, "[Hz] OffboardControlMode rate (wall clock); "
                  "the latest setpoints are re-sent with it; PX4 needs > 2 Hz, we keep >= 10",
                  10.0, None),
    ParameterSpec("cmd_timeout_s", 0.1, "[s] agent_j/cmd older than this (node clock) is "
                  "stale: the heartbeat stops, and while flying stale_action is taken"),
    ParameterSpec("cmd_timeout_wall_s", 3.0, "[s] the same on the wall clock: the backstop "
                  "when the node clock is /clock and /clock stops (on a real vehicle, "
                  "use_sim_time false, both clocks are the wall clock)"),
    ParameterSpec("stale_action", "land", "on a stale command stream while armed: land "
                  "(send NAV_LAND) or stop_heartbeat (leave it to COM_OBL_RC_ACT)",
                  choices=STALE_ACTIONS),
    ParameterSpec("stream_before_offboard_s", 1.0, "[s] heartbeat before DO_SET_MODE"),
    ParameterSpec("ack_timeout_s", 1.0, "[s] wait for a VehicleCommandAck (wall clock)"),
    ParameterSpec("status_timeout_s", 2.0, "[s] wait for VehicleStatus to confirm an "
                  "accepted command (wall clock)"),
    ParameterSpec("command_retries", 2, "[-] resends after an ack timeout or a temporary "
                  "rejection"),
    ParameterSpec("px4_release", DEFAULT_LINE, "PX4's release line on the vehicle: picks each "
                  "PX4 topic's name and message version (releases.py; v1.16 and later: "
                  "fmu/out/vehicle_status_v1). The newest by default; a wrong line never arms "
                  "(no VehicleStatus confirms a command) and the diagnostics name the line PX4 "
                  "publishes", choices=LINES),
    ParameterSpec("odometry_stamp", "px4", "agent_j/odometry stamp: px4 (timestamp_sample, "
                  "needs UXRCE_DDS_SYNCT = 1 so that PX4's clock is the host's) or receipt "
                  "(node clock on arrival)", choices=ODOMETRY_STAMPS),
    ParameterSpec("ca_rotor_px_m", [0.0], "[m] CA_ROTORn_PX as set in PX4, n = 0..; [0.0] "
                  "(one value): derive all CA_ROTORn_* from vehicle.quad"),
    ParameterSpec("ca_rotor_py_m", [0.0], "[m] CA_ROTORn_PY as set in PX4"),
    ParameterSpec("ca_rotor_pz_m", [0.0], "[m] CA_ROTORn_PZ as set in PX4"),
    ParameterSpec("ca_rotor_ct_n", [0.0], "[N] CA_ROTORn_CT as set in PX4 (thrust at u = 1)"),
    ParameterSpec("ca_rotor_km_m", [0.0], "[m] CA_ROTORn_KM as set in PX4 (> 0: CCW)"),
    ParameterSpec("geometry_tolerance", 0.01, "[-] relative mismatch allowed between the "
                  "configured CA_ROTORn_* and vehicle.quad before the bridge refuses to run"),
    ParameterSpec("diagnostics_period_s", 1.0, "[s] diagnostics period (wall clock)"),
    ParameterSpec("status_period_s", 0.5, "[s] agent_j/status heartbeat (wall clock): the "
                  "report this often, and at once when it changes", 0.01, 3600.0),
)

ROTOR_KEYS = ("ca_rotor_px_m", "ca_rotor_py_m", "ca_rotor_pz_m", "ca_rotor_ct_n",
              "ca_rotor_km_m")


@dataclass(frozen=True)
class BridgeConfig:
    agent_index: int
    graph_namespace: str
    sequencer: SequencerConfig
    source_system: int
    source_component: int
    arm: bool
    heartbeat_rate_hz: float
    px4_release: str
    odometry_stamp: str
    geometry: RotorGeometry
    geometry_from_vehicle: bool
    diagnostics_period_s: float
    status_period_s: float = 0.5

    def graph_topic(self, name: str) -> str:
        """Absolute name of a coquad graph topic (the node itself is in px4_n)."""
        ns = self.graph_namespace.strip("/")
        return f"/{ns}/{name}" if ns else f"/{name}"

    @property
    def release(self) -> Release:
        """The PX4 release line's topics and messages (``releases.RELEASES``)."""
        return release(self.px4_release)

    def describe(self, scale, namespace: str) -> str:
        """The bridge's start-up line: its PX4, geometry, setpoint ``scale`` (``Px4Allocation
        .scale``) and whether it arms."""
        return (f"agent_{self.agent_index} -> PX4 {self.px4_release} system "
                f"{self.sequencer.target_system} in {namespace}; CA_ROTORn_* "
                f"{'from vehicle.quad' if self.geometry_from_vehicle else 'configured, checked'}"
                f"; scale roll/pitch {scale[0]:.5g} 1/(N m), yaw {scale[2]:.5g} 1/(N m), thrust "
                f"{scale[5]:.5g} 1/N; "
                f"{'arming once the heartbeat flows' if self.arm else 'not arming (~/engage)'}")


def configured_geometry(values: dict[str, Any], quad: QuadrotorSpec,
                        tolerance: float) -> tuple[RotorGeometry, bool]:
    """The CA_ROTORn_* of the parameters, checked against ``quad``; or derived from it."""
    derived = geometry_from_quadrotor(quad)
    lists = [list(values[k]) for k in ROTOR_KEYS]
    if all(len(v) == 1 and v[0] == 0.0 for v in lists):
        return derived, True
    n = len(lists[0])
    if any(len(v) != n for v in lists):
        raise ValueError("ca_rotor_*: all five lists need one value per rotor, "
                         f"got lengths {[len(v) for v in lists]}")
    geom = RotorGeometry(positions_frd_m=np.column_stack(lists[0:3]),
                         axes_frd=np.tile(AXIS_UP_FRD, (n, 1)),
                         thrust_coef_n=np.asarray(lists[3], float),
                         moment_ratio_m=np.asarray(lists[4], float))
    if n != derived.n_rotors:
        raise ValueError(f"ca_rotor_*: {n} rotors configured, vehicle.quad has 4")
    scale = max(quad.arm_length_m, 1e-9)
    checks = (("ca_rotor_p*_m", geom.positions_frd_m, derived.positions_frd_m, scale),
              ("ca_rotor_ct_n", geom.thrust_coef_n, derived.thrust_coef_n,
               float(derived.thrust_coef_n[0])),
              ("ca_rotor_km_m", geom.moment_ratio_m, derived.moment_ratio_m,
               float(abs(derived.moment_ratio_m[0]))))
    for name, got, want, ref in checks:
        err = float(np.max(np.abs(np.asarray(got) - want))) / ref
        if err > tolerance:
            raise ValueError(
                f"{name}: {np.round(got, 6).tolist()} differ from vehicle.quad's "
                f"{np.round(want, 6).tolist()} by {err:.1%} (> geometry_tolerance "
                f"{tolerance:.1%}): PX4 would not produce the commanded newtons")
    return geom, False


def bridge_config(values: dict[str, Any], quad: QuadrotorSpec) -> BridgeConfig:
    """Validated configuration (each value against its spec, then the geometry);
    ``ValueError`` naming the parameter otherwise."""
    for spec in BRIDGE_PARAMETERS:
        check_value(spec, values[spec.name])
    j = int(values["agent_index"])
    target = int(values["target_system"]) or j + 1
    rate = float(values["heartbeat_rate_hz"])
    geom, derived = configured_geometry(values, quad, float(values["geometry_tolerance"]))
    seq = SequencerConfig(
        target_system=target, cmd_timeout_s=float(values["cmd_timeout_s"]),
        cmd_timeout_wall_s=float(values["cmd_timeout_wall_s"]),
        stream_before_offboard_s=float(values["stream_before_offboard_s"]),
        ack_timeout_s=float(values["ack_timeout_s"]),
        status_timeout_s=float(values["status_timeout_s"]),
        retries=int(values["command_retries"]), stale_action=values["stale_action"])
    return BridgeConfig(
        agent_index=j, graph_namespace=str(values["graph_namespace"]), sequencer=seq,
        source_system=int(values["source_system"]),
        source_component=int(values["source_component"]), arm=bool(values["arm"]),
        heartbeat_rate_hz=rate, px4_release=str(values["px4_release"]),
        odometry_stamp=values["odometry_stamp"], geometry=geom, geometry_from_vehicle=derived,
        diagnostics_period_s=float(values["diagnostics_period_s"]),
        status_period_s=float(values["status_period_s"]))


def default_values() -> dict[str, Any]:
    return {s.name: s.default for s in BRIDGE_PARAMETERS}
