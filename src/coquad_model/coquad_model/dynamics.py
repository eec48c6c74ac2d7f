"""The physics kernel: full nonlinear 6-DOF rigid-body dynamics, NED world / FRD body
(errata 5). The plant integrates nothing else.

State ``x`` (13,): ``[0:3]`` CG position NED [m], ``[3:6]`` CG velocity NED [m/s],
``[6:10]`` attitude quaternion ``(w, x, y, z)`` body FRD -> NED, ``[10:13]`` body rates
``(p, q, r)`` FRD [rad/s].

Translation (eq. 12-13 and 15 for the whole system): ``M a = M g e_z + R (0, 0, -U_F) + F_ext``.
Rotation, with the rotors' angular momentum ``h = (0, 0, h_z)`` in the body frame:

    d/dt (I w + h) + w x (I w + h) = M_B     =>     I w_dot = M_B - h_dot - w x (I w + h)

with the full 3x3 inertia tensor ``I`` (eq. 5 corrected, errata 3). The term ``-w x h`` is the
gyroscopic torque ``J_r W (-q, p, 0)`` of errata 6 (eq. 16's sign, not eq. 10's). This replaces
the small-angle eq. 8 and 16, which use Euler-angle rates in place of body rates.

Written once, fused, on plain floats: for 13 states scalar Python is several times faster than
numpy's per-call overhead, and this runs 16 times per control step. A wrench is the tuple
``w = (U_F [N], (U_Mx, U_My, U_Mz) [N m], h_z [kg m^2/s], h_z_dot [N m])``: thrust along -z
body, moments about the CG in body FRD (eq. 14), rotor momentum about body z and its rate
(non-zero only while the motor lag spins rotors up or down). The readable, term-by-term form
of the same equations is the tests' oracle (src/coquad_sim/test/test_physics_kernel.py),
equal to ~1e-12.

The RK4 step is also compiled (``rk4_kernel.c``, built with the package): the same double
operations in the same order, so the same results bit for bit, at about 0.8 us a step
against 13 (docs/decisions/0019). ``make_rk4`` returns it when it is built and agrees with
the Python step on a test state, else the Python step (``COQUAD_PYTHON_KERNEL=1`` asks for
the Python step).
"""

from __future__ import annotations

from dataclasses import dataclass
import os
import warnings

import numpy as np

from coquad_model.model import VehicleModel


@dataclass(frozen=True)
class RigidBody:
    """Mass, gravity and inertia (row-major 3x3 tuples, and the inverse) of the system."""

    mass_kg: float
    gravity_m_s2: float
    inertia_kg_m2: tuple[float, ...]
    inertia_inv: tuple[float, ...]

    @classmethod
    def from_model(cls, model: VehicleModel) -> RigidBody:
        """Take mass and the full inertia tensor from ``VehicleModel`` (never recomputed)."""
        inertia = np.asarray(model.mass.inertia_kg_m2, dtype=float)
        return cls(mass_kg=float(model.mass.mass_kg),
                   gravity_m_s2=float(model.vehicle.gravity_m_s2),
                   inertia_kg_m2=tuple(float(v) for v in inertia.ravel()),
                   inertia_inv=tuple(float(v) for v in np.linalg.inv(inertia).ravel()))


def _make_rates(body: RigidBody):
    """``rates(qw, qx, qy, qz, p, q, r, w, fe) -> (a_ned (3), q_dot (4), w_dot (3))``: the
    state derivative without its position row (which is the velocity)."""
    inv_m, grav = 1.0 / body.mass_kg, body.gravity_m_s2
    i0, i1, i2, i3, i4, i5, i6, i7, i8 = body.inertia_kg_m2
    j0, j1, j2, j3, j4, j5, j6, j7, j8 = body.inertia_inv

    def rates(qw, qx, qy, qz, p, q, r, w, fe):
        # R @ (0, 0, -T): minus T times the third column of R(q); external force; gravity
        t = -w[0]
        ax = (t * 2.0 * (qx * qz + qw * qy) + fe[0]) * inv_m
        ay = (t * 2.0 * (qy * qz - qw * qx) + fe[1]) * inv_m
        az = (t * (1.0 - 2.0 * (qx * qx + qy * qy)) + fe[2]) * inv_m + grav
        # I w_dot = M - h_dot e_z - w x (I w + h e_z)
        h_z = w[2]
        lx = i0 * p + i1 * q + i2 * r
        ly = i3 * p + i4 * q + i5 * r
        lz = i6 * p + i7 * q + i8 * r + h_z
        m = w[1]
        mx = m[0] - (q * lz - r * ly)
        my = m[1] - (r * lx - p * lz)
        mz = m[2] - w[3] - (p * ly - q * lx)
        # q_dot = 0.5 q (x) (0, w)
        return (ax, ay, az,
                0.5 * (-qx * p - qy * q - qz * r), 0.5 * (qw * p + qy * r - qz * q),
                0.5 * (qw * q + qz * p - qx * r), 0.5 * (qw * r + qx * q - qy * p),
                j0 * mx + j1 * my + j2 * mz, j3 * mx + j4 * my + j5 * mz,
                j6 * mx + j7 * my + j8 * mz)

    return rates


