"""The plant: N quadrotors rigidly holding a payload, integrated as one rigid body.

Per control period the agents' 4-vector commands are turned into rotor speed set-points
(``rotors.py``: eq. 21 inverted, clipped), held (zero-order hold) and integrated with a
fixed-step RK4 at ``physics_rate_hz`` (``dynamics.py``: full nonlinear 6-DOF, errata 5-6).
With motor lag (``vehicle.quad.motor_time_constant_s > 0``) the 4N rotor speeds are states
of the same RK4 and the wrench follows them; without it the wrench is constant over the
period.

Ground contact (a simplification, documented in the README): the ground is the plane
``z_ned = 0`` for the *CG*. While in contact the vehicle is held at rest: z = 0, zero
velocity and body rates, level attitude with its yaw kept, horizontal forces and all moments
taken by the ground (no sinking, no sliding, no tipping). It lifts off when the rotors'
upward force exceeds weight plus any downward external force; when the CG reaches z = 0 from
above it touches down and is set at rest (the vertical speed at impact is recorded).
"""

from __future__ import annotations

import math

import numpy as np

from coquad_model import state as st
from coquad_model.model import VehicleModel
from coquad_model.rotations import body_rates_to_euler_rates, euler_from_quat, quat_from_euler
from coquad_sim import dynamics
from coquad_sim.config import PlantConfig
from coquad_sim.disturbance import Disturbance, StateNoise
from coquad_sim.rotors import RotorModel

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
        self.n_agents = model.n_agents
        self.lag = self.rotors.time_constant_s > 0.0
        self._n_rotors = 4 * self.n_agents
        self._wrench_rows = [tuple(float(v) for v in row) for row in self.rotors.wrench_matrix]
        self._momentum = tuple(float(v) for v in self.rotors.momentum_row)
        self._weight_n = model.weight_n
        self._dt_s = self.config.physics_dt_s
        self.disturbance = Disturbance(self.config)
        self.noise = StateNoise(self.config)
        self.reset()

    # ------------------------------------------------------------------ set-up
    def reset(self) -> None:
        """Initial state: at ``initial_position_ned_m``, level, ``initial_yaw_rad``, at rest,
        motors off. On the ground if the initial z is 0."""
        c = self.config
        q = quat_from_euler(np.array([0.0, 0.0, c.initial_yaw_rad]))
        self._x = [*map(float, c.initial_position_ned_m), 0.0, 0.0, 0.0, *map(float, q),
                   0.0, 0.0, 0.0] + [0.0] * (self._n_rotors if self.lag else 0)
        self._omega_cmd = [0.0] * self._n_rotors
        self._thrust_n = 0.0
        self._moment = (0.0, 0.0, 0.0)
        self._h_z = 0.0
        self._substeps_done = 0
        self.landed = c.initial_position_ned_m[2] >= 0.0
        self.touchdowns = 0
        self.touchdown_speed_m_s = 0.0
        self.disturbance.reset()
        self.noise.reset()
        self._force_ext = self.disturbance.force_ned_n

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
        """Hold (N, 4) agent commands ``(T, Mx, My, Mz)`` (agent frames) for the next period.

        Raises ValueError for a wrong shape or a non-finite value: the node filters bad
        commands before (watchdog.py); the plant never lets one through.
        """
        u = np.asarray(agent_commands, dtype=float)
        if u.shape != (self.n_agents, 4):
            raise ValueError(f"agent_commands: expected shape ({self.n_agents}, 4), got {u.shape}")
        if not np.isfinite(u).all():
            raise ValueError("agent_commands: non-finite value")
        omega2 = self.rotors.squared_speeds(u)
        self._omega_cmd = np.sqrt(omega2).ravel().tolist()
        if not self.lag:
            wrench = self.rotors.wrench_matrix @ omega2.ravel()
            self._thrust_n = float(wrench[0])
            self._moment = (float(wrench[1]), float(wrench[2]), float(wrench[3]))
            self._h_z = sum(m * w for m, w in zip(self._momentum, self._omega_cmd))

    def advance(self, agent_commands: np.ndarray, n_substeps: int | None = None) -> None:
        """Hold ``agent_commands`` and integrate one control period (or ``n_substeps`` RK4
        steps of ``1 / physics_rate_hz``). The disturbance is sampled once per call."""
        self.set_commands(agent_commands)
        if self.disturbance.enabled:
            self._force_ext = self.disturbance.step()
        for _ in range(self.config.substeps if n_substeps is None else n_substeps):
            self._substep()

    def step(self, agent_commands: np.ndarray, dt_s: float) -> None:
        """Integrate ``dt_s`` (a multiple of the physics step) with the commands held."""
        n = dt_s / self._dt_s
        if n < 0.5 or abs(n - round(n)) > 1e-6:
            raise ValueError(f"dt_s: {dt_s} s is not a positive multiple of the physics step "
                             f"{self._dt_s} s")
        self.advance(agent_commands, int(round(n)))

    def _substep(self) -> None:
        x, h = self._x, self._dt_s
        if self.landed:
            if self.lag:
                self._lag_only(h)
            if self._lift_n() > LIFTOFF_MARGIN * self._weight_n:
                self.landed = False
            else:
                self._substeps_done += 1
                return
        f = self._deriv
        k1 = f(x)
        hh = 0.5 * h
        k2 = f([a + hh * b for a, b in zip(x, k1)])
        k3 = f([a + hh * b for a, b in zip(x, k2)])
        k4 = f([a + h * b for a, b in zip(x, k3)])
        h6 = h / 6.0
        x = [a + h6 * (b + 2.0 * (c + d) + e) for a, b, c, d, e in zip(x, k1, k2, k3, k4)]
        n = 1.0 / math.sqrt(x[6] * x[6] + x[7] * x[7] + x[8] * x[8] + x[9] * x[9])
        x[6] *= n
        x[7] *= n
        x[8] *= n
        x[9] *= n
        self._x = x
        self._substeps_done += 1
        if x[2] > 0.0:
            self._touch_down()

    def _deriv(self, x: list[float]) -> list[float]:
        if not self.lag:
            return dynamics.derivative(x, self._thrust_n, self._moment, self._h_z, 0.0,
                                       self._force_ext, self.body)
        speeds = x[13:]
        omega2 = [w * w for w in speeds]
        rows = self._wrench_rows
        thrust = sum(a * b for a, b in zip(rows[0], omega2))
        moment = (sum(a * b for a, b in zip(rows[1], omega2)),
                  sum(a * b for a, b in zip(rows[2], omega2)),
                  sum(a * b for a, b in zip(rows[3], omega2)))
        inv_tau = 1.0 / self.rotors.time_constant_s
        dspeeds = [(c - w) * inv_tau for c, w in zip(self._omega_cmd, speeds)]
        h_z = sum(m * w for m, w in zip(self._momentum, speeds))
        h_z_dot = sum(m * w for m, w in zip(self._momentum, dspeeds))
        return dynamics.derivative(x, thrust, moment, h_z, h_z_dot, self._force_ext,
                                   self.body) + dspeeds

    def _lag_only(self, dt_s: float) -> None:
        a = 1.0 - math.exp(-dt_s / self.rotors.time_constant_s)
        self._x[13:] = [w + a * (c - w) for w, c in zip(self._x[13:], self._omega_cmd)]

    def _lift_n(self) -> float:
        """[N] net upward force at rest on the ground (level attitude)."""
        return self.thrust_n - self._weight_n - self._force_ext[2]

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
        src = self._x[13:] if self.lag else self._omega_cmd
        return np.array(src).reshape(self.n_agents, 4)

    @property
    def thrust_n(self) -> float:
        """[N] ``U_F`` the rotors produce now (along -z body)."""
        return self.wrench[0] if self.lag else self._thrust_n

    @property
    def wrench(self) -> np.ndarray:
        """(4,) produced ``(U_F, U_Mx, U_My, U_Mz)`` about the CG (eq. 14) [N, N m]."""
        return self.rotors.wrench_matrix @ (self.rotor_speeds_rad_s.ravel() ** 2)

    @property
    def rotor_momentum_z(self) -> float:
        """[kg m^2/s] rotor angular momentum about body z (errata 6)."""
        return self.rotors.angular_momentum_z(self.rotor_speeds_rad_s)

    @property
    def external_force_ned_n(self) -> tuple[float, float, float]:
        return self._force_ext

    def derivative(self) -> np.ndarray:
        """(13,) time derivative of the rigid state under the held commands (ignores contact)."""
        return np.array(self._deriv(self._x)[:13])

    def true_state(self) -> np.ndarray:
        """(15,) noise-free state in the ``coquad_model.state`` layout."""
        x = self._x
        out = np.empty(st.SIZE)
        out[0:6] = x[0:6]
        euler = euler_from_quat(x[6:10])
        out[st.EULER] = euler
        out[st.EULER_RATE] = body_rates_to_euler_rates(euler, x[10:13])
        out[st.BODY_RATE] = x[10:13]
        return out

    def observed_state(self) -> np.ndarray:
        """(15,) state as published: the true state plus the (optional) seeded noise."""
        return self.noise.apply(self.true_state())
