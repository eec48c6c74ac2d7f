"""The launcher's --priority, --cpus, --cpu-latency: parsing, defaults, refusals, effects.

The graph test that the launched nodes really run with them is in test_faults.py
(test_launcher_killed_takes_its_children reads every node's niceness and CPUs from /proc).
"""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys

import pytest

from coquad_bringup import cli, cpu_latency, placement
from coquad_bringup.cpu_latency import CpuLatency
from coquad_bringup.scheduling import Placement, parse_cpus, parse_priority

NODES = ("sim", "guidance", "controller", "allocator", "recorder")
ALLOWED = frozenset(os.sched_getaffinity(0))


@pytest.mark.parametrize(("text", "expected"), [
    ("nice:10", Placement(nice=10)), ("nice:-20", Placement(nice=-20)),
    ("nice:19", Placement(nice=19)), ("fifo:1", Placement(fifo=1)),
    ("fifo:99", Placement(fifo=99)),
])
def test_priority_parsed(text, expected):
    assert parse_priority(text) == expected


def test_fifo_replaces_nice_and_nice_replaces_fifo():
    assert parse_priority("fifo:50", Placement(nice=5)) == Placement(fifo=50)
    assert parse_priority("nice:5", Placement(fifo=50)) == Placement(nice=5)


@pytest.mark.parametrize(("text", "says"), [
    ("nice", "expected nice:N or fifo:P"), ("rr:5", "expected nice:N or fifo:P"),
    ("nice:x", "not an integer"), ("nice:20", "-20..19"), ("fifo:0", "1..99"),
    ("fifo:100", "1..99"),
])
def test_bad_priority_refused(text, says):
    with pytest.raises(ValueError, match=says):
        parse_priority(text)


def test_cpus_parsed():
    last = max(ALLOWED)
    assert parse_cpus("last").cpus == {last}
    assert parse_cpus("first").cpus == {min(ALLOWED)}
    assert parse_cpus(str(last)).cpus == {last}
    lo = min(ALLOWED)
    assert parse_cpus(f"{lo}-{lo}").cpus == {lo}
    if {0, 1} <= ALLOWED:
        assert parse_cpus("0-1").cpus == {0, 1} == parse_cpus("0,1").cpus


@pytest.mark.parametrize("text", ["", "x", "1-", "-1", "0,,1"])
def test_bad_cpu_list_refused(text):
    with pytest.raises(ValueError, match="CPU list"):
        parse_cpus(text)


def test_cpu_outside_the_allowed_set_refused():
    with pytest.raises(ValueError, match="may use CPUs"):
        parse_cpus(str(max(ALLOWED) + 1))


def test_defaults_put_the_recorder_out_of_the_way():
    p = placement.parse_placements([], [], NODES)
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    assert p["recorder"] == Placement(nice=10, cpus=frozenset({max(ALLOWED)}))
    for node in ("sim", "guidance", "controller", "allocator"):
        assert p[node] == Placement(nice=mine, cpus=ALLOWED)   # explicit: nothing inherited


def test_overrides_and_back_to_the_launchers_own():
    mine = os.getpriority(os.PRIO_PROCESS, 0)
    p = placement.parse_placements(
        ["controller=nice:15", "guidance=nice:12", "recorder=default"],
        ["recorder=all", "sim=last"], NODES)
    assert p["controller"] == Placement(nice=15, cpus=ALLOWED)
    assert p["guidance"] == Placement(nice=12, cpus=ALLOWED)
    assert p["recorder"] == Placement(nice=mine, cpus=ALLOWED)
    assert p["sim"].cpus == {max(ALLOWED)}


def test_fifo_preset_puts_the_critical_path_on_one_cpu():
    p = placement.parse_placements(["allocator=fifo:60"], ["controller=all"], NODES, 50)
    first = frozenset({min(ALLOWED)})
    assert p["sim"] == Placement(fifo=50, cpus=first)
    assert p["controller"] == Placement(fifo=50, cpus=ALLOWED)
    assert p["allocator"] == Placement(fifo=60, cpus=first)
    assert p["recorder"] == Placement(nice=10, cpus=frozenset({max(ALLOWED)}))
    # with the estimator on the chain: FIFO on every CPU
    p = placement.parse_placements([], ["sim=first"], (*NODES, "estimator"), 50, estimator=True)
    for node in ("estimator", "controller", "allocator"):
        assert p[node] == Placement(fifo=50, cpus=ALLOWED)
    assert p["sim"] == Placement(fifo=50, cpus=first)         # --cpus wins


def test_pin_chain_puts_the_chain_on_one_cpu_unless_told_otherwise():
    first = frozenset({min(ALLOWED)})
    p = placement.parse_placements([], ["allocator=all"], (*NODES, "estimator"), pin_chain=True)
    for node in ("sim", "estimator", "controller"):
        assert p[node].cpus == first
    assert p["allocator"].cpus == ALLOWED            # --cpus wins
    assert p["guidance"].cpus == ALLOWED             # off the chain
    assert p["recorder"].cpus == frozenset({max(ALLOWED)})
    assert placement.parse_placements([], [], NODES, 50, pin_chain=True)["sim"].fifo == 50


