"""The control laws: Tracking LQR (eq. 34) and PD (eq. 22-24), with the missing gravity term.

Both laws are the same linear feedback on the same tracking errors, with different gains:

    e_att = (phi - phi_d, phi_dot - phi_dot_d, theta - ..., wrap(psi - psi_d), psi_dot - ...)
    e_alt = (z - z_d, z_dot - z_dot_d)                      (NED: z down)
    (U2, U3, U4) = -K_att e_att + I * euler_accel_d         (eq. 34 + feed-forward)
    U1_level     = M (g - z_dd_d) - K_alt e_alt             (eq. 34 + errata 12)
    U1           = U1_level / max(cos(phi) cos(theta), c_min),  clipped to [0, U_F,max]

Derivation of the altitude line (errata 12). Eq. 16/19: ``z_dd = g - U1 cos(phi) cos(theta) / M``.
Write ``U1 cos(phi) cos(theta) = M (g - z_dd_d) + u``; then the error obeys
``e_dd = z_dd - z_dd_d = -u / M``, which is exactly eq. 33 (``B = (0, -1/M)``) acting on the
thrust *deviation* ``u``. The LQR of eq. 33 gives ``u = -K_alt e_alt`` with ``K_alt < 0``
(because ``B`` is negative): a positive ``z`` error (the vehicle is *below* its reference,
z is down) raises the thrust. Dividing by ``cos(phi) cos(theta)`` keeps the vertical component
of the thrust at ``U1_level`` when tilted; ``c_min`` bounds that correction.

Attitude feed-forward: eq. 27 is ``I euler_dd = U``; adding ``I euler_accel_d`` makes the error
dynamics ``I e_dd = -K e`` exactly, so a reference that comes with consistent rates and
accelerations (the attitude reference generator's) is tracked without the lag of the feedback
poles. It can be switched off (``tlqr.accel_feedforward``) to fly eq. 34 as printed.

PD (eq. 22-24): ``U2,3,4 = Kp (X_d - X) + Kd (X_dot_d - X_dot)`` is ``K_att`` with blocks
``(Kp, Kd)``. Eq. 24 counts altitude ``h = -z`` up:
``U1 = Kp_z (h_d - h) + Kd_z (h_dot_d - h_dot) = Kp_z (z - z_d) + Kd_z (z_dot - z_dot_d)``,
i.e. ``K_alt = (-Kp_z, -Kd_z)``, plus the same
hover and acceleration feed-forward (which the paper omits, errata 12).

Integral action (not in the paper): ``xi = int e dt`` of the three angle errors and
the z error, ``U += -K_i xi`` (TLQR: the LQI gains of ``integral.py``; PD: ``pd.ki``, PID).
Anti-windup by clamping (conditional integration; Astrom and Hagglund, "Advanced PID
Control", ISA 2006, sec. 3.5): an integrator is not advanced when its contribution would leave
``integral_limits`` (per axis: U1 [N], Mx, My, Mz [N m]) or, for z, while ``U1`` is clipped to
``[0, U_F,max]``. Reset on the ground: every integrator is zero while the altitude ``-z`` is
below ``integral_min_altitude_m`` (Paparazzi resets its integrators when not in flight,
``guidance_v.c`` / ``guidance_h.c``). The integrators advance by forward Euler, ``xi += dt e``,
the model the LQI is designed and proven stable on.

The altitude integrator is Paparazzi's vertical one besides (``guidance_v.c``,
``run_hover_loop``; today ``guidance_pid.c``, ``guidance_pid_v_run``): it integrates the z
error bounded to ``GUIDANCE_V_MIN/MAX_ERR_Z`` = +-10 m, the sum is bounded to
``GUIDANCE_V_MAX_SUM_ERR`` = 2000000 (``INT32_POS_FRAC`` units, ticks of 512 Hz: 15.26 m s) and
zeroed while not in flight. Paparazzi's gain maps as ``K_i = 2 GUIDANCE_V_HOVER_KI M g /
(nominal_throttle MAX_PPRZ)`` N/(m s) (``fb = -KI sum >> 16``; ``MAX_PPRZ`` = 9600).

Anti-windup against the allocator's saturation: the integrators see the system command's own
clipping (``U1`` outside ``[0, N T_max]``: the allocator's thrust budget), not the per-agent
``saturated`` flags of ``AgentCommand``. Those come from the allocator after the controller's
answer of the same step (a new input would close a controller -> allocator -> controller loop
one step late, and the in-process runner and the lockstep graph would both have to carry it);
the contribution bounds ``integral_limits`` keep the integral's share of every channel well
inside what the allocator can give, and the robustness campaign (docs/robustness.md) measures
the saturated time: under 0.6 s per 45 s flight, at take-off and on the transit, none while
holding in wind. (The guidance's horizontal integral is the one that wound up on the transit;
it has its own conditional integration at the bank clamp, ``coquad_guidance.reference_pd``.)

The hot path uses plain floats (the gains are block-diagonal 2-vectors per axis: the models
are decoupled and the weights diagonal, which ``FeedbackLaw`` checks once).

``FeedbackLaw`` implements the control-law protocol (``law.ControlLaw``); its registered
factories are ``linear_laws.build_tlqr`` and ``build_pd``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from coquad_control.law import LawOutput
from coquad_control.lqr_design import TlqrGains
from coquad_model import layout as ly
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ
from coquad_model.rotations import wrap_angle

# first indices in the coquad_model.layout vectors, as ints for the per-step loop
_X_EULER, _X_EULER_RATE = ly.EULER.start, ly.EULER_RATE.start
_X_Z, _X_Z_RATE = ly.POSITION.start + 2, ly.VELOCITY.start + 2
#: Paparazzi's vertical integral bounds (guidance_v.c): the z error integrated [m], the sum [m s]
Z_ERR_MAX_M = 10.0
Z_SUM_MAX_M_S = 2000000 / 256 / 512
_R_EULER, _R_EULER_RATE, _R_EULER_ACCEL = (ly.REF_EULER.start, ly.REF_EULER_RATE.start,
                                           ly.REF_EULER_ACCEL.start)


@dataclass(frozen=True)
class PdGains:
    """Gains of eq. 23-24, order (roll, pitch, yaw, altitude).

    ``kp`` in N m/rad (attitude) and N/m (altitude); ``kd`` in N m s/rad and N s/m.
    Altitude gains act on altitude up (eq. 24), see the module docstring.
    """

    kp: tuple[float, float, float, float]
    kd: tuple[float, float, float, float]
    #: integral gains (PID), N m/(rad s) and N/(m s); zeros: eq. 22-24 as printed
    ki: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        for name in ("kp", "kd", "ki"):
            v = getattr(self, name)
            if len(v) != 4 or not all(math.isfinite(g) and g >= 0.0 for g in v):
                raise ValueError(f"pd.{name}: needs 4 finite values >= 0 (roll, pitch, yaw, "
                                 f"altitude), got {list(v)}")

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """``(K_att (3, 6), K_alt (1, 2))`` of the equivalent ``U = -K e`` law: eq. 23-24
        written in eq. 34's form (``K_alt`` negated: eq. 24 acts on altitude up)."""
        k_att = np.zeros((3, 6))
        for i in range(3):
            k_att[i, 2 * i: 2 * i + 2] = self.kp[i], self.kd[i]
        return k_att, np.array([[-self.kp[3], -self.kd[3]]])


