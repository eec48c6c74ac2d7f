"""The record's progress as a pure core (``coquad_tools.record_progress``): the slowest live
per-step topic, a block's report however far one batch moved it, and the writers that stop
holding it back (silent, or far behind and silent a moment)."""

from __future__ import annotations

from coquad_tools.record_progress import (
    BEHIND_SILENT_S,
    BEHIND_STEPS,
    PROGRESS_EVERY_STEPS,
    SILENT_TOPIC_S,
    ProgressTracker,
)

STATE, REF, CMD = "/coquad/state", "/coquad/reference", "/agent_1/cmd"


def test_the_progress_is_the_slowest_topic_and_a_block_is_reported_once():
    p = ProgressTracker()
    assert not p.update(0.0) and p.recorded_step == -1       # nothing written yet
    p.reached(STATE, 12, 0.0)
    p.reached(REF, 11, 0.0)
    assert p.update(0.0) and p.recorded_step == 11            # entered the block 10..19
    assert p.reported() == 11 and not p.due(0.0)
    p.reached(STATE, 16, 0.01)
    p.reached(REF, 15, 0.01)
    assert not p.update(0.01) and p.recorded_step == 15       # same block: the timer's
    assert p.due(0.01) and p.reported() == 15
    p.reached(REF, 2 * PROGRESS_EVERY_STEPS + 3, 0.02)        # one batch over 20
    p.reached(STATE, 2 * PROGRESS_EVERY_STEPS + 4, 0.02)
    assert p.update(0.02) and p.recorded_step == 23
    assert not p.update(0.02)                                 # nothing moved since


def test_a_silent_topic_stops_holding_the_progress_back():
    p = ProgressTracker()
    p.reached(STATE, 5, 0.0)
    p.reached(CMD, 4, 0.0)                 # its writer dies here, a step behind
    p.reached(STATE, 6, 1.0)
    p.update(1.0)
    assert p.recorded_step == 4
    p.due(SILENT_TOPIC_S - 0.01)
    assert p.recorded_step == 4            # not silent long enough yet
    p.due(SILENT_TOPIC_S + 0.01)           # on the timer, once it is silent long enough
    assert p.recorded_step == 6


def test_a_topic_far_behind_is_released_sooner():
    p = ProgressTracker()
    p.reached(CMD, 3, 0.0)
    p.reached(STATE, 3 + BEHIND_STEPS + 1, 0.0)
    p.update(0.0)
    assert p.recorded_step == 3
    p.due(BEHIND_SILENT_S / 2)
    assert p.recorded_step == 3            # a busy recorder's live topic still delivers
    p.due(BEHIND_SILENT_S + 0.01)
    assert p.recorded_step == 3 + BEHIND_STEPS + 1


def test_every_topic_silent_reports_what_is_written():
    p = ProgressTracker()
    p.reached(STATE, 30, 0.0)
    p.reached(CMD, 29, 0.0)
    p.due(SILENT_TOPIC_S + 1.0)
    assert p.recorded_step == 30


def test_the_sims_record_window_leaves_the_writers_history_room():
    """In lockstep the sim runs at most its record window ahead of the progress, and a topic
    released as far behind lags it by BEHIND_STEPS more: within the writers' history, the
    recorder still gets every sample (DDS resends it)."""
    from coquad_model.schema import field_specs
    from coquad_ros import qos
    from coquad_sim.config import NodeConfig

    (window,) = [s for name, s in field_specs(NodeConfig) if name == "record_window_steps"]
    assert window.max_value + BEHIND_STEPS <= min(qos.CONTROL.depth, qos.TELEMETRY.depth)
