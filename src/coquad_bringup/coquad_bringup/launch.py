#!/usr/bin/env python3
"""Launch the coquad graph: every node its own process, a flight record, a mission report.

    coquad_launch.py --scenario setpoint --controller tlqr --mode lockstep --out runs/demo

The launcher starts the nodes (sim, guidance, controller, allocator, recorder) with one
parameters file, waits until every expected publisher and subscriber of the contract
(docs/interfaces.md) is discovered, starts the mission (``coquad/start``), shows progress,
and stops everything at the end or on Ctrl-C: SIGINT, then SIGTERM, then SIGKILL. Children
die with the launcher even when it is killed (PR_SET_PDEATHSIG). If a node dies, the
launcher names it, keeps its log, lets the others run ``--death-grace`` s more if in flight
(the sim's failsafe acts) and exits non-zero. Then it writes the report.

Exit codes: 0 mission flown; 1 bad usage or setup; 2 graph never connected (or lost);
3 a node died; 4 interrupted; 5 the report failed.
"""

from __future__ import annotations

import sys

from coquad_bringup.cli import parse_args
from coquad_bringup.flight import compare, fly


def main(argv: list[str] | None = None) -> int:
    request = parse_args(sys.argv[1:] if argv is None else argv)
    return compare(request) if request.compare else fly(request)


if __name__ == "__main__":
    sys.exit(main())
