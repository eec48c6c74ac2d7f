"""The ``guidance`` node: coquad/state -> coquad/reference + coquad/position_reference.

Thin ROS layer over ``coquad_guidance.guidance.Guidance`` (docs/interfaces.md): on each
``coquad/state`` (step k) it runs one guidance step and publishes the ``AttitudeReference``
the controller tracks and the ``PositionReference`` for logs and plots, both with step k and
the state's stamp. New goals while flying: service ``coquad/set_goal`` (NED) and topic
``coquad/goal`` (``PointStamped`` in ENU ``map``, transient-local); refusals carry and log the
reason. Status (mission, phase, goal) on ``/diagnostics`` about once per
``diagnostics_period_s`` of state time.
"""

from __future__ import annotations

import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node

from coquad_guidance.checks import GuidanceConfigError
from coquad_guidance.guidance import Guidance
from coquad_guidance.params import GUIDANCE_PARAMETERS, config_from_parameters
from coquad_interfaces.msg import AttitudeReference, PositionReference, SystemState
from coquad_interfaces.srv import SetGoal
from coquad_model.rotations import enu_to_ned
from coquad_ros import diagnostics as diag
from coquad_ros import qos, topics
from coquad_ros.conversions import fill_position_reference, fill_reference, state_to_list
from coquad_ros.node_main import run_node
from coquad_ros.parameters import declare_specs, dynamic_changes
from coquad_ros.step_clock import StepClock
from coquad_ros.writer_gate import WriterGate, msg_step

#: [s] at most one goal log line per this (the counters in /diagnostics count all)
_LOG_THROTTLE_S = 1.0
#: [s] of state time: a goal sooner than this after the last accepted one is refused (rate
#: limited; the caller may send it again): a flood of goals would otherwise re-plan the
#: mission at every call, and each call costs the state callback's executor
GOAL_MIN_INTERVAL_S = 0.1

