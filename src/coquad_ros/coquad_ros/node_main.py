"""The entry-point idiom every coquad node uses (principle 7)."""

from __future__ import annotations

from collections.abc import Callable
import gc
import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from coquad_model.vehicle import VehicleConfigError
from coquad_ros.executors import make_executor

# make_executor: kept here for existing importers
__all__ = ["configure_or_destroy", "log_events", "make_executor", "node_main", "run_node",
           "settle_garbage_collector"]


def run_node(make_node: Callable[[], Node], args: list[str] | None = None) -> int:
    """Init rclpy, build the node, spin it until shutdown; return a process exit code.

    A configuration error (invalid parameter) is reported in one line naming the parameter
    and exits with code 2 instead of a traceback. Spins ``coquad_ros.executors.make_executor()``
    (the EventsExecutor) in a ``spin_once`` loop, the start-up's objects frozen out of the
    garbage collector's reach (``settle_garbage_collector``).
    """
    rclpy.init(args=args if args is not None else sys.argv)
    node = None
    code = 0
    try:
        node = make_node()
        executor = make_executor()
        executor.add_node(node)
        settle_garbage_collector()
        while node.context.ok():
            executor.spin_once(timeout_sec=0.5)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (VehicleConfigError, ValueError) as exc:
        print(f"[FATAL] {exc}", file=sys.stderr, flush=True)
        code = 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code


def settle_garbage_collector() -> None:
    """Collect, then freeze what the start-up made (modules, the node, its cores): Python's
    full collections then look only at what the flight allocates. Unfrozen, the sim node's
    ~46 000 objects make each full collection 17 to 22 ms here (after the freeze: 0.01 ms),
    eight to eleven control periods at 500 Hz (Python's ``gc.freeze``: "move them to a
    permanent generation and ignore them in all the future collections")."""
    gc.collect()
    gc.freeze()


def node_main(make_node: Callable[[], Node]) -> Callable[[list[str] | None], int]:
    """A node module's ``main(args=None)`` (its console entry point): ``run_node(make_node)``."""
    def main(args: list[str] | None = None) -> int:
        return run_node(make_node, args)
    return main


def log_events(logger, events, throttle_s: float | None = None) -> None:
    """Log a core's ``coquad_model.status.Event`` values at their levels (at most one line per
    ``throttle_s`` for each event's call site and level, when given)."""
    kw = {} if throttle_s is None else {"throttle_duration_sec": throttle_s}
    # one call site per level: rclpy refuses a call site whose severity changes between calls
    for e in events:
        if e.level == "error":
            logger.error(e.text, **kw)
        elif e.level == "warning":
            logger.warning(e.text, **kw)
        elif e.level == "info":
            logger.info(e.text, **kw)
        else:
            logger.debug(e.text, **kw)


def configure_or_destroy(node: Node, configure: Callable[[], None]) -> None:
    """Run a node's ``configure`` (declarations, publishers, ...); if it raises, destroy the
    half-built node before re-raising, so that a refused configuration leaks no entity."""
    try:
        configure()
    except Exception:
        node.destroy_node()
        raise
