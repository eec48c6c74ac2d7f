"""The offboard sequencer and the PX4 stand-in commander, talking to each other (pure).

Times are explicit (no sleeps): ``wall`` for PX4's answers, ``node`` for the command
watchdog. The constants repeated in coquad_px4.offboard are checked against px4_msgs.
"""

from __future__ import annotations

import pytest

from coquad_px4 import offboard as ob
from coquad_px4 import topics as px4_topics
from coquad_px4.offboard import OffboardSequencer, Phase, SequencerConfig
from coquad_px4.releases import LINES, RELEASES
from coquad_testing.px4_commander import StandInCommander


@pytest.mark.parametrize("line", LINES)
def test_constants_are_those_of_every_lines_px4_msgs(line):
    px4 = pytest.importorskip("px4_msgs.msg")
    c, a, s = (getattr(px4, RELEASES[line].topic(base).layout) for base in (
        px4_topics.VEHICLE_COMMAND, px4_topics.VEHICLE_COMMAND_ACK, px4_topics.VEHICLE_STATUS))
    assert (ob.CMD_NAV_LAND, ob.CMD_DO_SET_MODE, ob.CMD_COMPONENT_ARM_DISARM) == (
        c.VEHICLE_CMD_NAV_LAND, c.VEHICLE_CMD_DO_SET_MODE, c.VEHICLE_CMD_COMPONENT_ARM_DISARM)
    assert (ob.RESULT_ACCEPTED, ob.RESULT_TEMPORARILY_REJECTED, ob.RESULT_DENIED,
            ob.RESULT_IN_PROGRESS) == (a.VEHICLE_CMD_RESULT_ACCEPTED,
                                       a.VEHICLE_CMD_RESULT_TEMPORARILY_REJECTED,
                                       a.VEHICLE_CMD_RESULT_DENIED,
                                       a.VEHICLE_CMD_RESULT_IN_PROGRESS)
    assert (ob.NAV_STATE_OFFBOARD, ob.NAV_STATE_AUTO_LAND) == (
        s.NAVIGATION_STATE_OFFBOARD, s.NAVIGATION_STATE_AUTO_LAND)
    assert (ob.ARMING_STATE_DISARMED, ob.ARMING_STATE_ARMED) == (
        s.ARMING_STATE_DISARMED, s.ARMING_STATE_ARMED)


class Loop:
    """Sequencer <-> stand-in commander, stepped at 20 Hz with commands at 250 Hz (node)."""

    def __init__(self, config: SequencerConfig | None = None, system_id: int = 2,
                 deliver: bool = True):
        self.seq = OffboardSequencer(config or SequencerConfig(target_system=2))
        self.px4 = StandInCommander(system_id)
        self.deliver = deliver
        self.t = 0.0
        self.sent: list[ob.Command] = []

    def run(self, seconds: float, commands: bool = True, dt: float = 0.05) -> None:
        end = self.t + seconds
        while self.t < end - 1e-9:
            self.t += dt
            if commands:
                self.seq.on_command(self.t, self.t)
            act = self.seq.tick(self.t, self.t)
            if act.heartbeat:
                self.px4.on_heartbeat(self.t, True)
            self.px4.tick(self.t)
            for c in act.commands:
                self.sent.append(c)
                if not self.deliver:
                    continue
                result = self.px4.on_command(self.t, c.command, c.param1, c.param2,
                                             self.seq.config.target_system)
                if result is not None:
                    self.seq.on_ack(self.t, c.command, result)
            self.seq.on_status(self.px4.nav_state, self.px4.arming_state)


def test_never_arms_unless_asked():
    loop = Loop()
    loop.run(5.0)
    assert loop.seq.phase is Phase.IDLE and not loop.px4.armed
    assert loop.sent == []


def test_engage_streams_first_then_offboard_then_arm():
    loop = Loop()
    loop.seq.request_engage()
    loop.run(0.9)
    assert loop.sent == [], "DO_SET_MODE before 1 s of heartbeat"
    loop.run(1.0)
    assert [c.command for c in loop.sent] == [ob.CMD_DO_SET_MODE, ob.CMD_COMPONENT_ARM_DISARM]
    assert loop.seq.phase is Phase.ACTIVE and loop.px4.flying_offboard


def test_standin_refuses_offboard_without_heartbeat():
    px4 = StandInCommander(2)
    assert px4.on_command(0.0, ob.CMD_DO_SET_MODE, 1.0, 6.0, 2) == ob.RESULT_TEMPORARILY_REJECTED
    px4.on_heartbeat(1.0, True)
    assert px4.on_command(1.1, ob.CMD_DO_SET_MODE, 1.0, 6.0, 2) == ob.RESULT_ACCEPTED
    assert px4.on_command(1.1, ob.CMD_COMPONENT_ARM_DISARM, 1.0, 0.0, 3) is None   # not ours
    assert not px4.armed


def test_wrong_target_system_fails_with_a_clear_error():
    cfg = SequencerConfig(target_system=5, ack_timeout_s=0.5, retries=1)
    loop = Loop(cfg, system_id=2)
    loop.seq.request_engage()
    loop.run(4.0)
    assert loop.seq.phase is Phase.FAILED
    assert "no VehicleCommandAck" in loop.seq.error and "MAV_SYS_ID 5" in loop.seq.error
    assert loop.seq.ack_timeouts == 2 and len(loop.sent) == 2
    assert not loop.px4.armed


