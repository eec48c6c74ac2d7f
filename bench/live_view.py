#!/usr/bin/env python3
"""Lockstep RTF with the live view (``--foxglove``) off and on, side by side: alternating
runs of the set-point mission, the view with no client, with a client that reads every
channel (as Foxglove does), and with a client that subscribes to every channel and never
reads (stalled: the server drops its messages), each round in a rotated order. Prints the
medians, the paired ratios to the run without the view, the record check (lossless) and the
view's CPU per step.

    python bench/live_view.py --agents 2 --repeat 3 --duration 10 --domain-id 126
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
import socket
import statistics
import threading
import time

import common
from graph_rtf import run_graph

from coquad_viz.channels_ros import channel_table

SUBPROTOCOL = "foxglove.sdk.v1"
CASES = ("off", "on", "reader", "stalled")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Client(threading.Thread):
    """A protocol client of ``ws://127.0.0.1:port`` that subscribes to every channel once
    the server is up and then reads everything (``read``) or nothing."""

    def __init__(self, port: int, n_agents: int, read: bool) -> None:
        super().__init__(daemon=True)
        self.port, self.n_channels, self.read = port, len(channel_table(n_agents)), read
        self.stop, self.frames = threading.Event(), 0

    def run(self) -> None:
        from websockets.sync.client import connect
        while not self.stop.is_set():
            try:
                ws = connect(f"ws://127.0.0.1:{self.port}", subprotocols=[SUBPROTOCOL],
                             max_size=None, max_queue=1 if not self.read else 16,
                             ping_interval=None)   # a stalled client answers no ping
                break
            except OSError:
                time.sleep(0.1)       # a bench polls: the view is not up yet
        else:
            return
        with ws:
            self._serve(ws)

    def _serve(self, ws) -> None:
        channels = {}
        while len(channels) < self.n_channels:
            m = json.loads(ws.recv())
            if m["op"] == "advertise":
                channels.update({c["topic"]: c["id"] for c in m["channels"]})
        ws.send(json.dumps({"op": "subscribe", "subscriptions": [
            {"id": i, "channelId": c} for i, c in enumerate(channels.values())]}))
        while not self.stop.is_set():
            if not self.read:
                self.stop.wait()
                break
            try:
                ws.recv(timeout=0.5)
                self.frames += 1
            except TimeoutError:
                pass
            except Exception:  # noqa: BLE001 - the view stopped with the graph
                break


def fly(case: str, n: int, a, r: int) -> dict:
    port = free_port()
    extra = [] if case == "off" else ["--foxglove", str(port)]
    client = None
    if case in ("reader", "stalled"):
        client = Client(port, n, case == "reader")
        client.start()
    try:
        try:
            g = run_graph(n, a.duration, a.domain_id, a.out / f"{case}{r}", extra)
        except FileNotFoundError as exc:     # no record_counts.json: the recorder failed
            g = {"rc": None, "rtf": float("nan"), "lossless": False, "loss": str(exc),
                 "cpu_ms_per_step": {}}
    finally:
        if client is not None:
            client.stop.set()
            client.join(10)
    g["frames"] = client.frames if client is not None else 0
    return g


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--agents", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--domain-id", type=int, default=126)
    ap.add_argument("--out", type=Path, default=Path("/tmp/bench-live-view"))
    ap.add_argument("--json", type=Path, help="write the results here")
    a = ap.parse_args()
    runs: dict[str, list[dict]] = {c: [] for c in CASES}
    for r in range(a.repeat):
        # each round in another order: a host whose load drifts favours no case
        for case in CASES[r % len(CASES):] + CASES[:r % len(CASES)]:
            g = fly(case, a.agents, a, r)
            runs[case].append(g)
            print(f"  run {r + 1} {case:8s} RTF {g['rtf']:.2f}  record {g['loss']}"
                  + (f"  frames read {g['frames']}" if case == "reader" else ""), flush=True)
    off = [g["rtf"] for g in runs["off"]]
    print(f"\nlockstep RTF, set-point mission, {a.agents} agents, {a.duration:g} s at 250 Hz, "
          f"{a.repeat} alternating rounds (a shared, noisy host)")
    rows = []
    for case in CASES:
        rtf = [g["rtf"] for g in runs[case]]
        paired = [x / o for x, o in zip(rtf, off)]
        viz = [g["cpu_ms_per_step"].get("viz", 0.0) for g in runs[case]]
        rows.append([case, f"{statistics.median(rtf):.2f}",
                     " / ".join(f"{x:.2f}" for x in rtf), f"{statistics.median(paired):.3f}",
                     f"{statistics.median(viz):.3f}",
                     "yes" if all(g["lossless"] for g in runs[case]) else "NO"])
    common.table(["view", "RTF (median)", "runs", "RTF / off (median paired)",
                  "viz CPU ms/step", "lossless"], rows, align="lrrrrc")
    if a.json:
        a.json.write_text(json.dumps(runs, indent=1, default=str))


if __name__ == "__main__":
    main()
