"""The ``guidance`` node: coquad/state -> coquad/reference + coquad/position_reference.

Thin ROS layer over ``coquad_guidance.guidance.Guidance`` (docs/interfaces.md), its goals and
counters kept by ``GuidanceDesk`` (desk.py): on each
``coquad/state`` (step k) it runs one guidance step and publishes the ``AttitudeReference``
the controller tracks and the ``PositionReference`` for logs and plots, both with step k and
the state's stamp. New goals while flying: service ``coquad/set_goal`` (NED) and topic
``coquad/goal`` (``PointStamped`` in ENU ``map``, transient-local); refusals carry and log the
reason. Status (mission, phase, goal) on ``/diagnostics`` about once per
``diagnostics_period_s`` of state time.
"""

from __future__ import annotations

import time

from geometry_msgs.msg import PointStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from visualization_msgs.msg import MarkerArray

from coquad_guidance.checks import GuidanceConfigError
from coquad_guidance.desk import GuidanceDesk
from coquad_guidance.guidance import Guidance
from coquad_guidance.params import GUIDANCE_PARAMETERS, config_from_parameters
from coquad_interfaces.msg import AttitudeReference, PositionReference, SystemState
from coquad_interfaces.srv import SetGoal
from coquad_model import layout as ly
from coquad_model.rotations import enu_to_ned
from coquad_ros import qos, telemetry, topics
from coquad_ros.conversions import position_reference_writer, read_state, reference_writer
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.marker_wire import ReferenceMarkerWriter
from coquad_ros.node_main import node_main
from coquad_ros.parameters import declare_specs, dynamic_changes
from coquad_ros.step_clock import StepClock
from coquad_ros.wire import header_step
from coquad_ros.writer_gate import WriterGate, with_values

#: [s] at most one goal log line per this (the counters in /diagnostics count all)
_LOG_THROTTLE_S = 1.0


class GuidanceNode(Node):
    """The guidance node. ``**kwargs`` go to ``rclpy.node.Node`` (context, overrides...)."""

    def __init__(self, **kwargs) -> None:
        super().__init__("guidance", **kwargs)
        values = declare_specs(self, GUIDANCE_PARAMETERS)
        self._values = values
        self.guidance = Guidance(config_from_parameters(values))   # raises naming the param
        #: goals, counters and the status (coquad_guidance.desk)
        self.desk = GuidanceDesk(self.guidance, values["mission"], max(1, round(
            values["diagnostics_period_s"] * values["control_rate_hz"])))
        # the messages as bytes (coquad_ros.wire): no rclpy message objects a step
        self._ref, self._pos = reference_writer(), position_reference_writer()
        self._ref_pub = self.create_publisher(AttitudeReference, topics.REFERENCE, qos.CONTROL)
        self._pos_pub = self.create_publisher(PositionReference, topics.POSITION_REFERENCE,
                                              qos.TELEMETRY)
        #: the reference path for the 3D views (decimated: telemetry), as bytes
        self._path = ReferenceMarkerWriter()
        self._path_pub = self.create_publisher(MarkerArray, topics.REFERENCE_MARKERS,
                                               qos.TELEMETRY)
        self._diagnostics = DiagnosticsPublisher(self)
        self.writers = WriterGate(self)     # only the contract's writers are heard
        self.create_subscription(SystemState, topics.STATE,
                                 self.writers.wrap(topics.STATE, self._on_state, header_step),
                                 qos.CONTROL, raw=True)
        self._step_clock = StepClock(self)
        self.create_subscription(PointStamped, topics.GOAL, self._on_goal_topic, qos.GOAL)
        self.create_service(SetGoal, topics.SET_GOAL, self._on_set_goal,
                            qos_profile=qos.SERVICE)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._diagnostics.publish(with_values(self.desk.status(), self.writers))
        self.get_logger().info(
            f"guidance: mission {values['mission']}, dt {self.guidance.dt_s * 1e3:.2f} ms, "
            f"h_ref {values['h_ref.form']}, waiting for {topics.STATE}")

    # -- hot path -------------------------------------------------------------------------
    def _on_state(self, data: bytes) -> None:
        t0 = time.perf_counter_ns()
        state = read_state(data)
        sec, nsec, k = state.sec, state.nanosec, state.step
        self._step_clock.tick_ns(state.stamp_ns)
        t_s = sec + 1e-9 * nsec
        att, pos = self.guidance.update(state.values, t_s)
        self._ref_pub.publish(self._ref.pack(sec, nsec, k, *att.tolist()))
        self._pos_pub.publish(self._pos.pack(sec, nsec, k, *pos.tolist()))
        if k % telemetry.REFERENCE_MARKER_EVERY_STEPS == 0:
            self._path_pub.publish(self._path.pack(pos[ly.POSREF_POSITION],
                                                   pos[ly.POSREF_SETPOINT], sec, nsec))
        if self.desk.state(k, t_s, time.perf_counter_ns() - t0):
            self._diagnostics.publish(with_values(self.desk.status(), self.writers))

    # -- goals ----------------------------------------------------------------------------
    def _goal(self, x: float, y: float, z: float, yaw: float, source: str) -> tuple[bool, str]:
        d = self.desk
        refused = d.goals_refused
        ok, reason = d.goal(x, y, z, yaw)
        if ok:
            self.get_logger().info(f"goal from {source} accepted: NED ({x:.2f}, {y:.2f}, "
                                   f"{z:.2f}) m, yaw {yaw:.3f} rad (phase {self.guidance.phase}"
                                   f"; {d.goals_accepted} accepted)",
                                   throttle_duration_sec=_LOG_THROTTLE_S)
        elif d.goals_refused > refused:
            self.get_logger().warning(f"goal from {source} refused: {reason} "
                                      f"({d.goals_refused} refused)",
                                      throttle_duration_sec=_LOG_THROTTLE_S)
        return ok, reason

    def _on_set_goal(self, request: SetGoal.Request, response: SetGoal.Response
                     ) -> SetGoal.Response:
        x, y, z = (float(v) for v in request.position_ned_m)
        response.accepted, response.reason = self._goal(x, y, z, float(request.yaw_rad),
                                                        topics.SET_GOAL)
        return response

    def _on_goal_topic(self, msg: PointStamped) -> None:
        if msg.header.frame_id != topics.WORLD_FRAME_ENU:
            self.desk.refuse(f"goal frame_id {msg.header.frame_id!r} is not "
                             f"{topics.WORLD_FRAME_ENU!r} (ENU)")
            self.get_logger().warning(f"goal from {topics.GOAL} refused: "
                                      f"{self.desk.last_refusal}")
            return
        x, y, z = enu_to_ned((msg.point.x, msg.point.y, msg.point.z))
        # a point has no heading: keep the current one
        self._goal(float(x), float(y), float(z), self.guidance.mission.cmd.psi_sp_rad,
                   topics.GOAL)

    # -- parameters -----------------------------------------------------------------------
    def _on_set_parameters(self, params) -> SetParametersResult:
        values = {**self._values, **dynamic_changes(GUIDANCE_PARAMETERS, params)}
        try:
            config = config_from_parameters(values)
            self.guidance.reconfigure(config)
        except GuidanceConfigError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self._values = values
        self.desk.mission = values["mission"]
        return SetParametersResult(successful=True)


main = node_main(GuidanceNode)

if __name__ == "__main__":
    raise SystemExit(main())