class FeedbackLaw:
    """``U = -K (X - X_d) + feed-forward`` on the attitude and altitude errors (see module):
    eq. 34 (TLQR) or eq. 22-24 (PD), plus the hover feed-forward of errata 12.

    Args:
        k_att: (3, 6) attitude gain, block-diagonal (axis i uses columns 2i, 2i+1).
        k_alt: (1, 2) altitude gain on ``(z - z_d, z_dot - z_dot_d)``, NED.
        inertia_kg_m2: (3,) ``I_X, I_Y, I_Z`` (attitude feed-forward).
        mass_kg, gravity_m_s2: ``M``, ``g`` (hover feed-forward).
        thrust_max_n: upper clip of ``U1`` (all rotors at maximum speed).
        accel_feedforward: add ``I * euler_accel_d``.
        min_tilt_cos: lower bound of ``cos(phi) cos(theta)`` in the tilt correction.
        dt_s: [s] the control period the integrators advance by (the design's).
        description: the line ``describe`` returns.

    Attributes: ``gains`` (the designed ``TlqrGains`` of a TLQR, else None), ``k_att``,
    ``k_alt``, ``k_int``, ``xi`` (the integrators: roll, pitch, yaw, z).
    """

    def __init__(self, k_att: np.ndarray, k_alt: np.ndarray, inertia_kg_m2: np.ndarray,
                 mass_kg: float, gravity_m_s2: float, thrust_max_n: float, *,
                 accel_feedforward: bool = True, min_tilt_cos: float = 0.5,
                 k_int_att=(0.0, 0.0, 0.0), k_int_alt: float = 0.0,
                 dt_s: float = 1.0 / DEFAULT_CONTROL_RATE_HZ,
                 integral_limits=(math.inf,) * 4, integral_min_altitude_m: float = 0.05,
                 description: str = "feedback law") -> None:
        k_att, k_alt = np.asarray(k_att, float), np.asarray(k_alt, float)
        mask = np.zeros((3, 6), bool)
        for i in range(3):
            mask[i, 2 * i: 2 * i + 2] = True
        if k_att.shape != (3, 6) or np.any(np.abs(k_att[~mask]) > 1e-9 * np.abs(k_att).max()):
            raise ValueError("attitude gain must be (3, 6) and block-diagonal (decoupled axes)")
        if not (np.all(np.isfinite(k_att)) and np.all(np.isfinite(k_alt))):
            raise ValueError("gains must be finite")
        if not 0.0 < min_tilt_cos <= 1.0:
            raise ValueError(f"min_tilt_cos: must be in (0, 1], got {min_tilt_cos}")
        self.k_att, self.k_alt = k_att, k_alt.reshape(1, 2)
        self._kp = tuple(float(k_att[i, 2 * i]) for i in range(3))
        self._kd = tuple(float(k_att[i, 2 * i + 1]) for i in range(3))
        self._kz, self._kzd = float(self.k_alt[0, 0]), float(self.k_alt[0, 1])
        self._ff = tuple(float(v) if accel_feedforward else 0.0 for v in inertia_kg_m2)
        self._m, self._g = float(mass_kg), float(gravity_m_s2)
        self._umax, self._cmin = float(thrust_max_n), float(min_tilt_cos)
        self.k_int = (*(float(k) for k in k_int_att), float(k_int_alt))   # roll, pitch, yaw, z
        if not all(map(math.isfinite, self.k_int)):
            raise ValueError("integral gains must be finite")
        self.has_integral = any(k != 0.0 for k in self.k_int)
        lim = tuple(float(v) for v in integral_limits)
        self._int_lim = (lim[1], lim[2], lim[3], lim[0])       # reordered as k_int
        self._dt, self._zmin = float(dt_s), float(integral_min_altitude_m)
        self.xi = [0.0, 0.0, 0.0, 0.0]
        self.gains: TlqrGains | None = None
        self._description = description

    def reset_integral(self) -> None:
        self.xi[:] = (0.0, 0.0, 0.0, 0.0)

    # --- the control-law protocol (law.ControlLaw) --------------------------------------
    def step(self, t_s: float, dt_s: float, x, ref) -> LawOutput:
        """``compute`` as values. The integrators advance by the designed ``dt_s`` of the
        constructor (the core's period: the gains were designed for it)."""
        u, e = [0.0, 0.0, 0.0, 0.0], [0.0] * 8
        self.compute(x, ref, u, e)
        return LawOutput(tuple(u), tuple(e))

    def reset(self) -> None:
        self.reset_integral()

    def take_state(self, previous) -> None:
        """Keep the integrators across a retune (both laws with integral terms)."""
        if self.has_integral and isinstance(previous, FeedbackLaw) and previous.has_integral:
            self.xi[:] = previous.xi

    def describe(self) -> str:
        return self._description

    def compute(self, x: np.ndarray, ref: np.ndarray, u_out: list, e_out: list) -> None:
        """Write ``(U1, U2, U3, U4)`` into ``u_out`` and the 8 errors into ``e_out``: eq. 34
        (or eq. 23-24) with the hover and acceleration feed-forward of errata 12.

        ``x``: (15,) state (``coquad_model.layout``); ``ref``: (12,) reference
        (``coquad_model.layout``); arrays or lists of floats.
        Errors: 3 angle, 3 rate, z, z rate (``X - X_d``).
        """
        xs = x.tolist() if isinstance(x, np.ndarray) else x
        rs = ref.tolist() if isinstance(ref, np.ndarray) else ref
        for i in range(3):
            ea = xs[_X_EULER + i] - rs[_R_EULER + i]
            if i == 2:
                ea = wrap_angle(ea)      # wrapped yaw error
            er = xs[_X_EULER_RATE + i] - rs[_R_EULER_RATE + i]
            e_out[i], e_out[3 + i] = ea, er
            u_out[1 + i] = (-self._kp[i] * ea - self._kd[i] * er
                            + self._ff[i] * rs[_R_EULER_ACCEL + i])
        ez, ezd = xs[_X_Z] - rs[ly.REF_Z], xs[_X_Z_RATE] - rs[ly.REF_Z_RATE]
        e_out[6], e_out[7] = ez, ezd
        level = self._m * (self._g - rs[ly.REF_Z_ACCEL]) - self._kz * ez - self._kzd * ezd
        tilt = max(math.cos(xs[_X_EULER]) * math.cos(xs[_X_EULER + 1]), self._cmin)
        if not self.has_integral:
            u_out[0] = min(max(level / tilt, 0.0), self._umax)
            return
        xi, k, lim = self.xi, self.k_int, self._int_lim
        if -xs[_X_Z] < self._zmin:                 # on the ground: reset, do not integrate
            xi[:] = (0.0, 0.0, 0.0, 0.0)
        for i in range(3):
            u_out[1 + i] -= k[i] * xi[i]
        level -= k[3] * xi[3]
        u1 = level / tilt
        clipped = u1 < 0.0 or u1 > self._umax
        u_out[0] = min(max(u1, 0.0), self._umax)
        if -xs[_X_Z] < self._zmin:
            return
        for i in range(3):
            new = xi[i] + self._dt * e_out[i]
            if abs(k[i] * new) <= lim[i] or abs(new) < abs(xi[i]):
                xi[i] = new
        if not clipped:          # z: Paparazzi's bounds (module docstring), then the limit
            ez = -Z_ERR_MAX_M if ez < -Z_ERR_MAX_M else Z_ERR_MAX_M if ez > Z_ERR_MAX_M else ez
            new = xi[3] + self._dt * ez
            new = -Z_SUM_MAX_M_S if new < -Z_SUM_MAX_M_S else (
                Z_SUM_MAX_M_S if new > Z_SUM_MAX_M_S else new)
            if abs(k[3] * new) <= lim[3] or abs(new) < abs(xi[3]):
                xi[3] = new


def tlqr_law(gains: TlqrGains, **kwargs) -> FeedbackLaw:
    """Eq. 34 with the designed gains; ``kwargs`` as ``FeedbackLaw`` after ``k_alt``.
    LQI gains (``integral.py``: attitude (3, 9), altitude (1, 3)) give the integral terms."""
    k_att, k_alt = np.asarray(gains.attitude.k), np.asarray(gains.altitude.k)
    if k_att.shape[1] == 9:
        kwargs = dict(kwargs, k_int_att=np.diag(k_att[:, 6:]), k_int_alt=float(k_alt[0, 2]))
        k_att, k_alt = k_att[:, :6], k_alt[:, :2]
    law = FeedbackLaw(k_att, k_alt, **kwargs)
    law.gains = gains
    return law


def pd_law(gains: PdGains, **kwargs) -> FeedbackLaw:
    """Eq. 22-24 (+ hover feed-forward) as the equivalent feedback law; ``pd.ki`` (altitude on
    altitude up, as eq. 24) gives the PID's integral terms."""
    k_att, k_alt = gains.matrices()
    return FeedbackLaw(k_att, k_alt, k_int_att=gains.ki[:3], k_int_alt=-gains.ki[3], **kwargs)
