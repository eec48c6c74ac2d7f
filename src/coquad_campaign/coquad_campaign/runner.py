"""The in-process flight: a plain loop over the cores the nodes wrap, in the step protocol's
order, no DDS.

Per step k, as the lockstep graph does it (docs/interfaces.md, "The step protocol"):

    sim        ``SimCore`` -> ``SimStep`` k (the agents' reports released at k, state, sensor
               samples, telemetry)
    estimator  (with sensing) the samples as the sim's messages, parsed as the estimator node
               parses them (``coquad_ros.sensor_messages``) -> ``EstimatorCore.step`` -> the
               state k that guidance and controller get; the sim's state is then the truth
    guidance   ``Guidance.update(state k, stamp time)`` -> reference k
    controller ``ControllerCore.update(stamp time, state k, reference k-1)`` (None at k = 0:
               zero thrust) -> system command k
    allocator  the agents' reports of step k, then ``AllocationCore.step`` (the residual of
               state k, the constrained allocation; never a non-finite command) -> agent
               commands k, and its status when the fault picture changes
    sim        ``SimCore.offer`` each agent at sim time k / rate, ``apply``, ``advance`` -> k + 1

The floats are the nodes' floats: every message field is float64 (exact round trips), states
and references go to the cores as lists as the nodes' conversions make them, the allocator
gets the 4-vector the allocator node builds. The statuses (``/diagnostics``) are the cores'
at the steps the nodes publish them. A test flies the same configuration through the graph
and compares every state and agent command exactly (test/test_campaign_identity.py).

``Flight(node_parameters).run(sink)`` flies ``sim.duration_s``; ``sink`` (``record.Record``)
gets every message's content, or nothing (``None``: the cores alone, for benches).
"""

from __future__ import annotations

import time
from typing import Any

from coquad_control.controller_core import ControllerCore
from coquad_control.params import allocation_core, controller_config
from coquad_estimation.core import EstimatorCore, read
from coquad_estimation.params import estimator_config
from coquad_guidance.guidance import Guidance
from coquad_guidance.params import GUIDANCE_PARAMETERS, config_from_parameters
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_ros.diagnostics import status_message
from coquad_ros.sensor_messages import (
    SensorMessageConfig,
    fill_manifest,
    new_manifest,
    sample_messages,
    sensor_topics,
)
from coquad_sim.core import SimCore, SimFacts
from coquad_sim.lockstep import RealtimeArrivals, StepBarrier


