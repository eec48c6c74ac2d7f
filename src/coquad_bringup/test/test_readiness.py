"""What the launcher waits for before the start (coquad_bringup.readiness), without a graph."""

from coquad_bringup.readiness import expected_endpoints
from coquad_ros import topics
from coquad_ros.graph import topic_specs

SPECS = {s.name: s for s in topic_specs(2)}
HOST_B = {"guidance", "controller", "allocator"}


def test_one_host_waits_for_every_endpoint_of_its_nodes():
    state = SPECS[topics.STATE]
    assert expected_endpoints(state, set(state.publishers) | set(state.subscribers), False) \
        == (len(state.publishers), len(state.subscribers))


def test_distributed_waits_for_the_recorder_of_another_host():
    # host B runs no recorder; host A's recorder must have subscribed before the start, or it
    # misses the first steps of everything it records
    cmd = SPECS[topics.agent_command(1)]
    assert "recorder" in cmd.subscribers
    assert expected_endpoints(cmd, HOST_B, True) == (1, len(cmd.subscribers))
    # --without recorder beside --only: no host records
    assert expected_endpoints(cmd, HOST_B, True, frozenset({"recorder"})) == (
        1, len(cmd.subscribers) - 1)
    # a node this host runs is waited for even if named in --without by mistake
    assert expected_endpoints(cmd, HOST_B | {"recorder"}, True, frozenset({"recorder"})) == (
        1, len(cmd.subscribers))


def test_the_progress_line_shows_the_plants_position_against_the_set_point():
    """The sim's odometry (true position, ENU) against the guidance's set-point (NED)."""
    import argparse

    from coquad_bringup.monitor import progress_line

    mon = argparse.Namespace(position_ned_m=(3.0, 4.0, -2.0), setpoint=(0.0, 0.0, -2.0),
                             sim_time_s=lambda: 1.0)
    line = progress_line(mon, 0.0, 0.0)
    assert "pos N    3.00 E    4.00 alt  2.00 m" in line, line
    assert "|error| to the set-point   5.00 m" in line, line
    mon.position_ned_m = None
    assert "no position yet" in progress_line(mon, 0.0, 0.0)


def test_the_allocator_is_not_waited_for_on_the_state():
    """The allocator reads the state for its residual detector only (faults.detect): an
    optional reader, which the start does not wait for; nor for a replacement of it."""
    state = SPECS[topics.STATE]
    assert state.optional_subscribers == ("allocator",)
    every = {"sim", "guidance", "controller", "allocator", "recorder"}
    assert expected_endpoints(state, every, False) == (1, 3)
    assert expected_endpoints(state, every - {"allocator"}, False) == (1, 3)
