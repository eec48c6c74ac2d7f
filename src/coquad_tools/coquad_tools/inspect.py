"""coquad_inspect: look at a running ROS 2 graph without the ros2 command line.

    coquad_inspect nodes                          # like `ros2 node list`
    coquad_inspect topics [-t] [-v]               # like `ros2 topic list -t` / `info -v`
    coquad_inspect echo TOPIC [--once|-n N]       # like `ros2 topic echo`
    coquad_inspect hz TOPIC [--window N] [--duration S]   # like `ros2 topic hz`
    coquad_inspect services [-t]                  # like `ros2 service list -t`

Common options (before or after the subcommand): --domain-id N (else ROS_DOMAIN_ID),
--namespace NS (relative names resolve in it, listings keep to it), --timeout S (discovery),
--settle S (a listing ends when the graph has not changed for that long), --all (show hidden
nodes and topics, names starting with "_"). The inspector's own node is hidden and its own
endpoints are not counted.

Discovery is asynchronous: the tool spins its executor until the graph shows what it needs
(the topic for echo/hz, --expect NAME for listings, or a graph unchanged for --settle seconds)
or the timeout passes; it never sleeps. Exit codes: 0 ok, 1 nothing found/received in time,
2 bad usage. On a full ROS 2 install the standard `ros2` commands work on the same graph.
"""

from __future__ import annotations

import argparse
from collections import deque
import math
import sys
import time

from rclpy.executors import ExternalShutdownException
from rclpy.qos import HistoryPolicy

from coquad_ros.msgdefs import message_class
from coquad_tools.graph_view import UNKNOWN_NAME, Inspector, subscription_qos

# ---------------------------------------------------------------- message printing


def _is_msg(v) -> bool:
    return hasattr(v, "get_fields_and_field_types")


def _scalar(v) -> str:
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):   # numpy scalar
        v = v.item()
    if isinstance(v, str):
        return "''" if v == "" else (repr(v) if v.strip() != v or ":" in v or "\n" in v
                                     else v)
    if isinstance(v, bytes):    # ROS byte / uint8 array
        return str(v[0]) if len(v) == 1 else str(list(v))
    if isinstance(v, float):
        return repr(v)
    return str(v)


def to_yaml(msg, indent: int = 0) -> list[str]:
    """A message as YAML-like lines, in the layout of `ros2 topic echo`."""
    pad = "  " * indent
    lines = []
    for field in msg.get_fields_and_field_types():
        v = getattr(msg, field)
        if _is_msg(v):
            lines.append(f"{pad}{field}:")
            lines += to_yaml(v, indent + 1)
        elif isinstance(v, (list, tuple)) or (hasattr(v, "__len__") and hasattr(v, "tolist")
                                               and not isinstance(v, (str, bytes))):
            seq = list(v)
            if not seq:
                lines.append(f"{pad}{field}: []")
                continue
            lines.append(f"{pad}{field}:")
            for item in seq:
                if _is_msg(item):
                    sub = to_yaml(item, indent + 1)
                    lines.append(f"{pad}- {sub[0].lstrip()}" if sub else f"{pad}- {{}}")
                    lines += sub[1:]
                else:
                    lines.append(f"{pad}- {_scalar(item)}")
        else:
            lines.append(f"{pad}{field}: {_scalar(v)}")
    return lines


def get_field(msg, path: str):
    v = msg
    for part in path.split("."):
        if not part:
            continue
        if part.isdigit() and hasattr(v, "__getitem__") and not _is_msg(v):
            v = v[int(part)]
        else:
            v = getattr(v, part)
    return v


def format_value(v) -> str:
    if _is_msg(v):
        return "\n".join(to_yaml(v))
    if isinstance(v, (list, tuple)) or hasattr(v, "tolist"):
        return "\n".join(f"- {_scalar(x)}" for x in list(v))
    return _scalar(v)


# ---------------------------------------------------------------- subcommands


def cmd_nodes(ins: Inspector, args) -> int:
    ins.wait_settled(ins.nodes, args.timeout, args.settle, args.expect)
    names = ins.nodes()
    for n in names:
        print(n)
    if args.expect is not None and args.expect not in names:
        print(f"coquad_inspect: node {args.expect} not found within {args.timeout:g} s",
              file=sys.stderr)
        return 1
    if not names:
        print(f"coquad_inspect: no node found within {args.timeout:g} s", file=sys.stderr)
        return 1
    return 0


def _qos_text(q) -> str:
    """Offered/requested QoS of an endpoint (the graph does not carry history and depth)."""
    text = f"reliability {q.reliability.name.lower()}, durability {q.durability.name.lower()}"
    if q.history in (HistoryPolicy.KEEP_LAST, HistoryPolicy.KEEP_ALL):
        text += f", history {q.history.name.lower()} {q.depth}"
    return text + f", liveliness {q.liveliness.name.lower()}"


