"""The plant: N quadrotors rigidly holding a payload, integrated as one rigid body.

Per control period the agents' 4-vector commands are turned into rotor speed set-points
(``rotors.py``: eq. 21 inverted, clipped), held (zero-order hold) and integrated with a
fixed-step RK4 at ``physics_rate_hz`` (``dynamics.py``: full nonlinear 6-DOF, errata 5-6).
With motor lag (``vehicle.quad.motor_time_constant_s > 0``) the 4N rotor speeds are states
that follow their set-points with a first-order lag, integrated in closed form (exact; the
wrench and rotor momentum are evaluated at every RK4 stage time, including the reaction
torque ``-h_dot`` of spinning rotors up); without lag the wrench is constant over the period.

Ground contact (a simplification, documented in the README): the ground is the plane
``z_ned = 0`` for the *CG*. While in contact the vehicle is held at rest: z = 0, zero
velocity and body rates, level attitude with its yaw kept, horizontal forces and all moments
taken by the ground (no sinking, no sliding, no tipping). It lifts off when the rotors'
upward force exceeds weight plus any downward external force; when the CG reaches z = 0 from
above it touches down and is set at rest (the vertical speed at impact is recorded).

Rotor faults (``set_rotor_faults``, from ``faults.py``): a rotor with factor ``f`` makes ``f``
times its thrust and drag torque at a speed (its column of the wrench matrix scaled), a stopped
rotor is at speed 0 (no thrust, drag or momentum) from the next command on, with or without
motor lag; its momentum is dropped at once, not handed to the body (at most ``J_r Omega_max``).
Without faults the plant runs the healthy paths unchanged.
"""

from __future__ import annotations

import math

import numpy as np

from coquad_model import dynamics
from coquad_model.model import VehicleModel
from coquad_model.rotations import (
    euler_floats_from_quat,
    euler_from_quat,
    euler_rates_floats,
    quat_from_euler,
)
from coquad_model.rotors import RotorModel
from coquad_sim.aero import AeroModel
from coquad_sim.config import PlantConfig
from coquad_sim.disturbance import Disturbance, StateNoise
from coquad_sim.wind import Wind

#: lift-off needs a net upward force above this fraction of the weight, so that a thrust equal
#: to the weight up to rounding (e.g. the "level" failsafe on the ground) does not hop.
LIFTOFF_MARGIN = 1e-9


