"""Fly one case in-process, with the launcher's own arguments: the run directory the launcher
writes, without DDS (lockstep only). Exit code: the verdict's, as the launcher's.

    python -m coquad_campaign.fly --controller pd --set sim:seed=7 --out runs/case
"""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:
    from coquad_bringup.cli import parse_args
    from coquad_campaign.case import fly
    argv = list(sys.argv[1:] if argv is None else argv)
    request = parse_args(argv)       # the launcher's checks and --help
    rest, skip = [], False
    for a in argv:                   # --out is fly's, the rest the case's
        if skip:
            skip = False
        elif a == "--out":
            skip = True
        elif not a.startswith("--out="):
            rest.append(a)
    r = fly(rest, request.out, figures=request.figures)
    print(f"[coquad_campaign.fly] {r['summary']} -> {request.out} "
          f"(flight {r['flight_wall_s']:.2f} s wall for {r['steps']} steps)")
    return int(r["exit_code"])


if __name__ == "__main__":
    sys.exit(main())
