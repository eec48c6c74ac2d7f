"""Reproducible tuning of the PD controller (eq. 22-24): ``python -m coquad_control.tune_pd``.

The paper tunes its PD "by Ziegler-Nichols" and gives no result. This script runs the
experiment on the pure core (``laws.pd_law``) against the linearised plant of every axis
(``J e_dd = u`` with ``J = I_X, I_Y, I_Z`` or ``M``), sampled with a zero-order hold at the
control rate, and reports what it finds:

1. **Ziegler-Nichols ultimate gain.** A P controller on a double integrator has no ultimate
   gain: continuous, every gain oscillates undamped; sampled, every gain is unstable. With the
   PD structure the derivative time must be fixed first; tying it to the ultimate period by
   the ZN rule itself (``Td = c Tu``) and iterating the gain sweep gives either no stabilising
   gain at all (classic PD rule, ``Td = Tu/8 < dt/2``) or an ultimate period of ``2 dt`` (the
   "no overshoot" rule ``Td = Tu/3``): the only lag in the loop is the sample-and-hold, so the
   "ultimate point" is the Nyquist frequency, not a property of the vehicle. Gains from it
   saturate the rotors on any step. Both outcomes are printed.
2. **Adopted procedure (documented replacement).** Critically damped PD (``zeta = 1``, no
   overshoot for a set-point step with the derivative on the measurement): ``Kp`` is the largest
   gain whose initial command for a design step (``ATTITUDE_STEP_RAD`` per angle,
   ``ALTITUDE_STEP_M``) uses ``AUTHORITY_FRACTION`` of the authority left at hover on that axis
   (computed with the allocator and the rotor limits), ``Kd = 2 sqrt(Kp J)``. The script then
   checks the sampled closed loop and simulates the step through ``pd_law`` to report rise time
   (10-90 %), overshoot and peak command.

The gains it prints are the defaults of ``coquad_control.params`` and ``config/coquad.yaml``.
"""

from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from coquad_control.allocator import Allocator, feasible_scale
from coquad_control.laws import PdGains, pd_law
from coquad_control.lqr_design import zoh
from coquad_model.layout import make_reference, make_state
from coquad_model.model import VehicleModel
from coquad_model.params import DEFAULT_CONTROL_RATE_HZ
from coquad_model.vehicle import VehicleDescription

ATTITUDE_STEP_RAD = 0.2       # design step for roll, pitch, yaw (11.5 deg)
ALTITUDE_STEP_M = 1.0         # design step for altitude
AUTHORITY_FRACTION = 0.5      # share of the hover authority the step's first command may use
AXES = ("roll", "pitch", "yaw", "altitude")


def _radius(j: float, kp: float, kd: float, dt_s: float) -> tuple[float, complex]:
    ad, bd = zoh(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0 / j]]), dt_s)
    ev = np.linalg.eigvals(ad - bd @ np.array([[kp, kd]]))
    i = int(np.argmax(np.abs(ev)))
    return float(abs(ev[i])), complex(ev[i])


def ultimate_point(j: float, td_s: float, dt_s: float) -> tuple[float, float] | None:
    """Gain sweep (bisection) for the PD ``Kp (e + Td e_dot)`` on the sampled plant ``J``.

    Returns ``(Ku, Tu)``: the gain where the sampled loop loses stability and the period of
    the critical eigenvalue; ``None`` if no gain stabilises the loop.
    """
    lo, hi = 1e-9 * j, j
    if _radius(j, lo * 10, lo * 10 * td_s, dt_s)[0] >= 1.0:
        return None
    while _radius(j, hi, hi * td_s, dt_s)[0] < 1.0:
        hi *= 2.0
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        if _radius(j, mid, mid * td_s, dt_s)[0] < 1.0:
            lo = mid
        else:
            hi = mid
        if hi / lo < 1.0 + 1e-12:
            break
    angle = abs(np.angle(_radius(j, hi, hi * td_s, dt_s)[1]))
    return lo, (2.0 * math.pi * dt_s / angle if angle > 0 else math.inf)


def ziegler_nichols(j: float, dt_s: float, kp_rule: float, td_rule: float,
                    iterations: int = 50) -> dict:
    """Iterate ``Td = td_rule * Tu`` with the gain sweep; apply ``Kp = kp_rule * Ku``."""
    td = 10.0 * dt_s
    for _ in range(iterations):
        up = ultimate_point(j, td, dt_s)
        if up is None:
            return {"ku": None, "tu": None, "kp": None, "kd": None}
        td_new = td_rule * up[1]
        if abs(td_new - td) < 1e-12:
            break
        td = td_new
    kp = kp_rule * up[0]
    return {"ku": up[0], "tu": up[1], "kp": kp, "kd": kp * td}


def hover_authority(model: VehicleModel) -> tuple[float, float, float, float]:
    """Largest ``|U_i|`` on each axis added to the hover command within the rotor limits.

    Roll, pitch, yaw moments [N m] (positive direction; the layouts here are symmetric) and
    the thrust margin [N] ``min(U_F,max - M g, M g)`` (up and down equally).
    """
    alloc = Allocator(model)
    q = model.vehicle.quad
    lo, hi = q.rotor_speed_min_rad_s**2, q.rotor_speed_max_rad_s**2
    w2 = alloc.squared_speed_response
    base = w2[:, 0] * model.weight_n
    out = []
    for i in (1, 2, 3):
        probe = 1.0
        s = feasible_scale(base, w2[:, i] * probe, lo, hi)
        while s >= 1.0:
            probe *= 2.0
            s = feasible_scale(base, w2[:, i] * probe, lo, hi)
        out.append(s * probe)
    out.append(min(alloc.thrust_max_n - model.weight_n, model.weight_n))
    return tuple(out)