class Plant:
    """Rigid system of N agents + payload; the ground truth of the coquad graph.

    Args:
        model: the shared vehicle model (mass, full inertia tensor, rotor and mixing matrices).
        config: integration rate, initial condition, disturbance and noise.
    """

    def __init__(self, model: VehicleModel, config: PlantConfig | None = None) -> None:
        self.model = model
        self.config = config or PlantConfig()
        self.rotors = RotorModel(model)
        self.body = dynamics.RigidBody.from_model(model)
        self._rk4 = dynamics.make_rk4(self.body)
        self._derivative = dynamics.make_derivative(self.body)
        self.n_agents = model.n_agents
        self.lag = self.rotors.time_constant_s > 0.0
        self._n_rotors = 4 * self.n_agents
        self._wrench_rows = [tuple(float(v) for v in row) for row in self.rotors.wrench_matrix]
        self._momentum = tuple(float(v) for v in self.rotors.momentum_row)
        self._weight_n = model.weight_n
        self._dt_s = self.config.physics_dt_s
        # rows of G^-1 (eq. 21 inverted) and the rotor limits, as floats for set_commands
        g_inv = [tuple(float(v) for v in row) for row in model.rotor_matrix_inv]
        cols = [tuple(float(self.rotors.wrench_matrix[r, i]) for r in range(4))
                for i in range(self._n_rotors)]
        self._rotor_coeffs = [(*g_inv[i % 4], *cols[i], self._momentum[i])
                              for i in range(self._n_rotors)]
        self._agent_of = [4 * (i // 4) for i in range(self._n_rotors)]   # index of T_j
        self._omega2_min, self._omega2_max = self.rotors.omega2_min, self.rotors.omega2_max
        self._omega_list = None
        self._factor = self._stopped = None           # rotor faults (None: healthy)
        self.disturbance = Disturbance(self.config)
        self.noise = StateNoise(self.config)
        air = self.config.air
        self.aero = AeroModel(model) if air.active else None     # drag on the airspeed
        self.wind = Wind(air, self.config.control_period_s, self.config.seed)
        self._m_aero = None
        self.reset()

    # ------------------------------------------------------------------ set-up
    def reset(self) -> None:
        """Initial state: at ``initial_position_ned_m``, level, ``initial_yaw_rad``, at rest,
        motors off. On the ground if the initial z is 0."""
        c = self.config
        q = quat_from_euler(np.array([0.0, 0.0, c.initial_yaw_rad]))
        self._x = [*map(float, c.initial_position_ned_m), 0.0, 0.0, 0.0, *map(float, q),
                   0.0, 0.0, 0.0]
        self._omega = np.zeros(self._n_rotors)       # rotor speeds at the last period start
        self._transient = None                       # with motor lag: since the command
        self._held_s = 0.0
        self._substeps_done = 0
        self.landed = c.initial_position_ned_m[2] >= 0.0
        self.touchdowns = 0
        self.touchdown_speed_m_s = 0.0
        self.disturbance.reset()
        self.noise.reset()
        self.wind.reset()
        self._m_aero = None
        self._force_ext = self.disturbance.force_ned_n
        self.set_commands(np.zeros((self.n_agents, 4)))

    def set_state(self, position_ned_m=(0.0, 0.0, -1.0), velocity_ned_m_s=(0.0, 0.0, 0.0),
                  quaternion=(1.0, 0.0, 0.0, 0.0), body_rate_frd_rad_s=(0.0, 0.0, 0.0)) -> None:
        """Place the vehicle in an arbitrary (airborne) state, e.g. for tests or scenarios."""
        q = np.asarray(quaternion, dtype=float)
        q = q / np.linalg.norm(q)
        values = [*position_ned_m, *velocity_ned_m_s, *q, *body_rate_frd_rad_s]
        if not all(math.isfinite(v) for v in values):
            raise ValueError("set_state: every value must be finite")
        self._x[:13] = [float(v) for v in values]
        self.landed = False

    # ------------------------------------------------------------------ stepping
    def set_commands(self, agent_commands: np.ndarray) -> None:
        """Hold (N, 4) agent commands ``(T, Mx, My, Mz)`` (agent frames) from now on.

        Raises ValueError for a wrong shape or a non-finite value: the node filters bad
        commands before (watchdog.py); the plant never lets one through.

        Motor lag: each rotor speed follows ``Omega(s) = c + d exp(-s / tau)`` from the
        speed at this instant (``coquad_model.rotors.RotorTransient``: the wrench exactly at
        every RK4 stage).
        """
        u = np.asarray(agent_commands, dtype=float)
        if u.shape != (self.n_agents, 4):
            raise ValueError(f"agent_commands: expected shape ({self.n_agents}, 4), got {u.shape}")
        if not self.lag:
            if self._factor is None:
                self._set_commands_no_lag(u)
            else:
                self._set_commands_faulted(u)
            return
        if not np.isfinite(u).all():
            raise ValueError("agent_commands: non-finite value")
        self._omega = self.rotor_speeds_rad_s.ravel()
        self._transient = self.rotors.transient(self._omega, u, self._factor, self._stopped)
        self._held_s = 0.0
        self._const = self._wrench_at(0.0)

    def _set_commands_no_lag(self, u: np.ndarray) -> None:
        """``set_commands`` without motor lag on plain floats: eq. 21 inverted and clipped per
        rotor, then the constant wrench (eq. 14) and rotor momentum: the quantities of the
        numpy path (``RotorModel.squared_speeds``, ``wrench_matrix``; equal up to rounding, a
        test checks it), several times cheaper on 4N rotors; it runs once per control step."""
        flat = u.ravel().tolist()
        if not all(map(math.isfinite, flat)):
            raise ValueError("agent_commands: non-finite value")
        lo, hi, sqrt = self._omega2_min, self._omega2_max, math.sqrt
        c = []
        f = m_x = m_y = m_z = h = 0.0
        # rotor i of agent j: row i of G^-1, then its column of the wrench matrix and momentum
        for (g0, g1, g2, g3, k0, k1, k2, k3, km), j in zip(self._rotor_coeffs, self._agent_of):
            o2 = flat[j] * g0 + flat[j + 1] * g1 + flat[j + 2] * g2 + flat[j + 3] * g3
            w = sqrt(hi if o2 > hi else lo if o2 < lo else o2)
            c.append(w)
            w2 = w * w
            f += k0 * w2
            m_x += k1 * w2
            m_y += k2 * w2
            m_z += k3 * w2
            h += km * w
        self._w_c = (f, m_x, m_y, m_z)
        self._h_c = h
        self._held_s = 0.0
        self._omega_list = c
        w = self._w_c
        self._const = (w[0], (w[1], w[2], w[3]), self._h_c, 0.0)

    def _set_commands_faulted(self, u: np.ndarray) -> None:
        """``set_commands`` without motor lag under rotor faults (numpy: eq. 21 inverted and
        clipped, stopped rotors at 0, each rotor's column of the wrench scaled by its
        factor)."""
        if not np.isfinite(u).all():
            raise ValueError("agent_commands: non-finite value")
        omega2 = self.rotors.squared_speeds(u, self._stopped)
        w = np.sqrt(omega2).ravel()
        f, m_x, m_y, m_z = (self.rotors.wrench_matrix @ (self._factor.ravel() * omega2.ravel())
                            ).tolist()
        self._w_c = (f, m_x, m_y, m_z)
        self._h_c = float(self.rotors.momentum_row @ w)
        self._held_s = 0.0
        self._omega_list = w.tolist()
        self._const = (f, (m_x, m_y, m_z), self._h_c, 0.0)

    def set_rotor_faults(self, factor: np.ndarray | None, stopped: np.ndarray | None = None
                         ) -> None:
        """Per rotor, from the next command on: ``factor`` (N, 4) in [0, 1], the fraction of
        nominal thrust and drag torque it makes; ``stopped`` (N, 4) bools, at speed 0. None
        (or all ones and no stop): healthy."""
        shape = (self.n_agents, 4)
        f = np.ones(shape) if factor is None else np.array(factor, dtype=float)
        stop = np.zeros(shape, dtype=bool) if stopped is None else np.array(stopped, dtype=bool)
        if f.shape != shape or stop.shape != shape:
            raise ValueError(f"rotor faults: expected shape {shape}, got {f.shape}, "
                             f"{stop.shape}")
        if not ((f >= 0.0) & (f <= 1.0)).all():
            raise ValueError("rotor faults: every factor must be in [0, 1]")
        if (f == 1.0).all() and not stop.any():
            self._factor = self._stopped = None
            return
        f[stop] = 0.0
        self._factor, self._stopped = f, stop

    @property
    def rotor_factors(self) -> np.ndarray:
        """(N, 4) the fraction of nominal thrust each rotor makes (faults; 0 if stopped)."""
        return np.ones((self.n_agents, 4)) if self._factor is None else self._factor.copy()

    def _wrench_at(self, s: float) -> tuple:
        """(U_F, (U_Mx, U_My, U_Mz), h_z, h_z_dot) at ``s`` seconds after ``set_commands``."""
        if not self.lag:
            w = self._w_c
            return w[0], (w[1], w[2], w[3]), self._h_c, 0.0
        return self._transient.wrench(s)

    def advance(self, agent_commands: np.ndarray, n_substeps: int | None = None) -> None:
        """Hold ``agent_commands`` and integrate one control period (or ``n_substeps`` RK4
        steps of ``1 / physics_rate_hz``). The disturbance is sampled once per call.

        Raises FloatingPointError (state left unchanged) if the state would become
        non-finite, which bounded commands cannot cause.
        """
        self.set_commands(agent_commands)
        if self.disturbance.enabled:
            self._force_ext = self.disturbance.step()
        if self.aero is not None:
            self._apply_air()
        saved = (self._x, self.landed, self._substeps_done)
        for _ in range(self.config.substeps if n_substeps is None else n_substeps):
            self._substep()
        if not math.isfinite(sum(self._x)):
            self._x, self.landed, self._substeps_done = saved
            raise FloatingPointError("plant state became non-finite; step refused")

    def _apply_air(self) -> None:
        """Wind sample and drag of this period (aero.py, wind.py), held over it: the force
        joins the external force (world NED), the moment is added to the rotors' (body)."""
        wind = self.wind.step(self.time_s)
        f, m = self.aero.wrench(self._x, self.rotor_speeds_rad_s, wind)
        d = self.disturbance.force_ned_n
        self._force_ext = (d[0] + float(f[0]), d[1] + float(f[1]), d[2] + float(f[2]))
        self._m_aero = (float(m[0]), float(m[1]), float(m[2]))

    def step(self, agent_commands: np.ndarray, dt_s: float) -> None:
        """Integrate ``dt_s`` (a multiple of the physics step) with the commands held."""
        n = dt_s / self._dt_s
        if n < 0.5 or abs(n - round(n)) > 1e-6:
            raise ValueError(f"dt_s: {dt_s} s is not a positive multiple of the physics step "
                             f"{self._dt_s} s")
        self.advance(agent_commands, int(round(n)))

    def _substep(self) -> None:
        h = self._dt_s
        s0 = self._held_s
        self._held_s = s0 + h
        self._substeps_done += 1
        if self.lag:
            w0, wm, w1 = (self._wrench_at(s0), self._wrench_at(s0 + 0.5 * h),
                          self._wrench_at(s0 + h))
        else:
            w0 = wm = w1 = self._const
        if self._m_aero is not None:
            w0, wm, w1 = (_plus_moment(w, self._m_aero) for w in (w0, wm, w1))
        if self.landed:
            if w1[0] - self._weight_n - self._force_ext[2] > LIFTOFF_MARGIN * self._weight_n:
                self.landed = False
            else:
                return
        x = self._rk4(self._x, h, w0, wm, w1, self._force_ext)
        n = 1.0 / math.sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9])
        x[6] *= n
        x[7] *= n
        x[8] *= n
        x[9] *= n
        self._x = x
        if x[2] > 0.0:
            self._touch_down()

    def _touch_down(self) -> None:
        x = self._x
        self.touchdown_speed_m_s = x[5]
        self.touchdowns += 1
        yaw = euler_from_quat(np.array(x[6:10]))[2]
        x[2] = 0.0
        x[3:6] = [0.0, 0.0, 0.0]
        x[6:10] = quat_from_euler(np.array([0.0, 0.0, yaw])).tolist()
        x[10:13] = [0.0, 0.0, 0.0]
        self.landed = True

    # ------------------------------------------------------------------ outputs
    @property
    def time_s(self) -> float:
        """[s] simulated time since reset."""
        return self._substeps_done * self._dt_s

    @property
    def rigid_state(self) -> np.ndarray:
        """(13,) integrated state: position NED, velocity NED, quaternion, body rates."""
        return np.array(self._x[:13])

    @property
    def quaternion(self) -> np.ndarray:
        """(4,) attitude (w, x, y, z), body FRD -> world NED."""
        return np.array(self._x[6:10])

    @property
    def rotor_speeds_rad_s(self) -> np.ndarray:
        """(N, 4) actual rotor speeds (the set-points when there is no motor lag)."""
        if not self.lag:
            if self._omega_list is not None:
                return np.array(self._omega_list).reshape(self.n_agents, 4)
            return self._omega.reshape(self.n_agents, 4).copy()
        if self._transient is None:
            return self._omega.reshape(self.n_agents, 4).copy()
        return self._transient.speeds(self._held_s).reshape(self.n_agents, 4)

    @property
    def rotor_thrusts_n(self) -> np.ndarray:
        """(N, 4) [N] each rotor's thrust now, ``b W^2`` (eq. 9) of its actual speed times its
        fault factor (``rotor_factors``)."""
        b = self.model.vehicle.quad.thrust_coeff_n_s2
        return b * self.rotor_speeds_rad_s ** 2 * self.rotor_factors

    @property
    def thrust_n(self) -> float:
        """[N] ``U_F`` the rotors produce now (along -z body)."""
        return self._wrench_at(self._held_s)[0]

    @property
    def wrench(self) -> np.ndarray:
        """(4,) produced ``(U_F, U_Mx, U_My, U_Mz)`` about the CG (eq. 14) [N, N m]."""
        w = self._wrench_at(self._held_s)
        return np.array([w[0], *w[1]])

    @property
    def rotor_momentum_z(self) -> float:
        """[kg m^2/s] rotor angular momentum about body z (errata 6)."""
        return self.rotors.angular_momentum_z(self.rotor_speeds_rad_s)

    @property
    def external_force_ned_n(self) -> tuple[float, float, float]:
        return self._force_ext

    def derivative(self) -> np.ndarray:
        """(13,) time derivative of the rigid state under the held commands (ignores contact)."""
        return np.array(self._derivative(self._x, self._wrench_at(self._held_s),
                                         self._force_ext))

    def true_state(self) -> np.ndarray:
        """(15,) noise-free state in the ``coquad_model.layout`` layout (eq. 6 inverted for the
        Euler rates)."""
        x = self._x
        euler = euler_floats_from_quat(x[6:10])
        return np.array([*x[0:6], *euler, *euler_rates_floats(euler, x[10:13]), *x[10:13]])

    def observed_state(self) -> np.ndarray:
        """(15,) state as published: the true state plus the (optional) seeded noise."""
        return self.noise.apply(self.true_state())


def _plus_moment(w: tuple, m: tuple) -> tuple:
    """The wrench tuple ``w`` (dynamics.py) with the body moment ``m`` added."""
    wm = w[1]
    return (w[0], (wm[0] + m[0], wm[1] + m[1], wm[2] + m[2]), w[2], w[3])
