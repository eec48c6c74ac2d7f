"""Fly a mission in-process from a test: the launcher's arguments, no ROS graph.

``fly(out, *args)`` is ``graph_run.launch`` without processes or DDS: the same launcher
arguments make the launcher's ``Plan``, whose node parameters the in-process runner
(``coquad_campaign.runner.Flight``, bit-identical to the lockstep graph) flies, and the run
directory holds what the launcher writes (run.mcap, run.json, launch_params.yaml,
metrics.json). For tests whose point is the control law, the estimator, the wind or a mission;
what only a graph shows (topics, processes, the step protocol across DDS) stays with
``graph_run``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from coquad_testing.graph_run import LaunchResult


@dataclass
class FlownResult(LaunchResult):
    """A launcher's result, and ``flight``: the flight as ``coquad_tools.recording.read_run``
    reads it from run.mcap (a ``recording.Flight``), from memory."""

    flight: object = None


def fly(out: Path, *args: str, record: bool = True) -> FlownResult:
    """Fly the launcher arguments ``args`` in-process into ``out``; the result reads like the
    launcher's (``code`` is the verdict's exit code, ``output`` its summary). ``record``:
    write run.mcap (the metrics and ``flight`` are made from the flight in memory either
    way: a test that reads the flight's rows needs no run.mcap)."""
    from coquad_campaign.case import fly_with_rows

    result, flight = fly_with_rows(list(args), Path(out), record=record)
    return FlownResult(result["exit_code"], result["summary"], Path(out), flight)


def node_parameters(*args: str) -> dict:
    """Each node's effective parameters for the launcher arguments ``args`` (the launcher's
    ``Plan.node_parameters``), for a test that flies ``coquad_campaign.runner.Flight``
    itself."""
    from coquad_campaign.case import plan_of

    plan = plan_of([*args, "--out", "unused"])
    return plan.node_parameters
