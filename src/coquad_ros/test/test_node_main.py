"""coquad_ros.node_main.run_node: a node spun until its context shuts down, its start-up's
objects frozen out of the garbage collector's full collections."""

import gc

import rclpy
from rclpy.node import Node

from coquad_ros.node_main import run_node


def test_a_node_spins_with_its_start_up_frozen_and_stops_at_shutdown(ros_domain):
    seen = {}

    class Probe(Node):
        def __init__(self) -> None:
            super().__init__("node_main_probe")
            self.ticks = 0
            self.create_timer(0.01, self._tick)

        def _tick(self) -> None:
            self.ticks += 1
            if self.ticks == 3:
                # what the node's start-up made is out of the collector's reach while it flies
                seen["frozen"] = gc.get_freeze_count()
                # (get_objects: the collected generations, not the frozen ones)
                seen["probe_frozen"] = all(o is not self for o in gc.get_objects())
                rclpy.shutdown()

    try:
        assert run_node(Probe, ["probe"]) == 0
        assert seen["frozen"] > 1000 and seen["probe_frozen"], seen
    finally:
        gc.unfreeze()
