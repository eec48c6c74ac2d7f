"""The launcher's death grace is flown by the plant, not only waited on the wall.

A node killed with SIGKILL while its Fast DDS shared-memory listener held its port's
interprocess mutex leaves that mutex locked: each send of the sim to the dead node's port
then blocks 1 s (Fast DDS's boost lock timeout) until the port is given up, and the sim's
executor is held in its publish for 1-3 s. Its real-time pace (``LostPacer``, anchored at the
loss) catches the steps up afterwards; a grace of wall time alone stopped the graph before
it had, and the record had a fraction of the grace in failsafe.
"""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from coquad_bringup import flight


class Clock:
    def __init__(self) -> None:
        self.t = 1000.0

    def monotonic(self) -> float:
        return self.t


class FrozenThenCatchingUpSim:
    """The launcher's view of a sim held ``frozen_s`` of wall in a send after the death, then
    catching the held steps up (the pacer owes them) at ``catch_up`` times real time, as the
    sim does (61 steps in 0.17 s were seen: the record window's pace)."""

    def __init__(self, clock: Clock, frozen_s: float, sim_t: float = 3.5,
                 catch_up: float = 1.4) -> None:
        self.clock, self.frozen_s, self.catch_up = clock, frozen_s, catch_up
        self.wall0, self.sim0 = clock.t, sim_t
        self.flown_s = 0.0

    def sim_time_s(self) -> float:
        return self.sim0 + self.flown_s

    def spin_once(self, timeout_s: float) -> None:
        self.clock.t += timeout_s
        since = self.clock.t - self.wall0
        if since > self.frozen_s:
            self.flown_s = min(since, self.flown_s + self.catch_up * timeout_s)

    def finished(self, duration_s: float) -> bool:
        return False

    def failsafe_changes(self) -> list[str]:
        return []

    def event_answers(self) -> list[str]:
        return []


class Alive:
    def poll(self):
        return None


@pytest.fixture
def clock(monkeypatch):
    c = Clock()
    monkeypatch.setattr(flight.time, "monotonic", c.monotonic)
    monkeypatch.setattr(flight, "say", lambda text: None)
    return c


def grace_flown(clock: Clock, frozen_s: float, grace_s: float = 3.0) -> float:
    sim = FrozenThenCatchingUpSim(clock, frozen_s)
    request = SimpleNamespace(death_grace_s=grace_s)
    plan = SimpleNamespace(duration_s=30.0)
    flight.keep_for_grace(request, plan, sim, [Alive()], {"flag": False})
    return sim.flown_s


def test_a_sim_held_2_s_in_a_send_still_flies_the_whole_grace(clock):
    # two sends blocked 1 s each: the death notice handled 2 s late
    assert grace_flown(clock, frozen_s=2.0) >= 3.0


def test_a_sim_held_for_the_whole_grace_flies_it_afterwards(clock):
    # held past the grace's wall time: one step after the notice, then nothing for 3.5 s
    assert grace_flown(clock, frozen_s=3.5) >= 3.0


def test_a_sim_that_never_flies_again_ends_the_grace_at_the_cap(clock):
    wall0 = clock.t
    assert grace_flown(clock, frozen_s=1.0e9) == 0.0
    assert clock.t - wall0 == pytest.approx(3.0 + flight.GRACE_CATCH_UP_MAX_S, abs=0.11)


def test_a_sim_flying_at_real_time_ends_the_grace_on_the_wall(clock):
    wall0 = clock.t
    assert grace_flown(clock, frozen_s=0.0) >= 3.0
    assert clock.t - wall0 == pytest.approx(3.0, abs=0.11)
