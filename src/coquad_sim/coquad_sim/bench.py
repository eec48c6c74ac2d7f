"""Cost of one control step of the plant (and, with ``--node``, of the sim core's whole step).

    python -m coquad_sim.bench            # plant core: 4 RK4 substeps at 250 Hz / 1 kHz
    python -m coquad_sim.bench --node     # + the sim core's whole step (watchdog, observation)

Prints median and 95th percentile per control step in microseconds. Not a test: timings
depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from coquad_model.model import VehicleModel
from coquad_model.vehicle import QuadrotorSpec, VehicleDescription
from coquad_sim.config import PlantConfig
from coquad_sim.plant import Plant
from coquad_sim.watchdog import hover_commands


def _percentiles(samples_s: list[float]) -> str:
    a = np.array(samples_s) * 1e6
    return f"median {np.median(a):7.1f} us   p95 {np.percentile(a, 95):7.1f} us"


def bench_plant(n_steps: int, lag_s: float) -> list[float]:
    model = VehicleModel.from_description(VehicleDescription(
        quad=QuadrotorSpec(motor_time_constant_s=lag_s)))
    plant = Plant(model, PlantConfig(initial_position_ned_m=(0.0, 0.0, -1e6)))   # never lands
    u = hover_commands(model)
    u[:, 1] = 0.01
    out = []
    for _ in range(n_steps):
        t = time.perf_counter()
        plant.advance(u)
        plant.observed_state()
        out.append(time.perf_counter() - t)
    return out


def bench_core(n_steps: int) -> list[float]:
    """The sim's whole step as its node drives it: ``SimCore.offer`` for each agent, ``apply``,
    ``advance`` (the plant, the watchdog, the observation), without DDS."""
    from coquad_sim.config import SIM_NODE_PARAMETERS
    from coquad_sim.core import SimCore

    values = {s.name: s.default for s in SIM_NODE_PARAMETERS}
    values["initial_position_ned_m"] = [0.0, 0.0, -1e6]      # never lands
    core = SimCore(values)
    u = hover_commands(core.model)
    core.start(0.0)
    out = []
    for _ in range(n_steps):
        t = time.perf_counter()
        now = core.sim_time_s
        for j, row in enumerate(u):
            core.offer(j, row[0], row[1], row[2], row[3], now)
        core.apply(now)
        core.advance()
        out.append(time.perf_counter() - t)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000)
    parser.add_argument("--node", action="store_true")
    args = parser.parse_args()
    print(f"plant, no motor lag   ({args.steps} steps): "
          f"{_percentiles(bench_plant(args.steps, 0.0))}")
    print(f"plant, motor lag 20ms ({args.steps} steps): "
          f"{_percentiles(bench_plant(args.steps, 0.02))}")
    if args.node:
        print(f"sim core step         ({args.steps} steps): "
              f"{_percentiles(bench_core(args.steps))}")


if __name__ == "__main__":
    main()
