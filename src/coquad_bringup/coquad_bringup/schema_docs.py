"""``config/coquad.yaml`` and every package README's parameter table, generated from the
schema (each parameter's one definition, ``coquad_model.schema``).

    python -m coquad_bringup.schema_docs           # rewrite what drifted
    python -m coquad_bringup.schema_docs --check   # exit 1 naming what drifted

A README's table stands between ``<!-- parameters:SECTION -->`` and ``<!-- /parameters -->``
(SECTION: ``shared``, a node name, ``px4_bridge``); the text around it is the README's own.
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys
import textwrap
from typing import Any

from coquad_bringup.schema import schemas

ROOT = Path(__file__).resolve().parents[3]
CONFIG = ROOT / "src" / "coquad_bringup" / "config" / "coquad.yaml"

#: the nodes of the parameters file, in its order, and what each section says first
NODE_NOTES = {
    "sim": "coquad_sim (src/coquad_sim/README.md). The sim runs on the wall clock "
           "(use_sim_time false) and publishes /clock.",
    "guidance": "coquad_guidance (src/coquad_guidance/README.md).",
    "controller": "coquad_control (src/coquad_control/README.md).",
    "allocator": "coquad_control (src/coquad_control/README.md).",
    "recorder": "coquad_tools (src/coquad_tools/README.md).",
    "estimator": "coquad_estimation (src/coquad_estimation/README.md): the filter's model "
                 "of the sensors; --sensing sets profile.",
    "viz": "coquad_viz (src/coquad_viz/README.md): the live view, started by --foxglove "
           "[PORT] (it sets port; --sensing sets sensing). On the wall clock (use_sim_time "
           "false): with sim time rclpy would add a /clock reader, one more delivery per step "
           "for the sim.",
}
#: the nodes on the wall clock (the others follow /clock)
WALL_CLOCK_NODES = ("sim", "viz")
READMES = {
    "shared": "coquad_model", "sim": "coquad_sim", "guidance": "coquad_guidance",
    "controller": "coquad_control", "allocator": "coquad_control",
    "estimator": "coquad_estimation", "px4_bridge": "coquad_px4", "viz": "coquad_viz",
}
END = "<!-- /parameters -->"


def shared_specs() -> tuple:
    from coquad_model.params import CONTROL_RATE, VEHICLE_PARAMETERS
    return (CONTROL_RATE, *VEHICLE_PARAMETERS)


def sections() -> dict[str, tuple]:
    """``{section: specs}``: the shared ``/**`` ones, each node's own, the PX4 bridge's."""
    from coquad_px4.config import BRIDGE_PARAMETERS
    common = {s.name for s in shared_specs()}
    out = {"shared": shared_specs()}
    for node, specs in schemas().items():
        out[node] = tuple(s for s in specs.values() if s.name not in common)
    out["px4_bridge"] = BRIDGE_PARAMETERS
    return out


def yaml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace('"', '\\"') + '"'
    if isinstance(v, float):
        r = repr(v)
        mantissa, e, exponent = r.partition("e")
        return f"{mantissa}.0{e}{exponent}" if e and "." not in mantissa else r
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(yaml_value(x) for x in v) + "]"
    return str(v)


def _limits(spec) -> str:
    parts = []
    if spec.min_value is not None or spec.max_value is not None:
        lo = "-inf" if spec.min_value is None else f"{spec.min_value:g}"
        hi = "inf" if spec.max_value is None else f"{spec.max_value:g}"
        parts.append(f"[{lo}, {hi}]")
    if spec.choices is not None:
        parts.append(" / ".join(map(str, spec.choices)))
    return "; ".join(parts)


def _comment(spec, indent: str) -> list[str]:
    extra = [x for x in (_limits(spec), "may change in flight" if spec.dynamic else "") if x]
    text = spec.description + (f" ({'; '.join(extra)})" if extra else "")
    return [f"{indent}# {line}" for line in textwrap.wrap(text, 97 - len(indent))]


def render_yaml() -> str:
    """The whole parameters file."""
    lines = ["# coquad: one ROS 2 parameters file for every node of the graph. GENERATED from",
             "# the schema (python -m coquad_bringup.schema_docs): edit a parameter where it is",
             "# defined, next to the config field it fills, not here. '/**' holds what several",
             "# nodes share; each node has its section. Units are in the names ([unit] in each",
             "# comment), frames: world NED, body FRD. Each package README has the same table.",
             "/**:", "  ros__parameters:"]
    ind = "    "
    for spec in shared_specs():
        lines += _comment(spec, ind) + [f"{ind}{spec.name}: {yaml_value(spec.default)}"]
    own = sections()
    for node, note in NODE_NOTES.items():
        lines += ["", f"/**/{node}:", "  ros__parameters:"]
        if node not in WALL_CLOCK_NODES:
            lines.append(f"{ind}use_sim_time: true")
        lines += [f"{ind}# {line}" for line in textwrap.wrap(note, 95)]
        for spec in own[node]:
            lines += _comment(spec, ind) + [f"{ind}{spec.name}: {yaml_value(spec.default)}"]
    return "\n".join(lines) + "\n"


def _cell(v: Any) -> str:
    return str(v).replace("|", "\\|")


def render_table(section: str) -> str:
    """The README table of one section (Markdown)."""
    rows = ["| name | default | unit | range / values | in flight | meaning |",
            "|---|---|---|---|---|---|"]
    for s in sections()[section]:
        rows.append(f"| `{s.name}` | `{yaml_value(s.default)}` | {s.unit or '-'} | "
                    f"{_cell(_limits(s)) or '-'} | {'yes' if s.dynamic else 'no'} | "
                    f"{_cell(s.meaning)} |")
    return "\n".join(rows)


def render_readme(text: str) -> str:
    """``text`` with each marked table regenerated."""
    out, pos = [], 0
    while (start := text.find("<!-- parameters:", pos)) >= 0:
        head_end = text.index("-->", start) + 3
        section = text[start + len("<!-- parameters:"):head_end - 3].strip()
        end = text.index(END, head_end)
        out += [text[pos:head_end], "\n", render_table(section), "\n"]
        pos = end
    return "".join(out) + text[pos:]


def targets() -> dict[Path, str]:
    """Every generated file and its wanted content."""
    want = {CONFIG: render_yaml()}
    for pkg in sorted(set(READMES.values())):
        path = ROOT / "src" / pkg / "README.md"
        want[path] = render_readme(path.read_text(encoding="utf-8"))
    return want


def drifted() -> list[Path]:
    return [p for p, text in targets().items() if p.read_text(encoding="utf-8") != text]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m coquad_bringup.schema_docs",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="only report drift (exit 1)")
    args = ap.parse_args(argv)
    stale = drifted()
    for p in stale:
        print(f"{p.relative_to(ROOT)}: {'differs from' if args.check else 'rewritten from'} "
              "the schema", file=sys.stderr if args.check else sys.stdout)
        if not args.check:
            p.write_text(targets()[p], encoding="utf-8")
    return 1 if stale and args.check else 0


if __name__ == "__main__":
    raise SystemExit(main())