class GuidanceNode(Node):
    """The guidance node. ``**kwargs`` go to ``rclpy.node.Node`` (context, overrides...)."""

    def __init__(self, **kwargs) -> None:
        super().__init__("guidance", **kwargs)
        values = declare_specs(self, GUIDANCE_PARAMETERS)
        self._values = values
        self.guidance = Guidance(config_from_parameters(values))   # raises naming the param
        self._diag_every = max(1, round(values["diagnostics_period_s"]
                                        * values["control_rate_hz"]))

        self._ref = AttitudeReference()
        self._pos = PositionReference()
        self._pos.header.frame_id = topics.WORLD_FRAME_NED
        self._ref.header.frame_id = topics.WORLD_FRAME_NED
        self._n_states = 0
        self._last_step = -1
        self._step_gaps = 0
        self._goals_accepted = 0
        self._goals_refused = 0
        self._goals_rate_limited = 0
        self._state_time_s = 0.0
        self._last_goal_s: float | None = None
        self._last_refusal = ""
        self._cb_ns_total = 0
        self._cb_ns_max = 0

        self._ref_pub = self.create_publisher(AttitudeReference, topics.REFERENCE, qos.CONTROL)
        self._pos_pub = self.create_publisher(PositionReference, topics.POSITION_REFERENCE,
                                              qos.TELEMETRY)
        self._diag_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                               qos.TELEMETRY)
        self.writers = WriterGate(self)     # only the contract's writers are heard
        self.create_subscription(SystemState, topics.STATE,
                                 self.writers.wrap(topics.STATE, self._on_state, msg_step),
                                 qos.CONTROL)
        self._step_clock = StepClock(self)
        self.create_subscription(PointStamped, topics.GOAL, self._on_goal_topic, qos.GOAL)
        self.create_service(SetGoal, topics.SET_GOAL, self._on_set_goal,
                            qos_profile=qos.SERVICE)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._publish_diagnostics()
        self.get_logger().info(
            f"guidance: mission {values['mission']}, dt {self.guidance.dt_s * 1e3:.2f} ms, "
            f"h_ref {values['h_ref.form']}, waiting for {topics.STATE}")

    # -- hot path -------------------------------------------------------------------------
    def _on_state(self, msg: SystemState) -> None:
        t0 = time.perf_counter_ns()
        stamp = msg.header.stamp
        self._step_clock.tick(stamp)
        self._state_time_s = stamp.sec + 1e-9 * stamp.nanosec
        att, pos = self.guidance.update(state_to_list(msg), self._state_time_s)
        step = msg.step
        ref = self._ref
        ref.header.stamp = stamp
        ref.step = step
        self._ref_pub.publish(fill_reference(ref, att))
        p = self._pos
        p.header.stamp = stamp
        p.step = step
        self._pos_pub.publish(fill_position_reference(p, pos))
        if self._last_step >= 0 and step != self._last_step + 1:
            self._step_gaps += 1
        self._last_step = step
        self._n_states += 1
        dt_ns = time.perf_counter_ns() - t0
        self._cb_ns_total += dt_ns
        if dt_ns > self._cb_ns_max:
            self._cb_ns_max = dt_ns
        if self._n_states % self._diag_every == 0:
            self._publish_diagnostics()

    # -- goals ----------------------------------------------------------------------------
    def _goal(self, x: float, y: float, z: float, yaw: float, source: str) -> tuple[bool, str]:
        last = self._last_goal_s
        if last is not None and self._state_time_s - last < GOAL_MIN_INTERVAL_S:
            self._goals_rate_limited += 1
            return False, (f"rate limited: one goal per {GOAL_MIN_INTERVAL_S:g} s of flight "
                           f"time (the last at t = {last:.3f} s); send it again later")
        ok, reason = self.guidance.set_goal(x, y, z, yaw)
        if ok:
            self._last_goal_s = self._state_time_s
            self._goals_accepted += 1
            self.get_logger().info(f"goal from {source} accepted: NED ({x:.2f}, {y:.2f}, "
                                   f"{z:.2f}) m, yaw {yaw:.3f} rad (phase {self.guidance.phase}"
                                   f"; {self._goals_accepted} accepted)",
                                   throttle_duration_sec=_LOG_THROTTLE_S)
        else:
            self._goals_refused += 1
            self._last_refusal = reason
            self.get_logger().warning(f"goal from {source} refused: {reason} "
                                      f"({self._goals_refused} refused)",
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
            self._goals_refused += 1
            self._last_refusal = (f"goal frame_id {msg.header.frame_id!r} is not "
                                  f"{topics.WORLD_FRAME_ENU!r} (ENU)")
            self.get_logger().warning(f"goal from {topics.GOAL} refused: {self._last_refusal}")
            return
        x, y, z = enu_to_ned((msg.point.x, msg.point.y, msg.point.z))
        # a point has no heading: keep the current one
        self._goal(float(x), float(y), float(z), self.guidance.mission.cmd.psi_sp_rad,
                   topics.GOAL)

    # -- parameters and status ------------------------------------------------------------
    def _on_set_parameters(self, params) -> SetParametersResult:
        values = {**self._values, **dynamic_changes(GUIDANCE_PARAMETERS, params)}
        try:
            config = config_from_parameters(values)
            self.guidance.reconfigure(config)
        except GuidanceConfigError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        self._values = values
        return SetParametersResult(successful=True)

    def _publish_diagnostics(self) -> None:
        g = self.guidance
        c = g.mission.cmd
        if not g.started:
            level, message = diag.OK, "waiting for the first state"
        else:
            level = diag.OK if self._step_gaps == 0 else diag.WARN
            message = f"{self._values['mission']}: {g.phase}"
        n = max(1, self._n_states)
        kv = {
            "mission": self._values["mission"],
            "phase": g.phase,
            "goal_ned_m": f"{c.x_sp_m:.2f} {c.y_sp_m:.2f} {c.z_sp_m:.2f}",
            "goal_yaw_rad": f"{c.psi_sp_rad:.4f}",
            "states": str(self._n_states),
            "last_step": str(self._last_step),
            "step_gaps": str(self._step_gaps),
            "goals_accepted": str(self._goals_accepted),
            "goals_refused": str(self._goals_refused),
            "goals_rate_limited": str(self._goals_rate_limited),
            "last_refusal": self._last_refusal,
            "callback_mean_us": f"{self._cb_ns_total / n / 1e3:.1f}",
            "callback_max_us": f"{self._cb_ns_max / 1e3:.1f}",
            **dict(self.writers.values()),
        }
        arr = diag.status_array("guidance: mission", level, message, kv.items())
        arr.header.stamp = self.get_clock().now().to_msg()
        self._diag_pub.publish(arr)


def main(args=None) -> int:
    return run_node(GuidanceNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
