"""The in-process flight: the cores the nodes wrap, chained with the step protocol, no DDS.

Per step k, as the lockstep graph does it (docs/interfaces.md, "The step protocol"):

    sim        state k = ``Plant.observed_state()`` (stamp ``round(k * 1e9 / rate)`` ns)
    guidance   ``Guidance.update(state k as floats, stamp time)`` -> reference k
    controller ``ControllerCore.update(stamp time, state k, reference k-1)`` (None at k = 0:
               zero thrust) -> system command k
    allocator  ``Allocator.allocate`` (never a non-finite command) -> agent commands k
    sim        ``CommandWatchdog.offer`` each agent at sim time k / rate, ``commands``,
               ``Plant.advance`` -> k + 1

With sensing (``--sensing mocap|outdoor``) the state k that guidance and controller get is the
estimator's, from the sensor messages of step k (``sensing.py``: the sim's and the estimator
node's own code); the plant's true state is the ground truth of the record.

The floats are the nodes' floats: every message field is float64 (exact round trips), states
and references go to the cores as lists as the nodes' conversions make them, the allocator
gets the 4-vector the allocator node builds, the watchdog the agent rows as floats. The sim's
status (``/diagnostics``) comes from the sim node's own code (``SimSupervision``) at the same
steps. A test flies the same configuration through the graph and compares every state and
agent command exactly (test/test_campaign_identity.py).

``Flight(node_parameters).run(sink)`` flies ``sim.duration_s``; ``sink`` (``record.Sink``) gets
every message's content, or nothing (``None``: the cores alone, for benches).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from coquad_campaign.sensing import EstimatorShadow, SensorShadow
from coquad_control.allocator import Allocator
from coquad_control.controller_core import ControllerCore
from coquad_control.params import allocator_config, controller_config
from coquad_guidance.guidance import Guidance
from coquad_guidance.params import GUIDANCE_PARAMETERS, config_from_parameters
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.params import vehicle_from_parameters
from coquad_model.rotations import quat_from_euler
from coquad_sim.config import configs_from_parameters
from coquad_sim.lockstep import RealtimeArrivals, RecordGate, StepBarrier
from coquad_sim.mismatch import truth_vehicle
from coquad_sim.plant import Plant
from coquad_sim.supervision_node import SimSupervision
from coquad_sim.telemetry import wind_every_step
from coquad_sim.watchdog import CommandLimits, CommandWatchdog, hover_commands


class _Quiet:
    """The logger the sim's supervision code asks for: the campaign keeps no node logs."""

    def info(self, *_a, **_k) -> None: ...

    warning = warn = error = info


class SimShadow(SimSupervision):
    """The sim node's state as the runner holds it, so that the sim node's own diagnostics code
    (``SimSupervision._publish_diagnostics``, ``_log_watchdog``) makes the same statuses."""

    def __init__(self, plant: Plant, plant_config, config, watchdog: CommandWatchdog,
                 publish) -> None:
        n = plant.n_agents
        self.plant, self.plant_config, self.config = plant, plant_config, config
        self.watchdog, self.n_agents = watchdog, n
        self.barrier, self.arrivals = StepBarrier(n), RealtimeArrivals(n)
        self.gate = RecordGate(config.record_window_steps)
        self._rate_hz = plant_config.control_rate_hz
        self._period_s = plant_config.control_period_s
        self._step = self._diag_step = self._ignored_idle = 0
        self._running, self._finished = True, False
        self._diag_wall = time.monotonic()
        self._dead: set[str] = set()
        self._conflicts: list[str] = []
        self._logger = _Quiet()

        class _Pub:
            pass
        self._diag_pub = _Pub()
        self._diag_pub.publish = publish

    def get_logger(self) -> _Quiet:
        return self._logger

    def _stamp_ns(self, k: int) -> int:
        return round(k * 1e9 / self._rate_hz)

    def _sim_time_s(self) -> float:
        return self._step * self._period_s


