"""The one executor factory of the coquad tree (nodes, tests, tools, benches)."""

from __future__ import annotations

from rclpy.context import Context

EVENTS, SINGLE = "events", "single"
KINDS = (EVENTS, SINGLE)


def make_executor(context: Context | None = None, kind: str = EVENTS):
    """A new executor on ``context`` (None: rclpy's default context).

    ``kind="events"`` (default, what every node spins): the EventsExecutor, which sustains
    1 kHz message rates here where the SingleThreadedExecutor does not; spin it with
    ``spin_once`` (its ``spin()`` busy-waits a whole core and never sees SIGINT). It falls back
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
