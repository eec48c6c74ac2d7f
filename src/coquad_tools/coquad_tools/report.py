"""coquad flight report: metrics, report.md and the paper's figures from a run directory.

    coquad_report DIR                       # DIR/run.mcap (+ DIR/run.json if present)
    coquad_report --compare DIR_A DIR_B [--labels tlqr pd] [--out OUTDIR]

A record cut short (the recorder or the launcher killed) is first repaired in place
(``coquad_tools.record_repair``), so that other readers open it too. Writes DIR/metrics.json,
DIR/report.md and PNG figures into DIR, prints a compact metrics
table (markdown) and the figure paths. With --compare, overlays the runs in OUTDIR
(compare_*.png, compare.md, compare.json; default OUTDIR: DIR_A/../compare) and writes each
run's own report too. The metric definitions are in coquad_tools/metrics.py and at the end of
every report.md. Needs no ROS installation: the record is decoded from its ros2msg schemas.

Exit codes: 0 report written, 2 bad usage or no usable record.
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys

from coquad_tools import metrics as mx
from coquad_tools.analysis import SCENARIOS, Options
from coquad_tools.recording import MCAP_NAME, RecordError
from coquad_tools.reporting import compare_runs, compare_table, metrics_table, report_run


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="coquad_report",
                                description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dir", nargs="?", type=Path, help="run directory holding run.mcap")
    p.add_argument("--compare", nargs="+", type=Path, metavar="DIR",
                   help="run directories to overlay (DIR, if given, comes first)")
    p.add_argument("--labels", nargs="+", help="one label per compared run (default: the "
                   "controller from run.json, else the directory name)")
    p.add_argument("--out", type=Path, help="output directory of --compare")
    p.add_argument("--no-figures", action="store_true", help="metrics and report.md only")
    p.add_argument("--scenario", choices=SCENARIOS,
                   help="override the scenario of run.json (or the inferred one)")
    p.add_argument("--band-pct", type=float, default=100 * mx.BAND_FRAC,
                   help="settling band, %% of the step (default %(default)g)")
    p.add_argument("--band-min", type=float, default=mx.BAND_MIN_M,
                   help="settling band floor [m] (default %(default)g)")
    p.add_argument("--join-radial", type=float, default=mx.JOIN_RADIAL_M,
                   help="circle: radial error [m] below which it has joined (default "
                        "%(default)g)")
    p.add_argument("--arrival-radius", type=float, default=mx.ARRIVAL_RADIUS_M,
                   help="waypoints: arrival distance [m] (default %(default)g)")
    p.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    return p


def repair_record(directory: Path, warn) -> None:
    """Make ``directory``'s run.mcap complete if it lost its end; it is read either way."""
    from coquad_tools.record_repair import NotMcapError, is_complete, repair
    path = directory / MCAP_NAME if directory.is_dir() else directory
    if not path.is_file() or is_complete(path):
        return
    try:
        r = repair(path)
    except (NotMcapError, OSError) as exc:
        warn(f"{path}: incomplete and not repaired ({exc}); reading what it holds")
        return
    warn(f"{path}: the record had no summary ({r.error}): repaired, {r.messages} messages "
         "kept")


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        opts = Options(band_frac=args.band_pct / 100.0, band_min_m=args.band_min,
                       join_radial_m=args.join_radial, arrival_radius_m=args.arrival_radius,
                       scenario=args.scenario)
    except ValueError as exc:
        parser.error(str(exc))
    say = (lambda *a: None) if args.quiet else print

    def warn(text: str) -> None:
        print(f"coquad_report: {text}", file=sys.stderr)
    try:
        if args.compare:
            dirs = ([args.dir] if args.dir else []) + list(args.compare)
            for d in dirs:
                repair_record(d, warn)
            if len(dirs) < 2:
                parser.error("--compare needs at least two run directories")
            out = args.out or dirs[0].resolve().parent / "compare"
            result = compare_runs(dirs, out, args.labels, opts, not args.no_figures)
            say(compare_table(result))
            say("")
            say(f"comparison: {out / 'compare.md'}")
            for lab in result["labels"]:
                say(f"report ({lab}): {Path(result['runs'][lab]['directory']) / 'report.md'}")
            for fig in result["figures"]:
                say(f"figure: {fig}")
            return 0
        if args.dir is None:
            parser.error("give a run directory, or --compare DIR_A DIR_B")
        repair_record(args.dir, warn)
        m, figs = report_run(args.dir, opts, not args.no_figures)
    except RecordError as exc:
        print(f"coquad_report: {exc}", file=sys.stderr)
        return 2
    say(metrics_table(m))
    say("")
    for w in m["warnings"]:
        say(f"warning: {w}")
    say(f"metrics: {Path(m['run']['directory']) / 'metrics.json'}")
    say(f"report: {Path(m['run']['directory']) / 'report.md'}")
    for fig in figs:
        say(f"figure: {fig}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
