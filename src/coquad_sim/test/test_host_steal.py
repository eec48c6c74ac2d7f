"""What the host took from the sim's CPUs in real time (``coquad_sim.host_steal``): the steal
of /proc/stat over the CPUs the sim may run on, from the step timer's start."""

from __future__ import annotations

import os

from coquad_sim.host_steal import HostSteal, read_steal_ms

STAT = """cpu  100 0 50 1000 0 0 0 30 0 0
cpu0 50 0 25 500 0 0 0 10 0 0
cpu1 50 0 25 500 0 0 0 20 0 0
intr 12345
"""


def test_the_steal_column_per_cpu_in_milliseconds(tmp_path):
    stat = tmp_path / "stat"
    stat.write_text(STAT)
    tick_ms = 1000.0 / os.sysconf("SC_CLK_TCK")
    assert read_steal_ms(stat) == {0: 10 * tick_ms, 1: 20 * tick_ms}   # not the "cpu" total
    assert read_steal_ms(tmp_path / "none") == {}


def test_steal_since_the_start_over_the_sims_cpus_only():
    readings = iter([{0: 100.0, 1: 500.0}, {0: 200.0, 1: 900.0}, {0: 230.0, 1: 900.0}])
    steal = HostSteal({0}, read=lambda: next(readings))
    assert steal.taken_ms() is None                 # before the step timer starts
    steal.begin()
    assert steal.taken_ms() == 100.0                # CPU 1's 400 ms are not the sim's
    assert steal.taken_ms() == 130.0


def test_not_reported_where_the_host_says_nothing():
    assert HostSteal({0, 1}, read=dict).taken_ms() is None
    steal = HostSteal({3}, read=lambda: {0: 1.0})   # a CPU the file does not list
    steal.begin()
    assert steal.taken_ms() is None


def test_the_cpus_are_the_process_own_when_the_timer_starts():
    """A launcher may place the sim after its start: its CPUs are read at ``begin``."""
    readings = {c: 0.0 for c in range(64)}
    steal = HostSteal(read=lambda: readings)
    assert steal.cpus is None
    steal.begin()
    assert steal.cpus == frozenset(os.sched_getaffinity(0))


def test_the_count_stops_when_the_flight_ends():
    """A finished sim keeps publishing its status: the steal after the flight is not its."""
    steal_ms = {0: 0.0}
    steal = HostSteal({0}, read=lambda: dict(steal_ms))
    steal.begin()
    steal_ms[0] = 100.0
    steal.end()
    steal_ms[0] = 900.0
    assert steal.taken_ms() == 100.0