def make_derivative(body: RigidBody):
    """``derivative(x, w, force_ext_ned_n) -> list of 13 floats``: the time derivative of the
    state under wrench ``w`` (see module) and external force [N] (world NED); eq. 12-16 in
    full nonlinear body-rate form (errata 5-6)."""
    rates = _make_rates(body)

    def derivative(x, w, fe):
        return [x[3], x[4], x[5], *rates(*x[6:13], w, fe)]

    return derivative


def make_rk4(body: RigidBody, compiled: bool | None = None):
    """One classical RK4 step of the kernel, fused for the hot path (no per-stage lists).

    Returns ``rk4(x, h, w0, wm, w1, force_ext_ned_n) -> list of 13 floats`` (not normalised),
    where ``w0``, ``wm``, ``w1`` are the wrenches at the start, middle and end of the step.
    ``compiled``: True the compiled step (ImportError if it is not built), False the Python
    one, None the compiled one if it is built and agrees (see the module), else Python's.
    """
    python = _make_python_rk4(body)
    if compiled is False or (compiled is None and os.environ.get("COQUAD_PYTHON_KERNEL")):
        return python
    try:
        from coquad_model.rk4_kernel import Rk4
    except ImportError:
        if compiled:
            raise
        return python
    fast = Rk4(1.0 / body.mass_kg, body.gravity_m_s2, body.inertia_kg_m2, body.inertia_inv)
    if compiled is None and fast(*_PROBE) != python(*_PROBE):
        warnings.warn("coquad_model.rk4_kernel disagrees with the Python RK4 step (built with "
                      "other floating-point flags?): the Python step is used", RuntimeWarning,
                      stacklevel=2)
        return python
    return fast


#: a state, step and wrenches (motor lag, rotor momentum, wind) that use every term
_PROBE = ([0.3, -1.2, -4.0, 0.5, -0.25, 0.125, 0.97, 0.11, -0.17, 0.13, 0.7, -0.4, 0.3], 1e-3,
          (21.0, (0.12, -0.31, 0.013), 0.002, -0.05), (21.5, (0.1, -0.3, 0.012), 0.0021, -0.04),
          (22.0, (0.08, -0.29, 0.011), 0.0022, -0.03), (0.7, -0.4, 1.1))


def _make_python_rk4(body: RigidBody):
    f = _make_rates(body)

    def rk4(x, h, w0, wm, w1, fe):
        px, py, pz, vx, vy, vz, qw, qx, qy, qz, p, q, r = x
        hh = 0.5 * h
        a = f(qw, qx, qy, qz, p, q, r, w0, fe)
        v2x, v2y, v2z = vx + hh * a[0], vy + hh * a[1], vz + hh * a[2]
        b = f(qw + hh * a[3], qx + hh * a[4], qy + hh * a[5], qz + hh * a[6],
              p + hh * a[7], q + hh * a[8], r + hh * a[9], wm, fe)
        v3x, v3y, v3z = vx + hh * b[0], vy + hh * b[1], vz + hh * b[2]
        c = f(qw + hh * b[3], qx + hh * b[4], qy + hh * b[5], qz + hh * b[6],
              p + hh * b[7], q + hh * b[8], r + hh * b[9], wm, fe)
        v4x, v4y, v4z = vx + h * c[0], vy + h * c[1], vz + h * c[2]
        d = f(qw + h * c[3], qx + h * c[4], qy + h * c[5], qz + h * c[6],
              p + h * c[7], q + h * c[8], r + h * c[9], w1, fe)
        h6 = h / 6.0
        out = [px + h6 * (vx + 2.0 * (v2x + v3x) + v4x),
               py + h6 * (vy + 2.0 * (v2y + v3y) + v4y),
               pz + h6 * (vz + 2.0 * (v2z + v3z) + v4z)]
        out += [s + h6 * (k1 + 2.0 * (k2 + k3) + k4)
                for s, k1, k2, k3, k4 in zip(x[3:], a, b, c, d)]
        return out

    return rk4