def test_the_launcher_places_by_the_mode_the_params_file_gives(tmp_path):
    args = cli.parse_args(["--out", str(tmp_path), "--pin-chain"])
    assert args.mode is None                         # from --params: resolved later
    assert placement.placements(args, "lockstep")["controller"].cpus == {min(ALLOWED)}
    assert placement.placements(args, "realtime")["controller"].cpus == ALLOWED
    unpinned = cli.parse_args(["--out", str(tmp_path)])
    assert placement.placements(unpinned, "lockstep")["controller"].cpus == ALLOWED


def test_the_real_time_set_up_spreads_a_chain_with_the_estimator(tmp_path):
    for sensing, cpus in (("ideal", {min(ALLOWED)}), ("odometry", ALLOWED)):
        args = cli.parse_args(["--out", str(tmp_path), "--fifo", "50", "--sensing", sensing])
        assert placement.placements(args, "realtime")["controller"].cpus == cpus, sensing


@pytest.mark.parametrize(("prio", "cpus", "says"), [
    (["planner=nice:1"], [], "--priority 'planner=nice:1': expected NODE=VALUE"),
    (["sim"], [], "--priority 'sim': expected NODE=VALUE"),
    ([], ["sim:1"], "--cpus 'sim:1': expected NODE=VALUE"),
    (["sim=nice:99"], [], "sim: 'nice:99'"),
])
def test_bad_option_names_node_and_value(prio, cpus, says):
    with pytest.raises(ValueError, match=says):
        placement.parse_placements(prio, cpus, NODES)


def test_launcher_exits_with_usage_error():
    r = subprocess.run([sys.executable, "-m", "coquad_bringup", "--priority",
                        "sim=fifo:0"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "sim: 'fifo:0': fifo must be in 1..99" in r.stderr


def test_child_runs_with_its_placement():
    """What Placement.apply sets in a child's pre-exec is what the child (and the threads it
    starts later, as DDS does) runs with."""
    p = Placement(nice=min(19, os.getpriority(os.PRIO_PROCESS, 0) + 7),
                  cpus=frozenset({max(ALLOWED)}))
    code = ("import os, threading\n"
            "out = []\n"
            "t = threading.Thread(target=lambda: out.append((os.getpriority(os.PRIO_PROCESS, 0),"
            " sorted(os.sched_getaffinity(0)))))\n"
            "t.start(); t.join()\n"
            "print(os.getpriority(os.PRIO_PROCESS, 0), sorted(os.sched_getaffinity(0)), out[0])")
    r = subprocess.run([sys.executable, "-c", code], preexec_fn=p.apply, capture_output=True,
                       text=True, timeout=30, check=True)
    cpus = [max(ALLOWED)]
    assert r.stdout.split(maxsplit=1) == [str(p.nice), f"{cpus} ({p.nice}, {cpus})\n"]


@pytest.mark.graph
def test_wall_clock_controller_and_allocator_fly(ros_domain, tmp_path):
    """use_sim_time false on the critical path: those nodes keep the wall clock and the
    mission flies as with the default (their clocks on the states' stamps)."""
    from coquad_testing.graph_run import launch
    r = launch(tmp_path / "run", ros_domain, "--duration", "2", "--no-report",
               "--set", "controller:use_sim_time=false", "--set", "allocator:use_sim_time=false")
    # 2 s: far from the goal (out of tolerance), but nothing else wrong
    assert r.code == 6 and r.verdict["status"] == "out_of_tolerance", r.output
    assert {f["kind"] for f in r.verdict["findings"]} == {"out_of_tolerance"}, r.verdict
    counts = json.loads((r.out / "record_counts.json").read_text())
    assert counts["/coquad/state"] == 501, counts          # steps 0..500: the whole mission
    assert counts["/agent_2/cmd"] >= 500, counts           # every state answered


def test_cpu_latency_request_is_written_and_held_until_released(tmp_path):
    device = tmp_path / "cpu_dma_latency"
    device.write_bytes(b"")
    req = CpuLatency(0, device=str(device))
    with req:
        assert device.read_bytes() == struct.pack("i", 0)   # a signed 32-bit value in us
        assert req.held                                     # the file stays open
    assert not req.held
    CpuLatency(None, device=str(tmp_path / "absent")).hold()   # no request: nothing opened
    with pytest.raises(ValueError, match=">= 0"):
        CpuLatency(-1)
    assert "does not exist" in cpu_latency.check_allowed(str(tmp_path / "absent"))


def test_cpu_latency_option_refused_in_one_line(capsys):
    with pytest.raises(SystemExit):
        cli.parse_args(["--cpu-latency", "-3"])
    assert "--cpu-latency -3: must be >= 0" in capsys.readouterr().err
