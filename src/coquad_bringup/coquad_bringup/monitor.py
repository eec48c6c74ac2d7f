"""The launcher's own rclpy node: graph checks, the start call, progress."""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING

from coquad_bringup.readiness import expected_endpoints
from coquad_model.stamps import time_s

if TYPE_CHECKING:
    from coquad_bringup.planning import LaunchRequest

#: the odometry samples the monitor keeps between two polls: 1 s of a 1 kHz flood of a
#: foreign writer, which must not push the sim's last samples out
RECENT_SAMPLES = 1000
#: the sim's status on /diagnostics (coquad_sim.core.SimCore.status): its run state, step and
#: time; "finished" at the final step
SIM_STATUS = "sim: plant"
#: the guidance's status: the mission's set-point (goal_ned_m) of the progress line
GUIDANCE_STATUS = "guidance: mission"


class Monitor:
    """The launcher's own rclpy node: graph checks, start, progress, end of mission."""

    def __init__(self, args: LaunchRequest, domain_id: int | None):
        from nav_msgs.msg import Odometry
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor

        from coquad_ros import qos, topics
        from coquad_ros.graph import SERVICES, resolve
        from coquad_ros.writer_gate import WriterGate

        self.created = time.monotonic()   # discovery runs from here, spun or not
        self.rclpy = rclpy
        self.ctx = Context()
        rclpy.init(context=self.ctx, domain_id=domain_id, args=[])
        self.node = rclpy.create_node("launcher", context=self.ctx,
                                      namespace=args.ros_namespace or None)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        # the progress and the end of the flight from the planned writer's states only
        self.writers = WriterGate(self.node)
        self.ns = args.namespace
        self._args = args
        self.args = args
        self.expected: list[tuple[str, int, int]] | None = None   # expect() sets it
        # services only of the nodes this launcher starts: a stand-in node need not offer them
        self.services = [resolve(s.name, self.ns) for s in SERVICES
                         if s.server in args.started()]
        self.position_ned_m = None      # the sim's newest odometry, world NED [m]
        self.odometry_time_s = 0.0
        self.sim_status: dict[str, str] = {}   # the values of the sim's newest status
        self.plant_time_s = 0.0         # the replacement plant's newest state's time
        self.final_step: int | None = None    # the sim's final step, once it said finished
        self.first_state_wall = None
        self.last_state_wall = 0.0
        self.setpoint = None
        # The monitor is no reader of the step's topics (coquad/state, the position
        # reference): each matched reader of a per-step message costs its writer a delivery a
        # step. Its progress is the sim's odometry (1 in odometry_decimation steps) and the
        # sim's and the guidance's statuses (/diagnostics, about 1 s of sim time apart, and at
        # the final step); it takes them when it polls (poll()). The recent samples, not the
        # newest only: the newest may be a foreign writer's (refused), the sim's is then among
        # the others, also under a 1 kHz flood between two polls (``RECENT_SAMPLES``).
        from rclpy.qos import QoSProfile
        recent = QoSProfile(history=qos.POLLED.history, depth=RECENT_SAMPLES,
                            reliability=qos.POLLED.reliability,
                            durability=qos.POLLED.durability)
        # the coquad sim, here or on another host: its odometry; a plant that replaces it
        # (--without sim: a stand-in, a bridge) may publish the state only: its state then
        self.plant_is_sim = "sim" not in args.without
        self.plant_step = -1            # the replacement plant's newest state's step
        from rclpy.serialization import deserialize_message
        self._deserialize = deserialize_message   # raw: a poll deserialises the newest only
        if self.plant_is_sim:
            topic, msg_type, on_msg = topics.ODOMETRY, Odometry, self._on_odometry
        else:
            from coquad_interfaces.msg import SystemState
            topic, msg_type, on_msg = topics.STATE, SystemState, self._on_state
        self._own_subscriptions = ("/" + topic,)
        self._plant_sub = self.node.create_subscription(
            msg_type, topic, lambda data: on_msg(deserialize_message(data, msg_type)), recent,
            raw=True)
        # every status of the sim, taken when polled: failsafe engagements named as they come
        from diagnostic_msgs.msg import DiagnosticArray
        self._diag_sub = self.node.create_subscription(
            DiagnosticArray, topics.DIAGNOSTICS,
            self.writers.wrap(topics.DIAGNOSTICS, lambda m: self._on_diagnostics(m, True)),
            qos.POLLED)
        self._diag_taken: list = []   # taken by poll(), said by failsafe_changes()
        self._failsafe: dict[str, str] = {}
        self._foreign_said: set[tuple[str, str]] = set()
        self._outcome = "nominal"     # the allocation's, as its status last said
        from coquad_interfaces.msg import RecordProgress
        from coquad_interfaces.srv import NodeEvent
        self.recorded_step = -1
        self._progress_sub = self.node.create_subscription(
            RecordProgress, topics.RECORD_PROGRESS, self._on_progress, qos.LATEST)
        self._events = self.node.create_client(NodeEvent, topics.NODE_EVENT,
                                               qos_profile=qos.SERVICE)
        self._event_futures: list = []

    def expect(self, n_agents: int) -> None:
        """The endpoints ``missing`` waits for: the contract's for ``n_agents`` agents."""
        from coquad_ros.graph import resolve, topic_specs
        args = self._args
        started = args.started()
        nowhere = frozenset(args.without) if args.only else frozenset()
        self.expected = [(resolve(spec.name, self.ns),
                          *expected_endpoints(spec, started, bool(args.only), nowhere))
                         for spec in topic_specs(n_agents, args.sensing)]

    def age_s(self) -> float:
        """Seconds since the node was made (how long discovery has run)."""
        return time.monotonic() - self.created

    def _alive(self) -> None:
        self.last_state_wall = time.monotonic()
        if self.first_state_wall is None:
            self.first_state_wall = self.last_state_wall

    def _on_odometry(self, msg) -> None:
        """coquad/odom: ENU pose (coquad_ros.telemetry); the progress line's NED position."""
        self._alive()
        p = msg.pose.pose.position
        self.position_ned_m = (p.y, p.x, -p.z)
        st = msg.header.stamp
        self.odometry_time_s = time_s(st)

    def _on_state(self, msg) -> None:
        """A replacement plant's coquad/state: position, step and time."""
        self._alive()
        self.position_ned_m = tuple(msg.position_ned_m)
        self.plant_step = int(msg.step)
        st = msg.header.stamp
        self.plant_time_s = time_s(st)

    def _on_status(self, status) -> None:
        """The sim's and the guidance's statuses: run state, step, time; the set-point."""
        if status.name == SIM_STATUS:
            self._alive()
            self.sim_status = {kv.key: kv.value for kv in status.values}
            if self.sim_status.get("state") == "finished":
                self.final_step = int(self.sim_status["step"])
        elif status.name == GUIDANCE_STATUS:
            goal = next((kv.value for kv in status.values if kv.key == "goal_ned_m"), None)
            if goal is not None:
                self.setpoint = tuple(float(v) for v in goal.split())

    def _on_progress(self, msg) -> None:
        self.recorded_step = max(self.recorded_step, int(msg.step))

    def tell_sim(self, node: str, event: str) -> None:
        """Tell the sim that a node died or was respawned (answered asynchronously; a plant
        without the service simply does not hear it)."""
        from coquad_interfaces.srv import NodeEvent
        if self._events.service_is_ready():
            self._event_futures.append(self._events.call_async(
                NodeEvent.Request(node=node, event=event)))

    def event_answers(self) -> list[str]:
        """What the sim answered to the events told since the last call."""
        if self._event_futures:
            self.executor.spin_once(timeout_sec=0.0)
        done = [f for f in self._event_futures if f.done()]
        self._event_futures = [f for f in self._event_futures if not f.done()]
        return [f.result().message for f in done if f.result() is not None]

    def wait_recorded(self, step: int, timeout_s: float) -> bool:
        """Spin until the recorder reports state ``step`` written (or ``timeout_s`` passes)."""
        end = time.monotonic() + timeout_s
        while self.recorded_step < step and time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)
        return self.recorded_step >= step

    def state_step(self) -> int:
        """The last state's step: the sim's final one (else the newest it reported), or the
        replacement plant's newest state's."""
        if not self.plant_is_sim:
            return self.plant_step
        if self.final_step is not None:
            return self.final_step
        return int(self.sim_status.get("step", -1))

    def finished(self, duration_s: float) -> bool:
        """Has the flight reached its end? The sim says so at its final step (and repeats it
        every diagnostics period: a best-effort sample lost is said again): its odometry may
        not have that step (1 in odometry_decimation). A replacement plant: its state's time
        has reached ``duration_s``."""
        if self.plant_is_sim:
            return self.final_step is not None
        return self.plant_time_s >= duration_s - 1e-9

    def spin_once(self, timeout_s: float) -> None:
        self.executor.spin_once(timeout_sec=timeout_s)

    def poll(self) -> None:
        """Take the sim's newest odometry, the statuses and the record's progress, without
        spinning the executor."""
        for sub, on_msg in ((self._plant_sub, self._plant_sub.callback),
                            (self._progress_sub, self._on_progress)):
            newest = None
            while (taken := sub.handle.take_message(sub.msg_type, sub.raw)) is not None:
                if self.writers.admit(sub.topic_name, taken[1]):
                    newest = taken[0]
            if newest is not None:
                on_msg(newest)
        self._take_diagnostics()

    def _take_diagnostics(self) -> None:
        """Every status since the last take: kept for failsafe_changes(); the sim's and the
        guidance's read at once (of their planned writers only)."""
        sub = self._diag_sub
        while (taken := sub.handle.take_message(sub.msg_type, sub.raw)) is not None:
            self._on_diagnostics(taken[0], self.writers.admit(sub.topic_name, taken[1]))

    def _on_diagnostics(self, arr, planned: bool) -> None:
        self._diag_taken.append(arr)
        if planned:
            for status in arr.status:
                self._on_status(status)

    def discover(self, seconds: float) -> list[tuple[str, str]]:
        """Spin ``seconds`` (discovery of what is already there), then list the nodes."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            self.executor.spin_once(timeout_sec=min(left, 0.05))
        return self.nodes()

    def nodes(self) -> list[tuple[str, str]]:
        """(name, namespace) of every node discovered, this launcher's own node left out."""
        found = self.node.get_node_names_and_namespaces()
        own = (self.node.get_name(), self.node.get_namespace())
        if own in found:
            found.remove(own)
        return found

    def failsafe_changes(self) -> list[str]:
        """Failsafe engagements and releases the sim reported since the last call, the
        allocation's outcome when a fault changes it (nominal, degraded, uncontrollable), and
        the foreign writers any node refused (first report of each topic and writer)."""
        from coquad_ros.writers import foreign_findings
        out = []
        self._take_diagnostics()
        taken, self._diag_taken = self._diag_taken, []
        for arr in taken:
            for status in arr.status:
                values = {kv.key: kv.value for kv in status.values}
                t = time_s(arr.header.stamp)
                for topic, writer, _n in foreign_findings(values):
                    if (topic, writer) not in self._foreign_said:
                        self._foreign_said.add((topic, writer))
                        out.append(f"t = {t:.2f} s: foreign writer {writer} on {topic}: its "
                                   f"messages refused ({status.name})")
                if status.name == "allocator":
                    outcome = values.get("outcome", "nominal")
                    if outcome != self._outcome:
                        self._outcome = outcome
                        out.append(f"t = {t:.2f} s: allocation {outcome}: "
                                   f"{values.get('outcome_reason', '')}")
                    continue
                if not status.name.startswith("sim"):
                    continue
                for key, value in values.items():
                    if not key.endswith(".watchdog") or self._failsafe.get(key, "ok") == value:
                        continue
                    agent = key.split(".")[0]
                    out.append(f"t = {t:.2f} s: {agent} failsafe {value.split(':')[-1]} "
                               "engaged" if value != "ok" else
                               f"t = {t:.2f} s: {agent} failsafe released")
                    self._failsafe[key] = value
        return out

    def missing(self) -> list[str]:
        """What the graph still lacks: '<topic>: n/m publishers' and services."""
        if self.expected is None:
            raise RuntimeError("Monitor.expect(n_agents) before missing()")
        out = []
        for name, pubs, subs in self.expected:
            have_p = self.node.count_publishers(name)
            have_s = self.node.count_subscribers(name)
            if name.endswith(self._own_subscriptions):
                have_s -= 1   # the launcher's own subscription
            if have_p < pubs:
                out.append(f"{name}: {have_p}/{pubs} publishers")
            if have_s < subs:
                out.append(f"{name}: {have_s}/{subs} subscribers")
        names = {n for n, _ in self.node.get_service_names_and_types()}
        out += [f"service {s}" for s in self.services if s not in names]
        return out

    def call_start(self, timeout_s: float) -> tuple[bool, str]:
        """Call coquad/start until it succeeds; the sim refuses while its endpoints are
        discovered but not yet matched ("not matched yet")."""
        from std_srvs.srv import Trigger

        from coquad_ros import topics
        client = self.node.create_client(Trigger, topics.START)
        deadline = time.monotonic() + timeout_s
        try:
            if not client.wait_for_service(timeout_sec=timeout_s):
                return False, f"{topics.START} not available"
            while True:
                fut = client.call_async(Trigger.Request())
                self.executor.spin_until_future_complete(
                    fut, timeout_sec=max(0.1, deadline - time.monotonic()))
                if not fut.done():
                    return False, f"{topics.START} did not answer"
                ok, message = fut.result().success, fut.result().message
                if ok or not message.startswith("not matched yet") \
                        or time.monotonic() > deadline:
                    return ok, message
                self.executor.spin_once(timeout_sec=0.1)
        finally:
            self.node.destroy_client(client)

    def sim_time_s(self) -> float:
        """The plant's newest time [s]: the sim's odometry's stamp or its status's, the
        later; a replacement plant's state's."""
        if not self.plant_is_sim:
            return self.plant_time_s
        return max(self.odometry_time_s, float(self.sim_status.get("sim_time_s", 0.0)))

    def close(self) -> None:
        self.node.destroy_node()
        self.ctx.try_shutdown()


def progress_line(monitor: Monitor, wall0: float, sim_t0: float) -> str:
    t = monitor.sim_time_s()
    wall = time.monotonic() - wall0
    rtf = (t - sim_t0) / wall if wall > 0 else float("nan")
    pos = monitor.position_ned_m
    if pos is None:
        return f"t = {t:6.1f} s  (no position yet)"
    line = f"t = {t:6.1f} s  RTF {rtf:5.2f}  pos N {pos[0]:7.2f} E {pos[1]:7.2f} alt " \
           f"{-pos[2]:5.2f} m"
    if monitor.setpoint is not None:
        # the sim's odometry: the true position (with sensing too); the guidance's set-point
        # as its last status said it
        line += f"  |error| to the set-point {math.dist(pos, monitor.setpoint):6.2f} m"
    return line
