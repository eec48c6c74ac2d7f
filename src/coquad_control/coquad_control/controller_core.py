"""The controller core: law selection by name, validation, hold and failsafe. No ROS.

``ControllerCore.update(t_s, x, ref)`` is the whole per-step work of the ``controller`` node:

* nominal: ``U`` from the law ``controller`` names (``registry``; the protocol a law
  implements is ``law.ControlLaw``: TLQR and PD are ``laws.FeedbackLaw``);
* no reference yet (``ref is None``): zero thrust and zero moments (the vehicle stays down);
* non-finite state or reference: hold the last good command for ``hold_timeout_s`` (sim
  time), then the failsafe. Failsafe: level attitude (``phi_d = theta_d = 0``), heading held at
  the measured yaw, and a slow descent: with a finite state the altitude loop tracks a descent
  rate ``failsafe_descent_rate_m_s`` (NED, down) with ``z_d = z``; without a usable state it is
  open loop: zero moments and ``failsafe_thrust_ratio * M g`` (slightly below hover: the
  vehicle sinks at ``(1 - ratio) g``, 0.49 m/s^2 at 0.95, instead of falling).

The command written is always finite (``U_F`` in ``[0, N T_max]``); a non-finite law output
(which only non-finite gains could produce, and validation refuses those) is treated like a
non-finite input.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from coquad_control import registry
from coquad_control.law import ControlLaw
from coquad_control.laws import PdGains
from coquad_control.lqr_design import TlqrGains, TlqrWeights
from coquad_model import layout as ly
from coquad_model.model import VehicleModel
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ
from coquad_model.status import ERROR, OK, WARN, Status

#: Default PD gains (roll, pitch, yaw, altitude) from ``python -m coquad_control.tune_pd``.
PD_KP = (6.49, 21.4, 1.35, 11.3)
PD_KD = (0.673, 6.73, 1.71, 10.2)

NOMINAL, IDLE, HOLD, FAILSAFE = "nominal", "idle", "hold", "failsafe"


@dataclass(frozen=True)
class ControllerConfig:
    """Everything the controller core needs besides the vehicle (validated on construction).

    Attributes:
        controller: a registered law (``registry``): ``"tlqr"`` (eq. 34), ``"pd"`` (eq.
            22-24), ...
        rate_hz: [Hz] control rate; the discrete design and the stability check use it.
        tlqr: weights and design choice of the Tracking LQR.
        pd: PD gains.
        accel_feedforward: add ``I * euler_accel_d`` to the moments.
        min_tilt_cos: lower bound of ``cos(phi) cos(theta)`` in the thrust tilt correction.
        hold_timeout_s: [s] sim time the last good command is held on non-finite input.
        failsafe_thrust_ratio: open-loop failsafe thrust as a fraction of ``M g``.
        failsafe_descent_rate_m_s: [m/s] descent rate (down) of the closed-loop failsafe.
    """

    controller: str = "tlqr"
    rate_hz: float = DEFAULT_CONTROL_RATE_HZ
    tlqr: TlqrWeights = field(default_factory=TlqrWeights)
    pd: PdGains = field(default_factory=lambda: PdGains(PD_KP, PD_KD))
    accel_feedforward: bool = True
    min_tilt_cos: float = 0.5
    hold_timeout_s: float = 0.5
    failsafe_thrust_ratio: float = 0.95
    failsafe_descent_rate_m_s: float = 0.5
    #: anti-windup bounds of the integral terms (U1 [N], Mx, My, Mz [N m]; laws.py)
    integral_limits: tuple[float, float, float, float] = (6.0, 1.0, 4.0, 0.3)
    #: [m] below this altitude the integrators are held at zero (on the ground)
    integral_min_altitude_m: float = 0.05

    def __post_init__(self) -> None:
        if len(self.integral_limits) != 4 or not all(
                math.isfinite(v) and v > 0 for v in self.integral_limits):
            raise ValueError("integral_limit: needs 4 finite values > 0 (U1 [N], Mx, My, Mz "
                             "[N m])")
        if not (math.isfinite(self.integral_min_altitude_m)
                and self.integral_min_altitude_m >= 0):
            raise ValueError("integral_min_altitude_m: must be >= 0")
        if self.controller not in registry.names():
            raise ValueError(f"controller: must be one of {registry.names()}, got "
                             f"{self.controller!r}")
        if not (math.isfinite(self.rate_hz) and self.rate_hz > 0):
            raise ValueError(f"control_rate_hz: must be > 0, got {self.rate_hz}")
        if not 0.0 < self.min_tilt_cos <= 1.0:
            raise ValueError("min_tilt_cos: must be in (0, 1]")
        if not (math.isfinite(self.hold_timeout_s) and self.hold_timeout_s >= 0):
            raise ValueError("hold_timeout_s: must be >= 0")
        if not 0.0 <= self.failsafe_thrust_ratio <= 1.0:
            raise ValueError("failsafe_thrust_ratio: must be in [0, 1] (below hover)")
        if not (math.isfinite(self.failsafe_descent_rate_m_s)
                and 0.0 <= self.failsafe_descent_rate_m_s <= 3.0):
            raise ValueError("failsafe_descent_rate_m_s: must be in [0, 3] m/s")

    @property
    def dt_s(self) -> float:
        return 1.0 / self.rate_hz


def build_law(model: VehicleModel, config: ControllerConfig
              ) -> tuple[ControlLaw, TlqrGains | None]:
    """The law ``config.controller`` names, designed for ``model``, and its TLQR gains (None for
    other laws); raises ``DesignError``/``ValueError`` with the parameter name and the reason
    (the factory's: for TLQR and PD, ``linear_laws``)."""
    law = registry.build(model, config)
    return law, getattr(law, "gains", None)


class ControllerCore:
    """Per-step controller logic (see module docstring). ``command``: [U_F, U_Mx, U_My, U_Mz].

    Attributes after ``update``: ``command`` (4 floats), ``error`` (8 floats, ``X - X_d``),
    ``mode`` (``nominal``, ``idle``, ``hold`` or ``failsafe``) and counters.
    """

    def __init__(self, model: VehicleModel, config: ControllerConfig = ControllerConfig()
                 ) -> None:
        self.model = model
        self.law, self.gains = build_law(model, config)
        self.config = config
        self.command = [0.0, 0.0, 0.0, 0.0]
        self.error = [0.0] * 8
        self.mode = IDLE
        self._last_good = [0.0, 0.0, 0.0, 0.0]
        self._have_good = False
        self._bad_since: float | None = None
        self._failsafe_ref = ly.make_reference()
        self._open_loop_thrust = config.failsafe_thrust_ratio * model.weight_n
        self.bad_input_steps = 0
        self.failsafe_steps = 0

    def reconfigure(self, config: ControllerConfig) -> None:
        """Switch to ``config``; raises (and keeps the current law) if it is refused."""
        law, gains = build_law(self.model, config)
        law.take_state(self.law)              # e.g. keep the integrators across a retune
        self.law, self.gains, self.config = law, gains, config
        self._open_loop_thrust = config.failsafe_thrust_ratio * self.model.weight_n

    def describe(self) -> str:
        """One line for the log: the law and its gains."""
        return self.law.describe()

    @property
    def degraded(self) -> bool:
        return self.mode in (HOLD, FAILSAFE)

    def status(self, steps: int, matcher) -> Status:
        """The controller's status (``controller`` on /diagnostics) after ``steps`` steps,
        with the step protocol's ``matcher`` (``reference_matcher.ReferenceMatcher``)."""
        if self.mode == FAILSAFE:
            level, message = ERROR, "failsafe: non-finite input"
        elif self.mode == HOLD:
            level, message = WARN, "holding last good command"
        elif matcher.pending is not None:
            level, message = WARN, "waiting for reference"
        else:
            level, message = OK, self.mode
        c = self.config
        return Status("controller", level, message, (
            ("controller", c.controller), ("tlqr.design", c.tlqr.design),
            ("control_rate_hz", f"{c.rate_hz:g}"), ("mode", self.mode), ("steps", steps),
            ("bad_input_steps", self.bad_input_steps), ("failsafe_steps", self.failsafe_steps),
            ("reference_timeouts", matcher.timeouts), ("stale_references", matcher.stale),
            ("newest_reference_step", matcher.newest_step)))

    def update(self, t_s: float, x: np.ndarray, ref: np.ndarray | None) -> str:
        """One control step at sim time ``t_s``; returns the mode (see class).

        ``x`` and ``ref`` may be arrays or lists of floats (the node passes lists: cheaper)."""
        if isinstance(x, np.ndarray):
            x = x.tolist()
        if isinstance(ref, np.ndarray):
            ref = ref.tolist()
        state_ok = all(map(math.isfinite, x))
        if state_ok and ref is None:
            self._set_zero()
            self.mode = IDLE
            self._bad_since = None
            return self.mode
        if state_ok and all(map(math.isfinite, ref)):
            out = self.law.step(t_s, self.config.dt_s, x, ref)
            self.command[:], self.error[:] = out.command, out.error
            if all(math.isfinite(c) for c in self.command):
                self._last_good[:] = self.command
                self._have_good = True
                self._bad_since = None
                self.mode = NOMINAL
                return self.mode
        return self._degrade(t_s, x, state_ok)

    def _degrade(self, t_s: float, x: np.ndarray, state_ok: bool) -> str:
        self.bad_input_steps += 1
        if self._bad_since is None:
            self._bad_since = t_s
        if not self._have_good:            # never flew: stay on the ground
            self._set_zero()
            self.mode = IDLE
            return self.mode
        if t_s - self._bad_since < self.config.hold_timeout_s:
            self.command[:] = self._last_good
            self.mode = HOLD
            return self.mode
        self.failsafe_steps += 1
        self.mode = FAILSAFE
        if state_ok:
            r = self._failsafe_ref
            r[:] = 0.0
            r[2] = x[ly.EULER.start + 2]
            r[ly.REF_Z] = x[ly.POSITION.start + 2]
            r[ly.REF_Z_RATE] = self.config.failsafe_descent_rate_m_s
            out = self.law.step(t_s, self.config.dt_s, x, r.tolist())
            self.command[:], self.error[:] = out.command, out.error
            if all(math.isfinite(c) for c in self.command):
                return self.mode
        self.command[:] = (self._open_loop_thrust, 0.0, 0.0, 0.0)
        return self.mode

    def _set_zero(self) -> None:
        self.command[:] = (0.0, 0.0, 0.0, 0.0)
        self.law.reset()
