"""Cost of one control step of the plant core (and, with ``--node``, of the node's step path).

    python -m coquad_sim.bench            # plant core: 4 RK4 substeps at 250 Hz / 1 kHz
    python -m coquad_sim.bench --node     # + the sim node's advance-and-publish (no subscriber)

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


def bench_node(n_steps: int) -> list[float]:
    import rclpy
    from rclpy.context import Context
    from rclpy.parameter import Parameter

    from coquad_sim.sim_node import SimNode

    ctx = Context()
    rclpy.init(context=ctx)
    node = SimNode(context=ctx, parameter_overrides=[
        Parameter("initial_position_ned_m", value=[0.0, 0.0, -1e6])])   # never lands
    try:
        node._start()
        out = []
        for _ in range(n_steps):
            t = time.perf_counter()
            node._advance(())
            out.append(time.perf_counter() - t)
        return out
    finally:
        node.destroy_node()
        ctx.try_shutdown()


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
        print(f"node advance+publish  ({args.steps} steps): "
              f"{_percentiles(bench_node(args.steps))}")


if __name__ == "__main__":
    main()
