"""The one executor factory of the coquad tree (nodes, tests, tools, benches), and the loop
that spins a node's executor."""

from __future__ import annotations

from collections.abc import Callable

from rclpy.context import Context
from rclpy.task import Future

EVENTS, SINGLE = "events", "single"
KINDS = (EVENTS, SINGLE)


def make_executor(context: Context | None = None, kind: str = EVENTS):
    """A new executor on ``context`` (None: rclpy's default context).

    ``kind="events"`` (default, what every node spins): the EventsExecutor, which sustains
    1 kHz message rates here where the SingleThreadedExecutor does not; spin it with ``spin``
    below (its own ``spin()`` busy-waits a whole core and never sees SIGINT). It falls back
    to the SingleThreadedExecutor on an rclpy without it. ``kind="single"``: the
    SingleThreadedExecutor, for tests and tools that want rclpy's reference executor.
    """
    if kind not in KINDS:
        raise ValueError(f"executor kind: must be one of {KINDS}, got {kind!r}")
    if kind == EVENTS:
        try:
            from rclpy.experimental import EventsExecutor
            return EventsExecutor(context=context)
        except ImportError:  # pragma: no cover - older rclpy
            pass
    from rclpy.executors import SingleThreadedExecutor
    return SingleThreadedExecutor(context=context)


#: [s] how long the executor runs between two looks at ``ok`` (a node's shutdown wakes it)
SPIN_SLICE_S = 0.5


def spin(executor, ok: Callable[[], bool], slice_s: float = SPIN_SLICE_S) -> None:
    """Run ``executor``'s callbacks while ``ok()``, in slices of ``slice_s`` [s].

    Each slice is one ``spin_until_future_complete`` on a future that never completes: the
    executor runs every callback due in the slice without returning to Python between them.
    ``spin_once`` returns after each callback, and paid that return (its locks, the GIL handed
    back and forth, the caller's loop and ``ok()``) once per message: 25 to 30 us of each
    message's 70 to 100 us on this host (bench/delivery.py, docs/performance.md). Not the
    executor's ``spin()``: the EventsExecutor's busy-waits a whole core.
    """
    never = Future()
    while ok():
        executor.spin_until_future_complete(never, timeout_sec=slice_s)
