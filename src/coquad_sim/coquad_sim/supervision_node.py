"""The sim node's slow path: lockstep supervision, back-pressure, node events, diagnostics.

A mixin of ``SimNode`` (sim_node.py), split off to keep each file readable: what runs on
the wall-clock check timer, on the recorder's progress and on the launcher's node events,
beside the hot path of the node itself.
"""

from __future__ import annotations

import re
import time

from coquad_interfaces.msg import RecordProgress
from coquad_ros import diagnostics as diag
from coquad_ros import topics
from coquad_ros.graph import (
    AGENT_COMMAND_PATTERN,
    COMMAND_PATH,
    STAMPED_STEP_TOPICS,
    STEP_TOPICS,
    resolve,
)
from coquad_sim import telemetry


class SimSupervision:
    """Slow-path methods of ``SimNode`` (they use its attributes)."""

    def _on_progress(self, msg: RecordProgress) -> None:
        self.gate.record(msg.step)
        self._release_held()

    def _release_held(self) -> None:
        held = self._held
        if held is not None and self._running and self.gate.allows(
                self._step + 1, self._progress_sub.get_publisher_count() > 0):
            self._held = None
            self._advance(held)

    def _on_node_event(self, request, response):
        node, event = request.node, request.event
        if node not in ("sim", "recorder", *COMMAND_PATH) or event not in ("died", "respawned"):
            response.accepted = False
            response.message = f"unknown node or event: {node!r} {event!r}"
            return response
        response.accepted = True
        if event == "respawned":
            self._dead.discard(node)
            response.message = f"{node} back: its agents rejoin when they answer"
        elif node in COMMAND_PATH:
            self._dead.add(node)
            response.message = (f"{node} dead: failsafe '{self.config.failsafe}' for every "
                                "agent until commands come back; stepping on in real time")
            self._on_check()        # at once, not at the next check
        else:
            response.message = f"{node} dead: nothing to wait for"
        self.get_logger().warning(f"launcher: {node} {event}; {response.message}")
        return response

    def _is_per_step(self, name: str) -> bool:
        """``name`` is a per-step topic of this graph (``coquad_ros.graph``'s step topics,
        /clock, the odometry, the agents' commands)."""
        ns = self.get_namespace()
        if self._per_step is None:
            self._per_step = ({resolve(t, ns) for t in (*STEP_TOPICS, *STAMPED_STEP_TOPICS)},
                              re.compile(re.escape(resolve("", ns)) + AGENT_COMMAND_PATTERN
                                         + "$"))
        names, agent = self._per_step
        return name in names or agent.match(name) is not None

    def _unrecorded(self) -> list[str]:
        """Per-step topics of the graph the recorder (if there is one) does not subscribe to
        yet: started now, the recorder would miss their first messages. Another host's
        launcher may call the start as soon as its own part is connected, so the sim checks
        this itself."""
        ns = self.get_namespace()
        if not self.count_publishers(self._progress_sub.topic_name) and \
                ("recorder", ns) not in self.get_node_names_and_namespaces():
            return []                                   # no recorder on the graph
        return [f"{name}: not recorded yet"
                for name, _types in self.get_topic_names_and_types()
                if self._is_per_step(name) and self.count_publishers(name)
                and not any(i.node_name == "recorder" and i.node_namespace == ns
                            for i in self.get_subscriptions_info_by_topic(name))]

    def _find_conflicts(self) -> list[str]:
        """Command topics written by two allocators (another graph on this domain). Other
        writers (a test's probe, a tool) are not the contract's and do not count."""
        out = []
        for s in self._cmd_subs:
            if self.count_publishers(s.topic_name) < 2:
                continue        # one writer, no conflict: skip the costlier endpoint query
            allocators = [i for i in self.get_publishers_info_by_topic(s.topic_name)
                          if i.node_name == "allocator"
                          and i.node_namespace == self.get_namespace()]
            if len(allocators) > 1:
                out.append(f"{s.topic_name}: {len(allocators)} allocators publish")
        return out

    def _on_check(self) -> None:
        now = time.monotonic()
        if self._running and self.lockstep:
            self._release_held()                 # the recorder may have gone away
            conflicts = self._find_conflicts()
            if conflicts != self._conflicts:
                self._conflicts = conflicts
                if conflicts:
                    self.get_logger().error("commands of another graph: " + "; ".join(
                        conflicts) + f"; failsafe '{self.config.failsafe}' until it is gone")
            if (self._dead or conflicts) and self._held is None:
                missing = self.barrier.time_out()
                if missing:
                    self._advance(missing)
            if self.barrier.complete and self.barrier.lost_agents() and self._held is None:
                # every agent lost: nobody answers, so step on here, at real time
                for _ in range(min(self.pacer.steps_due(now, self._step),
                                   round(self._rate_hz))):
                    if not (self._running and self.barrier.complete) or self._held:
                        break
                    self._advance(self.barrier.lost_agents())
            else:
                self.pacer.reset()
            if now - self._published_wall > self.config.lockstep_timeout_s and \
                    self._held is None:
                missing = self.barrier.time_out()
                names = ", ".join(f"agent_{j + 1}" for j in missing)
                self.get_logger().warning(
                    f"step {self._step}: no command from {names} after "
                    f"{self.config.lockstep_timeout_s:g} s; applying failsafe "
                    f"'{self.config.failsafe}'", throttle_duration_sec=1.0)
                self._advance(missing)
        elif not self._running:
            if (self.config.autostart and not self._finished
                    and (not self.lockstep or (self._connected() and not self._unrecorded()))):
                self._start()
            elif now - self._diag_wall >= self.config.diagnostics_period_s:
                self._publish_diagnostics()

    def _log_watchdog(self) -> None:
        for j in self.watchdog.changed:
            if self.watchdog.engaged[j]:
                self.get_logger().warning(
                    f"agent_{j + 1}: no valid command for more than "
                    f"{self.watchdog.timeout_s:g} s: failsafe '{self.watchdog.failsafe}' "
                    f"engaged at step {self._step}")
            else:
                self.get_logger().info(f"agent_{j + 1}: commands back, failsafe released "
                                       f"at step {self._step}")
        self._publish_diagnostics()     # the record then has the exact step of the change

    def _publish_diagnostics(self) -> None:
        now = time.monotonic()
        steps = self._step - self._diag_step
        wall = max(now - self._diag_wall, 1e-9)
        step_rate = steps / wall if self._running or self._finished else 0.0
        self._diag_step, self._diag_wall = self._step, now
        wd, br, ar = self.watchdog, self.barrier, self.arrivals
        engaged = [f"agent_{j + 1}" for j in range(self.n_agents) if wd.engaged[j]]
        if self._finished:
            level, message = diag.OK, (
                f"finished at t = {self._sim_time_s():g} s (step {self._step})")
        elif not self._running:
            level, message = diag.OK, (
                f"idle: waiting for {topics.START}" + (" (autostart: waiting for the graph)"
                                                       if self.config.autostart else ""))
        elif engaged:
            level = diag.WARN
            message = f"failsafe '{wd.failsafe}' engaged: {', '.join(engaged)}"
        else:
            level, message = diag.OK, f"running ({self.config.mode})"
        values = [
            ("mode", self.config.mode),
            ("state", "finished" if self._finished else
             "running" if self._running else "idle"),
            ("step", self._step),
            ("sim_time_s", f"{self._sim_time_s():.6f}"),
            ("step_rate_hz", f"{step_rate:.1f}"),
            ("real_time_factor", f"{step_rate / self._rate_hz:.3f}"),
            ("landed", self.plant.landed),
            ("touchdowns", self.plant.touchdowns),
            ("failsafe", wd.failsafe),
            ("failsafe_engaged", bool(engaged)),
            ("commands_before_start", self._ignored_idle),
            ("record_waits", self.gate.waits),
            ("recorded_step", self.gate.recorded),
            ("dead_nodes", ",".join(sorted(self._dead))),
            ("conflicts", "; ".join(self._conflicts)),
        ]
        values += telemetry.agent_diagnostics(wd, br, ar)
        arr = diag.status_array("sim: plant", level, message, values)
        arr.header.stamp.sec, arr.header.stamp.nanosec = divmod(self._stamp_ns(self._step),
                                                                1_000_000_000)
        self._diag_pub.publish(arr)

