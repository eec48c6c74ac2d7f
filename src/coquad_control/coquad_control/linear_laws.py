"""The paper's linear laws as registered factories: Tracking LQR (eq. 34) and PD (eq. 22-24).

Each designs or assembles its ``laws.FeedbackLaw`` and proves the sampled loop stable at the
control rate on the vehicle's inertia and mass (errata 17), or raises ``DesignError`` /
``ValueError`` with the parameter name and the reason: invalid weights, an unstabilisable
pair, or a gain whose ZOH-sampled closed loop is not stable.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from coquad_control.integral import (
    altitude_selector,
    angle_selector,
    design_tlqr_integral,
    sampled_radius,
)
from coquad_control.laws import FeedbackLaw, pd_law, tlqr_law
from coquad_control.lqr_design import (
    DesignError,
    altitude_model,
    attitude_model,
    design_tlqr,
    sampled_closed_loop_radius,
)

if TYPE_CHECKING:
    from coquad_control.controller_core import ControllerConfig
    from coquad_model.model import VehicleModel


def _law_arguments(model: VehicleModel, config: ControllerConfig) -> dict:
    return dict(inertia_kg_m2=model.principal_inertia_kg_m2, mass_kg=model.mass.mass_kg,
                gravity_m_s2=model.vehicle.gravity_m_s2,
                thrust_max_n=model.n_agents * model.vehicle.quad.thrust_max_n,
                accel_feedforward=config.accel_feedforward, min_tilt_cos=config.min_tilt_cos,
                dt_s=config.dt_s, integral_limits=config.integral_limits,
                integral_min_altitude_m=config.integral_min_altitude_m)


def _check_sampled_loop(law: FeedbackLaw, model: VehicleModel, config: ControllerConfig,
                        where: str) -> None:
    inertia, mass = model.principal_inertia_kg_m2, model.mass.mass_kg
    if law.has_integral:     # the augmented loop (integral.py), exactly as the law runs it
        k = law.k_int
        rho_att = sampled_radius(*attitude_model(inertia), angle_selector(),
                                 np.hstack([law.k_att, np.diag(k[:3])]), config.dt_s)
        rho_alt = sampled_radius(*altitude_model(mass), altitude_selector(),
                                 np.hstack([law.k_alt, [[k[3]]]]), config.dt_s)
    else:
        rho_att = sampled_closed_loop_radius(*attitude_model(inertia), law.k_att, config.dt_s)
        rho_alt = sampled_closed_loop_radius(*altitude_model(mass), law.k_alt, config.dt_s)
    if max(rho_att, rho_alt) >= 1.0:
        raise DesignError(
            f"{where}: the sampled closed loop at {config.rate_hz:g} Hz is unstable "
            f"(eigenvalue magnitude {max(rho_att, rho_alt):.3g} >= 1; errata 17)")


def build_tlqr(model: VehicleModel, config: ControllerConfig) -> FeedbackLaw:
    """Eq. 34 with the gains designed from ``config.tlqr`` (eq. 28-31 or the discrete design,
    errata 17; the LQI form of ``integral.py`` with ``tlqr.integral``)."""
    inertia, mass, w = model.principal_inertia_kg_m2, model.mass.mass_kg, config.tlqr
    gains = (design_tlqr_integral(inertia, mass, config.dt_s, w) if w.integral
             else design_tlqr(inertia, mass, config.dt_s, w))
    law = tlqr_law(gains, **_law_arguments(model, config), description=(
        f"controller tlqr ({w.design}, {config.rate_hz:g} Hz): "
        f"K_att={np.round(gains.attitude.k, 4).tolist()} "
        f"K_alt={np.round(gains.altitude.k, 4).tolist()}"))
    _check_sampled_loop(law, model, config, f"tlqr.design={w.design}, tlqr.integral={w.integral}")
    return law


def build_pd(model: VehicleModel, config: ControllerConfig) -> FeedbackLaw:
    """Eq. 22-24 with ``config.pd`` (+ hover feed-forward; ``pd.ki``: the PID form)."""
    law = pd_law(config.pd, **_law_arguments(model, config), description=(
        f"controller pd ({config.rate_hz:g} Hz): kp={list(config.pd.kp)} "
        f"kd={list(config.pd.kd)}"))
    _check_sampled_loop(law, model, config, "pd.kp/pd.kd/pd.ki")
    return law
