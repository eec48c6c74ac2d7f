"""The step protocol's reference matching, without ROS (coquad_control.reference_matcher)."""

from __future__ import annotations

import pytest

from coquad_control.reference_matcher import ReferenceMatcher


def test_state_k_uses_the_reference_of_step_k_minus_1():
    m = ReferenceMatcher()
    assert m.add_reference(0, "r0") is None
    assert m.add_reference(1, "r1") is None
    assert m.add_state(1, "x1") == ("x1", "r0")
    assert m.add_state(2, "x2") == ("x2", "r1")


def test_step_0_gets_none_and_later_steps_wait_whoever_publishes():
    m = ReferenceMatcher()
    assert m.add_state(0, "x0") == ("x0", None)       # zero thrust at once
    assert m.add_state(1, "x1") is None               # waits for r0, discovery or not
    assert m.pending == "x1"


def test_reference_0_does_not_race_state_0():
    m = ReferenceMatcher()
    m.add_reference(0, "r0")                          # computed from state 0 itself
    assert m.add_state(0, "x0") == ("x0", None)
    assert m.add_state(1, "x1") == ("x1", "r0")


def test_no_reference_source_costs_one_time_out_then_zero_thrust():
    m = ReferenceMatcher()
    assert m.add_state(1, "x1") is None
    assert m.time_out() == ("x1", None) and m.lost
    assert m.add_state(2, "x2") == ("x2", None)


def test_a_pending_state_is_released_by_its_reference():
    m = ReferenceMatcher()
    m.add_reference(0, "r0")
    assert m.add_state(2, "x2") is None                  # needs r1
    assert m.add_reference(1, "r1") == ("x2", "r1")
    assert m.pending is None and m.timeouts == 0


def test_a_newer_reference_releases_the_pending_state_with_k_minus_1_if_stored():
    m = ReferenceMatcher()
    m.add_reference(0, "r0")
    assert m.add_state(3, "x3") is None                  # needs r2
    assert m.add_reference(1, "r1") is None                     # too old
    assert m.add_reference(3, "r3") == ("x3", "r3")             # r2 lost: the newest


def test_lost_reference_uses_the_newest_when_it_is_newer():
    m = ReferenceMatcher()
    m.add_reference(5, "r5")
    assert m.add_state(5, "x5") == ("x5", "r5")          # r4 lost, r5 is newer


def test_time_out_gives_the_newest_and_counts():
    m = ReferenceMatcher()
    assert m.time_out() is None
    m.add_reference(0, "r0")
    assert m.add_state(4, "x4") is None
    assert m.time_out() == ("x4", "r0")
    assert m.timeouts == 1 and m.pending is None and m.lost
    # the source is lost: the next states take the newest at once, until a reference comes
    assert m.add_state(6, "x6") == ("x6", "r0")
    m.add_reference(6, "r6")
    assert not m.lost and m.add_state(8, "x8") is None
    with pytest.raises(RuntimeError):
        m.add_state(9, "x9")


def test_the_buffer_keeps_the_newest_references():
    m = ReferenceMatcher(buffer_size=4)
    for k in range(10):
        m.add_reference(k, f"r{k}")
    assert m.add_state(7, "x7") == ("x7", "r6")
    assert m.add_state(3, "x3") == ("x3", "r9")          # r2 dropped: the newest


def test_in_real_time_a_state_never_waits_it_takes_the_newest_reference():
    """wait=False: reference k-1 late -> the newest (k-2) at once, counted as stale; none
    yet -> None at once; its late reference then releases nothing and the next state has
    its own k-1 again."""
    m = ReferenceMatcher(wait=False)
    assert m.add_state(0, "x0") == ("x0", None)
    assert m.add_state(1, "x1") == ("x1", None) and m.stale == 1
    m.add_reference(0, "r0")
    assert m.add_state(2, "x2") == ("x2", "r0") and m.stale == 2     # r1 late: r0
    assert m.add_reference(1, "r1") is None and m.pending is None
    m.add_reference(2, "r2")
    assert m.add_state(3, "x3") == ("x3", "r2") and m.stale == 2
    assert m.timeouts == 0 and not m.lost