class Flight:
    """One lockstep flight from each node's effective parameters (``Plan.node_parameters``)."""

    def __init__(self, node_parameters: dict[str, dict[str, Any]]) -> None:
        p = node_parameters
        self.plant_config, self.config = configs_from_parameters(p["sim"])
        if self.config.mode != "lockstep":
            raise ValueError("sim.mode: the in-process runner flies lockstep only")
        if not self.config.duration_s > 0:
            raise ValueError("sim.duration_s: must be > 0 for an in-process flight")
        model = self.model = VehicleModel.from_description(vehicle_from_parameters(p["sim"]))
        truth = truth_vehicle(model.vehicle, self.plant_config.air)    # as the sim node does
        self.plant = Plant(VehicleModel.from_description(truth) if truth is not model.vehicle
                           else model, self.plant_config)
        cmodel = VehicleModel.from_description(vehicle_from_parameters(p["controller"]))
        amodel = VehicleModel.from_description(vehicle_from_parameters(p["allocator"]))
        names = {s.name for s in GUIDANCE_PARAMETERS}
        self.guidance = Guidance(config_from_parameters(
            {k: v for k, v in p["guidance"].items() if k in names}))
        self.controller = ControllerCore(cmodel, controller_config(p["controller"]))
        self.allocator = Allocator(amodel, allocator_config(p["allocator"]))
        n = self.n_agents = model.n_agents
        self.watchdog = CommandWatchdog(
            n, CommandLimits.from_model(model, self.config.command_range_margin),
            self.config.watchdog_timeout_s, self.config.failsafe, hover_commands(model))
        self.sensors = SensorShadow(self.plant, self.plant_config, model, p["sim"])
        self.estimator = EstimatorShadow(p["estimator"]) if self.sensors.enabled else None
        self.rate_hz = self.plant_config.control_rate_hz
        self.final_step = round(self.config.duration_s * self.rate_hz)
        self.invalid_commands = 0
        self.wall_s = 0.0

    def run(self, sink=None) -> Flight:
        """Fly steps 0..final_step (the answers to the final state included, no integration
        after it); ``sink`` receives every message's content (see ``record.Sink``)."""
        plant, guidance, core, alloc, wd = (self.plant, self.guidance, self.controller,
                                            self.allocator, self.watchdog)
        period_s = self.plant_config.control_period_s
        rate = self.rate_hz
        n = self.n_agents
        publish = sink.diagnostics if sink is not None else (lambda _msg: None)
        sensors, estimator = self.sensors, self.estimator
        if estimator is not None:
            estimator._diag_pub.publish = publish
        shadow = self.shadow = SimShadow(plant, self.plant_config, self.config, wd, publish)
        diag_steps = max(1, round(self.config.diagnostics_period_s * rate))
        decimation = self.config.marker_decimation
        odometry_every = self.config.odometry_decimation
        noise = plant.noise.enabled
        wind_every = wind_every_step(plant)
        wd.reset(0.0)
        u = np.zeros(4)
        ref_prev = None
        wall0 = time.perf_counter()
        k = 0
        while True:
            shadow._step = k
            ns = round(k * 1e9 / rate)
            sec, nsec = divmod(ns, 1_000_000_000)
            if estimator is not None:
                measured, manifest = sensors.step(k, ns)
                x = plant.true_state()
                xl = estimator.step(measured, manifest)
                if sink is not None:
                    sink.sensing(k, ns, measured, manifest, xl)
            else:
                x = plant.observed_state()
                xl = x.tolist()
            if sink is not None:
                odometry = k % odometry_every == 0
                q = None if not odometry else \
                    quat_from_euler(x[ly.EULER]) if noise else plant.quaternion
                sink.state(k, ns, x, x.tolist() if estimator is not None else xl, q,
                           odometry, k % decimation == 0)
                if wind_every or k % decimation == 0:
                    sink.wind(k, ns, plant.wind.velocity_ned_m_s)
            if k - shadow._diag_step >= diag_steps:
                shadow._publish_diagnostics()
            last = k >= self.final_step
            if last:
                shadow._running, shadow._finished = False, True
                shadow._publish_diagnostics()
            t_s = sec + 1e-9 * nsec
            att, pos = guidance.update(xl, t_s)
            ref = att.tolist()
            core.update(t_s, xl, ref_prev)
            cmd = core.command
            if sink is not None:
                sink.answers(k, ns, ref, pos.tolist(), cmd, core.error, core.degraded)
            u[0] = cmd[0]
            u[1:] = cmd[1:]
            rows = None
            if all(map(math.isfinite, u.tolist())):
                res = alloc.allocate(u)
                rows = res.u.tolist()
                if sink is not None:
                    sink.agents(k, ns, rows, res.saturated.tolist())
                if estimator is not None:
                    estimator._commands(ns, rows)
            else:
                self.invalid_commands += 1
            if last:
                break
            now = k * period_s
            if rows is not None:
                for j in range(n):
                    r = rows[j]
                    wd.offer(j, r[0], r[1], r[2], r[3], now)
            commands = wd.commands(now, ())
            if wd.changed:
                shadow._log_watchdog()
            plant.advance(commands)
            ref_prev = ref
            k += 1
        self.wall_s = time.perf_counter() - wall0
        self.steps = k
        return self

    @property
    def real_time_factor(self) -> float:
        return self.steps / self.rate_hz / self.wall_s if self.wall_s > 0 else float("nan")