class Flight:
    """One lockstep flight from each node's effective parameters (``Plan.node_parameters``)."""

    def __init__(self, node_parameters: dict[str, dict[str, Any]]) -> None:
        p = node_parameters
        self.sim = SimCore(p["sim"])
        if self.sim.config.mode != "lockstep":
            raise ValueError("sim.mode: the in-process runner flies lockstep only")
        if not self.sim.config.duration_s > 0:
            raise ValueError("sim.duration_s: must be > 0 for an in-process flight")
        self.model = self.sim.model
        names = {s.name for s in GUIDANCE_PARAMETERS}
        self.guidance = Guidance(config_from_parameters(
            {k: v for k, v in p["guidance"].items() if k in names}))
        self.controller = ControllerCore(
            VehicleModel.from_description(vehicle_from_parameters(p["controller"])),
            controller_config(p["controller"]))
        self.allocation = allocation_core(
            VehicleModel.from_description(vehicle_from_parameters(p["allocator"])),
            p["allocator"])
        self.estimator = None
        if self.sim.suite is not None:
            v = p["estimator"]
            self.estimator_config = estimator_config(v)
            self.estimator = EstimatorCore(
                VehicleModel.from_description(vehicle_from_parameters(v)), self.estimator_config)
        self.n_agents = self.model.n_agents
        self.rate_hz = self.sim.rate_hz
        self.final_step = self.sim.final_step
        self.wall_s = 0.0

    def _status(self, run_state: str, k: int, diag_step: int, wall: float):
        """The sim's status message at step ``k`` (the step rate since ``diag_step``)."""
        n, now = self.n_agents, time.monotonic()
        rate = (k - diag_step) / max(now - wall, 1e-9)
        facts = SimFacts(run_state, rate, 0, 0, 0, 0, (), (), StepBarrier(n), RealtimeArrivals(n))
        return status_message(self.sim.status(facts), self.sim.stamp_ns(k)), now

    def run(self, sink=None) -> Flight:
        """Fly steps 0..final_step (the answers to the final state included, no integration
        after it); ``sink`` receives every message's content (see ``record.Record``)."""
        sim, guidance, core, alloc = self.sim, self.guidance, self.controller, self.allocation
        estimator = self.estimator
        rate, n = self.rate_hz, self.n_agents
        period_s = sim.period_s
        diag_steps = max(1, round(sim.config.diagnostics_period_s * rate))
        if estimator is not None:
            sensed_topics = sensor_topics(sim.sensing.profile, n)
            topics_ = {t.name: t for t in sensed_topics}
            names = [t.name for t in sensed_topics]
            econfig = self.estimator_config
            message_config = SensorMessageConfig.from_sensing(sim.sensing)
        ref_prev = None
        wall0 = time.perf_counter()
        diag_step, diag_wall = 0, time.monotonic()
        out = sim.start(0.0)
        while True:
            k, ns = out.step, out.stamp_ns
            x = out.state
            if out.agent_reports:
                if sink is not None:
                    sink.agent_status(k, ns, out.agent_reports)  # before the state, as the sim
                for r in out.agent_reports:
                    alloc.report(r)
            if estimator is not None:
                sensed = sample_messages(out.samples, message_config)
                est = estimator.step(k, ns, [read(topics_[t], m, econfig) for t, m in sensed])
                if est.state is None:
                    raise RuntimeError(f"step {k}: the estimator published no state")
                xl = est.state.tolist()
                if sink is not None:
                    sink.sensing(k, ns, sensed, fill_manifest(new_manifest(names), k, ns,
                                                              sensed), xl)
                    if est.status is not None:
                        sink.diagnostics(status_message(est.status, ns))
            else:
                xl = x.tolist()
            if sink is not None:
                q = out.odometry_quaternion
                sink.state(k, ns, x, x.tolist() if estimator is not None else xl, q,
                           q is not None, out.markers, out.rotor_thrusts_n)
                if out.wind_ned_m_s is not None:
                    sink.wind(k, ns, out.wind_ned_m_s)
            diag_now = bool(out.faults_started) or k - diag_step >= diag_steps
            if diag_now:
                msg, diag_wall = self._status("running", k, diag_step, diag_wall)
                diag_step = k
                if sink is not None:
                    sink.diagnostics(msg)
            if out.final and sink is not None:
                sink.diagnostics(self._status("finished", k, diag_step, diag_wall)[0])
            sec, nsec = divmod(ns, 1_000_000_000)
            t_s = sec + 1e-9 * nsec
            att, pos = guidance.update(xl, t_s)
            ref = att.tolist()
            core.update(t_s, xl, ref_prev)
            cmd = core.command
            if sink is not None:
                sink.answers(k, ns, ref, pos.tolist(), cmd, core.error, core.degraded)
            step = alloc.step(k, xl, cmd)
            rows = step.rows
            if rows is not None:
                if sink is not None:
                    sink.agents(k, ns, rows, step.saturated)
                if estimator is not None:
                    estimator.add_commands(ns, rows)
            if sink is not None and (step.changed or diag_now or out.final):
                sink.diagnostics(status_message(alloc.status(), ns))
            if out.final:
                break
            now = k * period_s
            if rows is not None:
                for j in range(n):
                    r = rows[j]
                    sim.offer(j, r[0], r[1], r[2], r[3], now)
            if sim.apply(now) and sink is not None:
                msg, diag_wall = self._status("running", k, diag_step, diag_wall)
                diag_step = k
                sink.diagnostics(msg)
            out = sim.advance()
            ref_prev = ref
        self.wall_s = time.perf_counter() - wall0
        self.steps = k
        return self

    @property
    def invalid_commands(self) -> int:
        """System commands not allocated (not finite)."""
        return self.allocation.invalid_commands

    @property
    def real_time_factor(self) -> float:
        return self.steps / self.rate_hz / self.wall_s if self.wall_s > 0 else float("nan")