def cmd_topics(ins: Inspector, args) -> int:
    expect = ins.resolve(args.expect) if args.expect else None
    start = time.monotonic()
    ins.wait_settled(ins.topics, args.timeout, args.settle, expect)
    if args.verbose:
        # an endpoint can be discovered before its node's name: wait for the names too
        ins.spin_until(lambda: not any(UNKNOWN_NAME in e.node_name
                                       or UNKNOWN_NAME in e.node_namespace
                                       for t, _ in ins.topics() for eps in ins.endpoints(t)
                                       for e in eps),
                       max(args.timeout - (time.monotonic() - start), 0.0))
    topics = ins.topics()
    for name, types in topics:
        if not (args.show_types or args.verbose):
            print(name)
            continue
        pubs, subs = ins.endpoints(name)
        print(f"{name} [{', '.join(types)}]  {len(pubs)} publisher{'s' * (len(pubs) != 1)}, "
              f"{len(subs)} subscriber{'s' * (len(subs) != 1)}")
        if args.verbose:
            for kind, eps in (("publisher", pubs), ("subscriber", subs)):
                for e in eps:
                    ns = e.node_namespace.rstrip("/")
                    print(f"    {kind}: {ns}/{e.node_name}  [{e.topic_type}]  "
                          f"{_qos_text(e.qos_profile)}")
    if expect is not None and expect not in [t for t, _ in topics]:
        print(f"coquad_inspect: topic {expect} not found within {args.timeout} s",
              file=sys.stderr)
        return 1
    return 0


def cmd_services(ins: Inspector, args) -> int:
    ins.wait_settled(ins.services, args.timeout, args.settle, args.expect)
    for name, types in ins.services():
        print(f"{name} [{', '.join(types)}]" if args.show_types else name)
    return 0


def _subscribe(ins: Inspector, topic: str, timeout_s: float, callback, raw: bool,
               history: bool = True):
    """Wait for a publisher of ``topic``, import its type, subscribe; None if not in time."""
    if not ins.spin_until(lambda: ins.topic_type(topic) is not None, timeout_s):
        return None
    type_name = ins.topic_type(topic)
    cls = message_class(type_name)
    pubs, _ = ins.endpoints(topic)
    return ins.node.create_subscription(cls, topic, callback, subscription_qos(pubs, history),
                                        raw=raw)


def _subscribe_first(ins: Inspector, topic: str, timeout_s: float, callback, got_first,
                     raw: bool, history: bool = True, since: float | None = None) -> int | None:
    """Subscribe to ``topic`` (``_subscribe``) and spin until ``got_first()``: None once a
    message is in, else the exit code, its reason on stderr (2: the type cannot be loaded, 1:
    no publisher or no message in time). The first message is waited for until ``timeout_s``
    after ``since`` (a monotonic time; None: from when the subscription is made)."""
    try:
        sub = _subscribe(ins, topic, timeout_s, callback, raw=raw, history=history)
    except (ImportError, ValueError) as exc:
        print(f"coquad_inspect: cannot load the type of {topic}: {exc}", file=sys.stderr)
        return 2
    if sub is None:
        print(f"coquad_inspect: no publisher of {topic} within {timeout_s} s", file=sys.stderr)
        return 1
    left = timeout_s if since is None else max(timeout_s - (time.monotonic() - since), 0.0)
    if not ins.spin_until(got_first, left):
        print(f"coquad_inspect: no message on {topic} within {timeout_s} s", file=sys.stderr)
        return 1
    return None


def cmd_echo(ins: Inspector, args) -> int:
    topic = ins.resolve(args.topic)
    limit = 1 if args.once else args.count
    received = [0]
    start = time.monotonic()

    def on_msg(msg):
        if limit is not None and received[0] >= limit:
            return
        received[0] += 1
        if args.field:
            print(format_value(get_field(msg, args.field)))
        else:
            print("\n".join(to_yaml(msg)))
        print("---", flush=True)

    failed = _subscribe_first(ins, topic, args.timeout, on_msg, lambda: received[0] > 0,
                              raw=False, since=start)
    if failed is not None:
        return failed
    ins.spin_until(lambda: limit is not None and received[0] >= limit, math.inf)
    return 0


def interval_stats(stamps_s) -> dict | None:
    """Rate statistics of receipt times: rate_hz (1 / mean interval), min/max/std interval."""
    t = list(stamps_s)
    if len(t) < 2:
        return None
    d = [b - a for a, b in zip(t, t[1:])]
    mean = sum(d) / len(d)
    std = math.sqrt(sum((x - mean) ** 2 for x in d) / len(d))
    return {"rate_hz": 1.0 / mean if mean > 0 else math.inf, "mean_s": mean,
            "min_s": min(d), "max_s": max(d), "std_s": std, "window": len(d)}


def _print_stats(s: dict) -> None:
    print(f"average rate: {s['rate_hz']:.3f}\n"
          f"\tmin: {s['min_s']:.5f}s max: {s['max_s']:.5f}s std dev: {s['std_s']:.5f}s "
          f"window: {s['window']}", flush=True)


