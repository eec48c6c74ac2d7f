"""A PX4 commander stand-in, written from PX4's documentation only (pure, no rclpy).

Not PX4: what the bridge may rely on, as PX4 v1.15 documents it (user guide "Offboard
Mode", "ROS 2 Offboard Control Example", "Multi-Vehicle Simulation with ROS 2"; the
VehicleCommand / VehicleCommandAck / VehicleStatus message definitions):

* commands whose ``target_system`` is neither 0 nor this vehicle's MAV_SYS_ID are ignored
  (no acknowledgement); every other command is acknowledged;
* offboard (DO_SET_MODE, custom main mode 6) is refused (TEMPORARILY_REJECTED) unless the
  OffboardControlMode heartbeat has flowed, with ``thrust_and_torque`` set, for the last
  ``OFFBOARD_PROOF_S``;
* the vehicle arms only on COMPONENT_ARM_DISARM param1 = 1, disarms on param1 = 0 only on
  the ground (DENIED in the air: no forced disarm here), lands on NAV_LAND and disarms itself
  once landed (COM_DISARM_LAND);
* in offboard and armed it applies the *last* setpoint while the heartbeat flows; after
  COM_OF_LOSS_T without heartbeat it leaves offboard for its failsafe, modelled as Land.
  A tick that comes more than ``TICK_STALL_S`` after the previous one judges no loss: the
  stand-in itself stalled (it lives in the test's process: its GIL, a garbage collection of
  all the test holds), and the heartbeats that came meanwhile still wait to be read. PX4 has
  its own CPU and would have read them; the next tick, on time, judges.

Simplifications, on purpose: no pre-arm checks, no estimator, Land mode is a constant
``land_thrust_n`` with zero torque (PX4 would fly its own attitude and descent controllers).
"""

from __future__ import annotations

from coquad_px4.offboard import (
    ARMING_STATE_ARMED,
    ARMING_STATE_DISARMED,
    CMD_COMPONENT_ARM_DISARM,
    CMD_DO_SET_MODE,
    CMD_NAV_LAND,
    NAV_STATE_AUTO_LAND,
    NAV_STATE_OFFBOARD,
    PX4_MAIN_MODE_OFFBOARD,
    RESULT_ACCEPTED,
    RESULT_DENIED,
    RESULT_TEMPORARILY_REJECTED,
    RESULT_UNSUPPORTED,
)

NAV_STATE_AUTO_LOITER = 4
#: [s] heartbeat age within which offboard may be engaged (PX4: stream > 2 Hz).
OFFBOARD_PROOF_S = 0.5
#: [s] COM_OF_LOSS_T default: offboard signal lost after this long without heartbeat.
COM_OF_LOSS_T_S = 1.0
#: [s] a ``tick`` later than this after the previous one judges no offboard loss.
TICK_STALL_S = 0.25


class StandInCommander:
    """Mode, arming and setpoint acceptance of one stand-in vehicle (wall-clock times)."""

    def __init__(self, system_id: int):
        self.system_id = system_id
        self.nav_state = NAV_STATE_AUTO_LOITER
        self.arming_state = ARMING_STATE_DISARMED
        self.landed = True
        self._last_beat_s: float | None = None
        self._beat_since_s: float | None = None
        self.thrust_frd = (0.0, 0.0, 0.0)
        self.torque_frd = (0.0, 0.0, 0.0)
        self.setpoint_sample_us: int | None = None
        self.offboard_refusals = 0
        self.ignored_commands = 0
        self.offboard_losses = 0
        self.late_ticks = 0
        self._last_tick_s: float | None = None
        self.land_commands = 0

    @property
    def armed(self) -> bool:
        return self.arming_state == ARMING_STATE_ARMED

    @property
    def flying_offboard(self) -> bool:
        return self.armed and self.nav_state == NAV_STATE_OFFBOARD

    @property
    def heard(self) -> bool:
        """Has an offboard heartbeat (thrust and torque) come yet?"""
        return self._last_beat_s is not None

    def on_heartbeat(self, now_s: float, thrust_and_torque: bool) -> None:
        if not thrust_and_torque:
            return                      # other control modes are not what we stand in for
        if self._last_beat_s is None or now_s - self._last_beat_s > OFFBOARD_PROOF_S:
            self._beat_since_s = now_s
        self._last_beat_s = now_s

    def on_setpoint(self, thrust=None, torque=None, sample_us: int | None = None) -> None:
        if thrust is not None:
            self.thrust_frd = tuple(thrust)
        if torque is not None:
            self.torque_frd = tuple(torque)
        if sample_us is not None:
            self.setpoint_sample_us = sample_us

    def heartbeat_fresh(self, now_s: float, within_s: float = OFFBOARD_PROOF_S) -> bool:
        return self._last_beat_s is not None and now_s - self._last_beat_s <= within_s

    def on_command(self, now_s: float, command: int, param1: float, param2: float,
                   target_system: int) -> int | None:
        """The ack result, or None if the command is not for this vehicle (ignored)."""
        if target_system not in (0, self.system_id):
            self.ignored_commands += 1
            return None
        if command == CMD_DO_SET_MODE:
            if round(param2) != round(PX4_MAIN_MODE_OFFBOARD):
                return RESULT_UNSUPPORTED
            if not self.heartbeat_fresh(now_s):
                self.offboard_refusals += 1
                return RESULT_TEMPORARILY_REJECTED
            self.nav_state = NAV_STATE_OFFBOARD
            return RESULT_ACCEPTED
        if command == CMD_COMPONENT_ARM_DISARM:
            if param1 > 0.5:
                self.arming_state = ARMING_STATE_ARMED
                return RESULT_ACCEPTED
            if not self.landed:
                return RESULT_DENIED
            self.arming_state = ARMING_STATE_DISARMED
            return RESULT_ACCEPTED
        if command == CMD_NAV_LAND:
            if not self.armed:
                return RESULT_DENIED
            self.nav_state = NAV_STATE_AUTO_LAND
            self.land_commands += 1
            return RESULT_ACCEPTED
        return RESULT_UNSUPPORTED

    def tick(self, now_s: float) -> None:
        """Offboard loss (COM_OF_LOSS_T) -> Land, judged on a tick on time (module docstring)."""
        late = self._last_tick_s is not None and now_s - self._last_tick_s > TICK_STALL_S
        self._last_tick_s = now_s
        if late:
            self.late_ticks += 1
            return
        if self.nav_state == NAV_STATE_OFFBOARD and not self.heartbeat_fresh(
                now_s, COM_OF_LOSS_T_S):
            self.offboard_losses += 1
            self.nav_state = NAV_STATE_AUTO_LAND if self.armed else NAV_STATE_AUTO_LOITER

    def on_ground(self, landed: bool) -> None:
        was = self.landed
        self.landed = landed
        if landed and not was and self.nav_state == NAV_STATE_AUTO_LAND:
            self.arming_state = ARMING_STATE_DISARMED

    def applied(self) -> str:
        """What the motors do: ``setpoint`` (offboard), ``land`` or ``off``."""
        if not self.armed:
            return "off"
        if self.nav_state == NAV_STATE_OFFBOARD:
            return "setpoint"
        if self.nav_state == NAV_STATE_AUTO_LAND:
            return "land"
        return "off"
