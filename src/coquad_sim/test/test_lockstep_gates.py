"""Lockstep back-pressure (RecordGate), real-time pacing while every agent is lost
(LostPacer) and the real-time answers' latency (AnswerLatency): the pure bookkeeping of
coquad_sim.lockstep."""

import numpy as np

from coquad_sim.lockstep import AnswerLatency, LostPacer, RecordGate


def test_the_sim_runs_at_most_the_window_ahead_of_the_recorder():
    g = RecordGate(50)
    assert g.allows(49, recorder_present=True)          # nothing recorded yet: 0..49 free
    assert not g.allows(50, recorder_present=True)
    g.record(10)
    assert g.allows(60, True) and not g.allows(61, True)
    g.record(5)                                          # progress never goes back
    assert g.recorded == 10


def test_no_recorder_or_no_window_no_gate():
    assert RecordGate(50).allows(10_000, recorder_present=False)
    assert RecordGate(0).allows(10_000, recorder_present=True)


def test_lost_pacer_steps_at_real_time_from_the_loss():
    p = LostPacer(250.0)
    assert p.steps_due(100.0, 1000) == 0                # the loss starts the count
    assert p.steps_due(100.1, 1000) == 25               # 0.1 s later: 25 steps due
    assert p.steps_due(100.1, 1025) == 0                # taken
    assert p.steps_due(100.5, 1025) == 100
    p.reset()
    assert p.steps_due(200.0, 1125) == 0                # a new loss, a new count


def test_a_lost_agent_answering_the_previous_state_is_awaited_for_the_current_one():
    """Back after a loss, an agent's answers to the previous and the current state arrive
    after the sim stepped on: the current one is accepted and completes the step (counted
    as a duplicate, nobody would step on until the lockstep timeout)."""
    from coquad_sim.lockstep import Arrival, StepBarrier
    b = StepBarrier(2)
    b.begin(0)
    assert b.time_out() == (0, 1)
    b.begin(5)                       # stepped on at real time: every agent lost
    assert b.complete
    assert b.offer(0, 4) is Arrival.STALE and b.offer(1, 4) is Arrival.STALE
    assert not b.complete and b.lost == [False, False]
    assert b.offer(0, 5) is Arrival.ACCEPTED and not b.complete
    assert b.offer(1, 5) is Arrival.ACCEPTED and b.complete
    assert b.duplicate == [0, 0]


def test_the_answer_latency_percentiles_are_within_a_bin_of_the_exact_ones():
    """2000 steps answered after lognormal latencies (some past MAX_S): p50 and p99 within one
    bin above numpy's exact percentiles (the rank's sample, never below it), the maximum
    exact; a step answered by a newer step's commands is answered then."""
    rng = np.random.default_rng(7)
    lat = rng.lognormal(np.log(0.5e-3), 0.8, 2000)
    lat[::400] = 0.15                                  # beyond the last bin's edge
    a = AnswerLatency()
    assert a.percentile_s(99) == 0.0 and a.count == 0
    for k, dt in enumerate(lat):
        a.sent(k, float(k))
        a.answered(k - 1, k + dt / 2)                   # an older step: not this one
        a.answered(k, k + dt)
    lat = np.array([(k + dt) - k for k, dt in enumerate(lat)])   # as the clock rounds them
    assert a.count == 2000 and a.max_s == lat.max()
    for p in (50, 99):
        exact = np.sort(lat)[int(np.ceil(p / 100 * len(lat))) - 1]
        assert exact <= a.percentile_s(p) <= exact + AnswerLatency.BIN_S
    assert a.percentile_s(100) == lat.max()
    b = AnswerLatency()
    b.sent(0, 0.0)
    b.sent(1, 0.002)
    b.answered(1, 0.0025)                              # commands of step 1 answer step 0 too
    assert b.count == 2 and b.max_s == 0.0025


def test_a_step_never_answered_leaves_the_pending_window_without_a_latency():
    a = AnswerLatency()
    for k in range(AnswerLatency.PENDING + 10):
        a.sent(k, float(k))
    a.answered(AnswerLatency.PENDING + 9, 100.0)
    assert a.count == AnswerLatency.PENDING            # the 10 oldest were dropped unanswered