def cmd_hz(ins: Inspector, args) -> int:
    topic = ins.resolve(args.topic)
    stamps: deque[float] = deque(maxlen=args.window + 1)
    total = [0]
    now = time.monotonic

    def on_msg(_data):
        stamps.append(now())
        total[0] += 1

    # the measuring window starts at the first message: matching takes a moment after the
    # subscription is created, and that moment is not the topic's rate
    failed = _subscribe_first(ins, topic, args.timeout, on_msg, lambda: total[0] > 0,
                              raw=True, history=False)
    if failed is not None:
        return failed
    start = now()
    end = start + args.duration if args.duration else math.inf
    next_print = start + 1.0
    printed_at = [0]      # messages received at the last periodic print
    try:
        while ins.context.ok() and now() < end:
            ins.spin_for(min(next_print, end) - now())
            if now() >= next_print:
                next_print += 1.0
                if args.json:
                    continue
                s = interval_stats(stamps)
                if s and total[0] != printed_at[0]:
                    _print_stats(s)
                else:
                    print("no new messages", flush=True)
                printed_at[0] = total[0]
    except KeyboardInterrupt:
        pass
    s = interval_stats(stamps)
    if s is None:
        print(f"coquad_inspect: fewer than 2 messages on {topic}", file=sys.stderr)
        return 1
    s.update(topic=topic, messages=total[0])
    if args.json:
        import json
        print(json.dumps(s))
    else:
        print(f"summary {topic}: {total[0]} messages")
        _print_stats(s)
    return 0


# ---------------------------------------------------------------- CLI


def _common(parser: argparse.ArgumentParser, suppress: bool) -> None:
    d = (lambda v: argparse.SUPPRESS) if suppress else (lambda v: v)
    parser.add_argument("--domain-id", type=int, default=d(None),
                        help="ROS domain id (default: ROS_DOMAIN_ID)")
    parser.add_argument("--namespace", default=d(""), help="graph namespace, e.g. /team_a")
    parser.add_argument("--timeout", type=float, default=d(5.0),
                        help="discovery timeout [s] (default 5)")
    parser.add_argument("--settle", type=float, default=d(0.5),
                        help="listing ends once the graph is unchanged this long [s]")
    parser.add_argument("--all", action="store_true", default=d(False),
                        help="include hidden names (starting with _)")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="coquad_inspect", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog=__doc__.split("\n\n", 1)[1])
    _common(p, suppress=False)
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("nodes", help="list nodes")
    s.add_argument("--expect", help="return as soon as this node (/ns/name) is seen")
    s.set_defaults(func=cmd_nodes)
    s = sub.add_parser("topics", help="list topics")
    s.add_argument("-t", "--show-types", action="store_true",
                   help="types and publisher/subscriber counts")
    s.add_argument("-v", "--verbose", action="store_true",
                   help="also each endpoint's node and QoS")
    s.add_argument("--expect", help="return as soon as this topic is seen")
    s.set_defaults(func=cmd_topics)
    s = sub.add_parser("services", help="list services")
    s.add_argument("-t", "--show-types", action="store_true", help="with their types")
    s.add_argument("--expect", help="return as soon as this service is seen")
    s.set_defaults(func=cmd_services)
    s = sub.add_parser("echo", help="print messages of a topic")
    s.add_argument("topic")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--once", action="store_true", help="print one message and exit")
    g.add_argument("-n", "--count", type=int, help="print N messages and exit")
    s.add_argument("--field", help="print only this field (dotted path, e.g. header.stamp)")
    s.set_defaults(func=cmd_echo)
    s = sub.add_parser("hz", help="measure the rate of a topic (wall clock)")
    s.add_argument("topic")
    s.add_argument("--window", type=int, default=10000,
                   help="intervals in the statistics (default 10000)")
    s.add_argument("--duration", type=float,
                   help="measure this long [s] from the first message, then print the "
                        "summary (default: until Ctrl-C)")
    s.add_argument("--json", action="store_true", help="print only a JSON summary at the end")
    s.set_defaults(func=cmd_hz)
    for action in sub.choices.values():
        _common(action, suppress=True)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not (math.isfinite(args.timeout) and args.timeout > 0):
        parser.error(f"--timeout {args.timeout:g}: must be a finite number of seconds > 0")
    if not (math.isfinite(args.settle) and args.settle >= 0):
        parser.error(f"--settle {args.settle:g}: must be a finite number of seconds >= 0")
    duration = getattr(args, "duration", None)
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        parser.error(f"--duration {duration:g}: must be a finite number of seconds > 0")
    if getattr(args, "count", None) is not None and args.count < 1:
        parser.error("-n must be >= 1")
    if getattr(args, "window", 1) < 1:
        parser.error("--window must be >= 1")
    ins = None
    try:
        ins = Inspector(args)
        return args.func(ins, args)
    except (KeyboardInterrupt, ExternalShutdownException):
        return 0
    finally:
        if ins is not None:
            ins.close()


if __name__ == "__main__":
    sys.exit(main())