def adopted_gains(model: VehicleModel) -> PdGains:
    """Critically damped PD sized by the hover authority (procedure 2 of the module)."""
    inertia = model.principal_inertia_kg_m2
    js = (*inertia, model.mass.mass_kg)
    steps = (ATTITUDE_STEP_RAD,) * 3 + (ALTITUDE_STEP_M,)
    auth = hover_authority(model)
    kp = [AUTHORITY_FRACTION * a / s for a, s in zip(auth, steps)]
    kd = [2.0 * math.sqrt(k * j) for k, j in zip(kp, js)]
    return PdGains(tuple(_round(k) for k in kp), tuple(_round(k) for k in kd))


def _round(v: float) -> float:
    return float(f"{v:.3g}")


def step_metrics(model: VehicleModel, gains: PdGains, axis: int, step: float, dt_s: float,
                 duration_s: float = 6.0) -> dict:
    """Step of ``step`` on ``axis`` through ``pd_law`` on the sampled linear plant.

    Returns rise time (10-90 %) [s], overshoot [%], steady-state error, peak |command|.
    """
    inertia = model.principal_inertia_kg_m2
    j = (*inertia, model.mass.mass_kg)[axis]
    law = pd_law(gains, inertia_kg_m2=inertia, mass_kg=model.mass.mass_kg,
                 gravity_m_s2=model.vehicle.gravity_m_s2, thrust_max_n=1e9)
    ad, bd = zoh(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0 / j]]), dt_s)
    x = np.zeros(2)
    ref = make_reference()
    if axis < 3:
        ref[axis] = step
    else:
        ref[9] = -step                  # altitude up = z down negative
    u, e = [0.0] * 4, [0.0] * 8
    ys, peak = [], 0.0
    for _ in range(int(round(duration_s / dt_s))):
        s = make_state()
        if axis < 3:
            s[6 + axis], s[9 + axis] = x
        else:
            s[2], s[5] = x
        law.compute(s, ref, u, e)
        cmd = u[1 + axis] if axis < 3 else -(u[0] - model.weight_n)   # deviation along +z
        peak = max(peak, abs(cmd))
        x = ad @ x + bd[:, 0] * cmd
        ys.append(x[0] if axis < 3 else -x[0])
    return response_metrics(np.array(ys), step, dt_s) | {"peak_command": peak}


def response_metrics(y: np.ndarray, step: float, dt_s: float) -> dict:
    """Rise time 10-90 % [s], overshoot [%] and final error of a step response ``y``."""
    n = y / step
    i10 = int(np.argmax(n >= 0.1))
    i90 = int(np.argmax(n >= 0.9))
    rise = (i90 - i10) * dt_s if n.max() >= 0.9 else math.inf
    return {"rise_time_s": rise, "overshoot_pct": max(0.0, 100.0 * (n.max() - 1.0)),
            "final_error": float(step - y[-1])}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rate-hz", type=float, default=DEFAULT_CONTROL_RATE_HZ,
                    help="control rate [Hz]")
    args = ap.parse_args(argv)
    dt = 1.0 / args.rate_hz
    model = VehicleModel.from_description(VehicleDescription())
    js = (*model.principal_inertia_kg_m2, model.mass.mass_kg)
    print(f"# PD tuning, default vehicle, {args.rate_hz:g} Hz (dt = {dt * 1e3:g} ms)")
    print("## 1. Ziegler-Nichols ultimate-gain sweep on the sampled plant")
    for name, rule in (("classic PD (Kp=0.8Ku, Td=Tu/8)", (0.8, 0.125)),
                       ("no overshoot (Kp=0.2Ku, Td=Tu/3)", (0.2, 1.0 / 3.0))):
        print(f"### {name}")
        for axis, j in zip(AXES, js):
            r = ziegler_nichols(j, dt, *rule)
            if r["ku"] is None:
                print(f"  {axis:8s} J={j:.4g}: no stabilising gain (Td < dt/2)")
            else:
                print(f"  {axis:8s} J={j:.4g}: Ku={r['ku']:.4g} Tu={r['tu'] * 1e3:.3g} ms "
                      f"(= {r['tu'] / dt:.2f} dt) -> Kp={r['kp']:.4g} Kd={r['kd']:.4g}")
    print("## 2. Adopted: critically damped, sized by hover authority")
    auth = hover_authority(model)
    gains = adopted_gains(model)
    steps = (ATTITUDE_STEP_RAD,) * 3 + (ALTITUDE_STEP_M,)
    for i, axis in enumerate(AXES):
        m = step_metrics(model, gains, i, steps[i], dt)
        print(f"  {axis:8s} authority={auth[i]:.4g} Kp={gains.kp[i]:.4g} Kd={gains.kd[i]:.4g} "
              f"rise={m['rise_time_s']:.3f} s overshoot={m['overshoot_pct']:.2f} % "
              f"peak={m['peak_command']:.4g} final_err={m['final_error']:.2e} "
              f"radius={_radius(js[i], gains.kp[i], gains.kd[i], dt)[0]:.5f}")
    print(f"pd.kp: {list(gains.kp)}")
    print(f"pd.kd: {list(gains.kd)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
