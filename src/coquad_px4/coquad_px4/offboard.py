"""The offboard and arming sequence, and the command watchdog, of one PX4 vehicle (pure).

What PX4 requires (PX4 user guide v1.15, "Offboard Mode" and "ROS 2 Offboard Control
Example"; commander's handling of VehicleCommand, ``src/modules/commander/Commander.cpp``,
``Commander::handle_command``):

* offboard mode can only be engaged while a stream of ``OffboardControlMode`` (the "proof of
  life", at least 2 Hz) already flows; the example streams about 1 s first;
* mode change: ``VEHICLE_CMD_DO_SET_MODE`` with param1 = 1 (custom mode) and param2 = 6
  (``PX4_CUSTOM_MAIN_MODE_OFFBOARD``); arming: ``VEHICLE_CMD_COMPONENT_ARM_DISARM`` param1 =
  1 (0 to disarm); landing: ``VEHICLE_CMD_NAV_LAND``;
* PX4 executes a command only if ``target_system`` is 0 or its ``MAV_SYS_ID`` (multi-vehicle
  guide), answers each with ``VehicleCommandAck`` and shows the result in ``VehicleStatus``
  (``nav_state``, ``arming_state``);
* while the stream flows, PX4 applies the *last* setpoint; when it stops for COM_OF_LOSS_T it
  applies the failsafe COM_OBL_RC_ACT.

Hence this sequencer: the heartbeat flows only while ``agent_j/cmd`` is fresh (younger than
``cmd_timeout_s`` on the node's clock and than ``cmd_timeout_wall_s`` on the wall clock, the
backstop for a frozen ``/clock`` when the node runs on sim time); offboard and arming are
requested only after ``request_engage()`` (never by itself); every command waits for its
acknowledgement and for ``VehicleStatus`` to confirm it, with timeouts and a bounded number
of retries, and a failure is a phase ``FAILED`` with a message saying what to check. A stale
command stream while flying trips the watchdog: the heartbeat stops at once and, with
``stale_action = land``, a land command is sent.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

# VehicleCommand / VehicleCommandAck / VehicleStatus constants (the same values in px4_msgs
# v1.15.0 .. v1.17.0), repeated here so that this module needs no ROS; test_px4_offboard
# checks them against every release line's px4_msgs definitions.
CMD_NAV_LAND = 21
CMD_DO_SET_MODE = 176
CMD_COMPONENT_ARM_DISARM = 400
RESULT_ACCEPTED, RESULT_TEMPORARILY_REJECTED, RESULT_DENIED = 0, 1, 2
RESULT_UNSUPPORTED, RESULT_FAILED, RESULT_IN_PROGRESS, RESULT_CANCELLED = 3, 4, 5, 6
RESULT_NAMES = {0: "ACCEPTED", 1: "TEMPORARILY_REJECTED", 2: "DENIED", 3: "UNSUPPORTED",
                4: "FAILED", 5: "IN_PROGRESS", 6: "CANCELLED"}
ARMING_STATE_DISARMED, ARMING_STATE_ARMED = 1, 2
NAV_STATE_AUTO_LAND, NAV_STATE_OFFBOARD = 18, 14
#: DO_SET_MODE param1 (MAV_MODE_FLAG_CUSTOM_MODE_ENABLED) and param2 (PX4 main mode offboard).
MODE_FLAG_CUSTOM, PX4_MAIN_MODE_OFFBOARD = 1.0, 6.0
COMMAND_NAMES = {CMD_NAV_LAND: "NAV_LAND", CMD_DO_SET_MODE: "DO_SET_MODE(offboard)",
                 CMD_COMPONENT_ARM_DISARM: "COMPONENT_ARM_DISARM"}
STALE_ACTIONS = ("land", "stop_heartbeat")


class Phase(Enum):
    IDLE = "idle"                     # heartbeat while commands are fresh; not engaging
    SETTING_OFFBOARD = "setting_offboard"
    ARMING = "arming"
    ACTIVE = "active"                 # offboard and armed: PX4 flies our setpoints
    LANDING = "landing"               # NAV_LAND sent (on request or by the watchdog)
    DISARMING = "disarming"
    DONE = "done"                     # landed / disarmed after a land or disarm
    FAILED = "failed"                 # see ``error``


@dataclass(frozen=True)
class SequencerConfig:
    target_system: int                    # PX4's MAV_SYS_ID (instance + 1)
    cmd_timeout_s: float = 0.1            # [s] agent_j/cmd older than this is stale
    cmd_timeout_wall_s: float = 3.0       # [s] the same on the wall clock (frozen /clock)
    stream_before_offboard_s: float = 1.0  # [s] heartbeat before DO_SET_MODE
    ack_timeout_s: float = 1.0            # [s] wait for VehicleCommandAck
    status_timeout_s: float = 2.0         # [s] wait for VehicleStatus after an accepted ack
    retries: int = 2                      # resends after an ack timeout / temporary reject
    stale_action: str = "land"            # land | stop_heartbeat

    def __post_init__(self) -> None:
        if not 0 < self.target_system < 256:
            raise ValueError(f"target_system: {self.target_system} is not a MAV_SYS_ID 1..255")
        for name in ("cmd_timeout_s", "cmd_timeout_wall_s", "stream_before_offboard_s",
                     "ack_timeout_s", "status_timeout_s"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name}: must be > 0")
        if self.retries < 0:
            raise ValueError("command_retries: must be >= 0")
        if self.stale_action not in STALE_ACTIONS:
            raise ValueError(f"stale_action: {self.stale_action!r} not one of {STALE_ACTIONS}")


@dataclass(frozen=True)
class Command:
    """A VehicleCommand to send: ``command`` id and param1, param2."""

    command: int
    param1: float = 0.0
    param2: float = 0.0


@dataclass
class _Pending:
    command: Command
    sent_wall_s: float
    attempts: int = 1
    accepted_wall_s: float | None = None


@dataclass
class Actions:
    heartbeat: bool
    commands: list[Command] = field(default_factory=list)


class OffboardSequencer:
    """Feed it commands, acks, status and ticks; it says when to beat and what to send.

    Two clocks: ``node_s`` (the node's clock: sim time in the lockstep graph, wall time on a
    real vehicle) for the command watchdog, ``wall_s`` (steady) for PX4's answers.
    """

    def __init__(self, config: SequencerConfig):
        self.config = config
        self.phase = Phase.IDLE
        self.error = ""
        self.engage_requested = False
        self.engaged_once = False          # armed in offboard once: it flew our commands
        self.nav_state: int | None = None
        self.arming_state: int | None = None
        self._last_cmd_node_s: float | None = None
        self._last_cmd_wall_s: float | None = None
        self._fresh = False
        self._stream_since_wall_s: float | None = None
        self._pending: _Pending | None = None
        self._outbox: list[Command] = []
        self.watchdog_trips = 0
        self.failsafe_actions = 0
        self.commands_sent = 0
        self.ack_timeouts = 0
        self.rejections = 0

    @property
    def commands_fresh(self) -> bool:
        """``agent_j/cmd`` was fresh at the last ``tick`` (the bridge's own offboard timeout:
        the heartbeat flows only then)."""
        return self._fresh

    # ---- inputs -------------------------------------------------------------------------
    def on_command(self, node_s: float, wall_s: float) -> None:
        self._last_cmd_node_s, self._last_cmd_wall_s = node_s, wall_s

    def on_status(self, nav_state: int, arming_state: int) -> None:
        self.nav_state, self.arming_state = nav_state, arming_state
        self.engaged_once = self.engaged_once or self._offboard_armed()
        self.landing_finished()
        if self.phase is Phase.ACTIVE and not self._offboard_armed():
            self._fail(f"PX4 left offboard or disarmed while active (nav_state {nav_state}, "
                       f"arming_state {arming_state}): its own failsafe or the pilot took over;"
                       " not re-engaging")

    def on_ack(self, wall_s: float, command: int, result: int) -> None:
        p = self._pending
        if p is None or command != p.command.command:
            return
        if result == RESULT_ACCEPTED:
            p.accepted_wall_s = wall_s
        elif result == RESULT_IN_PROGRESS:
            p.sent_wall_s = wall_s                 # PX4 is working on it: wait again
        elif result == RESULT_TEMPORARILY_REJECTED and p.attempts <= self.config.retries:
            self.rejections += 1
            self._resend(wall_s)
        else:
            self.rejections += 1
            self._fail(f"PX4 (system {self.config.target_system}) answered "
                       f"{COMMAND_NAMES.get(command, command)} with "
                       f"{RESULT_NAMES.get(result, result)}{self._hint(command)}")

    def request_engage(self) -> str:
        """Ask for offboard then arming (the only way this sequencer ever arms)."""
        if self.phase not in (Phase.IDLE, Phase.DONE, Phase.FAILED):
            return f"not engaging: phase is {self.phase.value}"
        self.phase, self.error, self.engage_requested = Phase.IDLE, "", True
        return "engaging: offboard once the heartbeat has flowed, then arm"

    def request_land(self) -> str:
        if self.phase in (Phase.LANDING, Phase.DONE):
            return f"already {self.phase.value}"
        self.engage_requested = False
        self._start(Phase.LANDING, Command(CMD_NAV_LAND))
        return "land commanded"

    def request_disarm(self) -> str:
        self.engage_requested = False
        self._start(Phase.DISARMING, Command(CMD_COMPONENT_ARM_DISARM, 0.0))
        return "disarm commanded"

    # ---- the periodic step ----------------------------------------------------------------
    def tick(self, wall_s: float, node_s: float) -> Actions:
        fresh = (self._last_cmd_node_s is not None
                 and node_s - self._last_cmd_node_s <= self.config.cmd_timeout_s
                 and wall_s - self._last_cmd_wall_s <= self.config.cmd_timeout_wall_s)
        if self._fresh and not fresh:
            self.watchdog_trips += 1
            if self.phase in (Phase.ACTIVE, Phase.ARMING, Phase.SETTING_OFFBOARD):
                self._on_stale()
        self._fresh = fresh
        beat = fresh and self.phase in (Phase.IDLE, Phase.SETTING_OFFBOARD, Phase.ARMING,
                                        Phase.ACTIVE)
        if not beat:
            self._stream_since_wall_s = None
        elif self._stream_since_wall_s is None:
            self._stream_since_wall_s = wall_s
        self._advance(wall_s, beat)
        out, self._outbox = self._outbox, []
        for c in out:
            if self._pending is not None and c is self._pending.command:
                self._pending.sent_wall_s = wall_s
        self.commands_sent += len(out)
        return Actions(heartbeat=beat, commands=out)

    # ---- internals ------------------------------------------------------------------------
    def _advance(self, wall_s: float, beat: bool) -> None:
        if (self.phase is Phase.IDLE and self.engage_requested and beat
                and wall_s - self._stream_since_wall_s >= self.config.stream_before_offboard_s):
            self._start(Phase.SETTING_OFFBOARD,
                        Command(CMD_DO_SET_MODE, MODE_FLAG_CUSTOM, PX4_MAIN_MODE_OFFBOARD))
        p = self._pending
        if p is None:
            return
        if p.accepted_wall_s is not None:
            if self._confirmed():
                self._pending = None
                self._next_phase()
            elif wall_s - p.accepted_wall_s > self.config.status_timeout_s:
                self._fail(f"PX4 accepted {COMMAND_NAMES[p.command.command]} but VehicleStatus "
                           f"did not confirm it within {self.config.status_timeout_s} s "
                           f"(nav_state {self.nav_state}, arming_state {self.arming_state})")
        elif wall_s - p.sent_wall_s > self.config.ack_timeout_s:
            self.ack_timeouts += 1
            if p.attempts <= self.config.retries:
                self._resend(wall_s)
            else:
                self._fail(f"no VehicleCommandAck for {COMMAND_NAMES[p.command.command]} from "
                           f"system {self.config.target_system} after {p.attempts} x "
                           f"{self.config.ack_timeout_s} s: is PX4 running, in this namespace,"
                           f" with MAV_SYS_ID {self.config.target_system} (target_system)?")

    def _confirmed(self) -> bool:
        if self.phase is Phase.SETTING_OFFBOARD:
            return self.nav_state == NAV_STATE_OFFBOARD
        if self.phase is Phase.ARMING:
            return self._offboard_armed()
        if self.phase is Phase.LANDING:
            return self.nav_state == NAV_STATE_AUTO_LAND or self._disarmed()
        return self._disarmed()

    def _next_phase(self) -> None:
        if self.phase is Phase.SETTING_OFFBOARD:
            self._start(Phase.ARMING, Command(CMD_COMPONENT_ARM_DISARM, 1.0))
        elif self.phase is Phase.ARMING:
            self.phase, self.engage_requested = Phase.ACTIVE, False
        elif self.phase is Phase.LANDING:
            self._pending = None           # PX4 lands; DONE once it has disarmed itself
            if self._disarmed():
                self.phase = Phase.DONE
        else:
            self.phase = Phase.DONE

    def landing_finished(self) -> bool:
        """A landing vehicle that has disarmed itself (PX4's auto-disarm) is done."""
        if self.phase is Phase.LANDING and self._pending is None and self._disarmed():
            self.phase = Phase.DONE
        return self.phase is Phase.DONE

    def _on_stale(self) -> None:
        if self.config.stale_action == "land" and self._armed():
            self.failsafe_actions += 1
            self._start(Phase.LANDING, Command(CMD_NAV_LAND))
        else:
            self._fail("agent_j/cmd went stale during the sequence: heartbeat stopped"
                       if not self._armed() else
                       "agent_j/cmd went stale: heartbeat stopped, PX4's offboard-loss "
                       "failsafe (COM_OF_LOSS_T, COM_OBL_RC_ACT) takes over")
            if self._armed():
                self.failsafe_actions += 1
        self.engage_requested = False

    def _start(self, phase: Phase, command: Command) -> None:
        self.phase = phase
        self._pending = _Pending(command, sent_wall_s=float("inf"))
        self._outbox.append(command)

    def _resend(self, wall_s: float) -> None:
        p = self._pending
        p.attempts += 1
        p.sent_wall_s = wall_s
        self._outbox.append(p.command)

    def _fail(self, message: str) -> None:
        self.phase, self.error, self._pending = Phase.FAILED, message, None
        self.engage_requested = False

    @staticmethod
    def _hint(command: int) -> str:
        if command == CMD_DO_SET_MODE:
            return " (offboard needs the heartbeat and a valid local position estimate)"
        if command == CMD_COMPONENT_ARM_DISARM:
            return " (pre-arm checks: see PX4's console / QGroundControl)"
        return ""

    def _armed(self) -> bool:
        return self.arming_state == ARMING_STATE_ARMED

    def _disarmed(self) -> bool:
        return self.arming_state == ARMING_STATE_DISARMED

    def _offboard_armed(self) -> bool:
        return self.nav_state == NAV_STATE_OFFBOARD and self._armed()