def test_denied_arming_is_reported():
    loop = Loop()
    loop.px4.on_command = lambda t, c, p1, p2, ts: (
        ob.RESULT_DENIED if c == ob.CMD_COMPONENT_ARM_DISARM
        else StandInCommander.on_command(loop.px4, t, c, p1, p2, ts))
    loop.seq.request_engage()
    loop.run(3.0)
    assert loop.seq.phase is Phase.FAILED and "DENIED" in loop.seq.error
    assert "pre-arm" in loop.seq.error


def test_stale_commands_stop_the_heartbeat_and_land():
    loop = Loop()
    loop.seq.request_engage()
    loop.run(2.0)
    assert loop.seq.phase is Phase.ACTIVE
    loop.run(0.2, commands=False)          # cmd_timeout 0.1 s: stale within 2 ticks
    assert loop.seq.watchdog_trips == 1 and loop.seq.failsafe_actions == 1
    assert loop.sent[-1].command == ob.CMD_NAV_LAND
    assert loop.px4.nav_state == ob.NAV_STATE_AUTO_LAND
    act = loop.seq.tick(loop.t + 0.05, loop.t)     # fresh again: still no heartbeat
    loop.seq.on_command(loop.t, loop.t)
    assert not loop.seq.tick(loop.t + 0.1, loop.t).heartbeat and not act.heartbeat
    loop.px4.on_ground(False)
    loop.px4.on_ground(True)               # touched down in Land: PX4 disarms itself
    loop.seq.on_status(loop.px4.nav_state, loop.px4.arming_state)
    assert loop.seq.phase is Phase.DONE


def test_stop_heartbeat_action_leaves_it_to_px4_failsafe():
    loop = Loop(SequencerConfig(target_system=2, stale_action="stop_heartbeat"))
    loop.seq.request_engage()
    loop.run(2.0)
    loop.run(1.5, commands=False)
    assert loop.seq.phase is Phase.FAILED and "COM_OBL_RC_ACT" in loop.seq.error
    assert loop.px4.offboard_losses == 1 and loop.px4.nav_state == ob.NAV_STATE_AUTO_LAND


def test_a_stalled_standin_reads_its_queued_heartbeats_before_it_judges_a_loss():
    """The stand-in's own stall is not a heartbeat loss; the bridge's silence still is."""
    px4 = StandInCommander(2)
    px4.nav_state, px4.arming_state = ob.NAV_STATE_OFFBOARD, ob.ARMING_STATE_ARMED
    px4.on_heartbeat(0.0, True)
    px4.tick(0.05)
    px4.tick(1.3)                      # its own loop ran nothing for 1.25 s: no judgement
    assert px4.nav_state == ob.NAV_STATE_OFFBOARD and px4.late_ticks == 1
    px4.on_heartbeat(1.3, True)        # the heartbeats queued meanwhile, read
    px4.tick(1.35)
    assert px4.offboard_losses == 0
    for t in (1.4, 1.6, 1.8, 2.0, 2.2, 2.4):     # on time, the bridge silent: lost past 1 s
        px4.tick(t)
    assert px4.offboard_losses == 1 and px4.nav_state == ob.NAV_STATE_AUTO_LAND


def test_land_and_disarm_on_request():
    loop = Loop()
    loop.seq.request_engage()
    loop.run(2.0)
    assert loop.seq.request_land() == "land commanded"
    loop.run(0.1)
    assert loop.px4.nav_state == ob.NAV_STATE_AUTO_LAND
    assert loop.seq.phase is Phase.LANDING
    loop.seq.request_disarm()
    loop.run(0.1)
    assert not loop.px4.armed and loop.seq.phase is Phase.DONE


def test_px4_leaving_offboard_is_an_error_not_a_re_engage():
    loop = Loop()
    loop.seq.request_engage()
    loop.run(2.0)
    loop.px4.nav_state = 4                 # pilot switched to Hold
    loop.run(0.1)
    assert loop.seq.phase is Phase.FAILED and "not re-engaging" in loop.seq.error
    n = len(loop.sent)
    loop.run(3.0)
    assert len(loop.sent) == n


def test_config_is_validated():
    with pytest.raises(ValueError, match="target_system"):
        SequencerConfig(target_system=0)
    with pytest.raises(ValueError, match="stale_action"):
        SequencerConfig(target_system=2, stale_action="hover")


def test_wall_clock_backstop_when_the_node_clock_freezes():
    """Sim time stops (the plant died): the wall-clock timeout still stops the heartbeat."""
    loop = Loop(SequencerConfig(target_system=2, cmd_timeout_wall_s=0.5))
    loop.seq.request_engage()
    loop.run(2.0)
    node_t = loop.t
    loop.seq.on_command(node_t, loop.t)
    for i in range(1, 20):                 # wall time runs, node time frozen at node_t
        act = loop.seq.tick(loop.t + 0.05 * i, node_t)
        if not act.heartbeat:
            break
    assert 0.5 <= 0.05 * i <= 0.6 and loop.seq.watchdog_trips == 1
    assert act.commands[-1].command == ob.CMD_NAV_LAND
