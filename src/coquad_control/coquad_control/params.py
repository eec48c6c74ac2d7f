"""ROS parameter schemas of the ``controller`` and ``allocator`` nodes, and their validation.

Pure python (``ParameterSpec`` from coquad_model; ``control_rate_hz`` is the shared
``coquad_model.params.CONTROL_RATE``): the nodes declare these with descriptors;
``controller_config`` / ``allocator_config`` turn ``{name: value}`` into validated configs
(raising ``ValueError`` naming the parameter). Defaults equal ``config/coquad.yaml``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from coquad_control.allocation_core import AllocationCore
from coquad_control.allocator import Allocator, AllocatorConfig
from coquad_control.controller_core import PD_KD, PD_KP, ControllerConfig
from coquad_control.fault_detection import DetectorConfig, ResidualDetector
from coquad_control.laws import PdGains
from coquad_control.lqr_design import (
    ALTITUDE_Q_DIAG,
    ALTITUDE_R,
    ATTITUDE_Q_DIAG,
    ATTITUDE_R_DIAG,
    TlqrWeights,
)
from coquad_model.model import VehicleModel
from coquad_model.params import CONTROL_RATE, VEHICLE_PARAMETERS, ParameterSpec
from coquad_model.schema import from_parameters, specs_of
from coquad_model.validation import floats


def _in_flight(spec: ParameterSpec) -> ParameterSpec:
    """Every controller parameter may change in flight (the node re-designs the law and
    refuses, keeping the old one, what it cannot fly); a float is >= 0."""
    return replace(spec, dynamic=True,
                   min_value=0.0 if isinstance(spec.default, float) else None)


CONTROLLER_PARAMETERS: tuple[ParameterSpec, ...] = tuple(map(_in_flight, (
    ParameterSpec("controller", "tlqr", "control law: 'tlqr' (eq. 34) or 'pd' (eq. 22-24)"),
    ParameterSpec("tlqr.design", "discrete",
                  "'discrete' (dlqr on the ZOH model at control_rate_hz, errata 17) or "
                  "'continuous' (lqr, eq. 28-31; refused if its sampled loop is unstable)"),
    ParameterSpec("tlqr.attitude_q_diag", list(ATTITUDE_Q_DIAG),
                  "diag of Q, attitude (phi, phi_dot, theta, theta_dot, psi, psi_dot), eq. 35"),
    ParameterSpec("tlqr.attitude_r_diag", list(ATTITUDE_R_DIAG),
                  "diag of R, attitude (U2, U3, U4), eq. 36"),
    ParameterSpec("tlqr.altitude_q_diag", list(ALTITUDE_Q_DIAG),
                  "diag of Q, altitude (z, z_dot), eq. 37"),
    ParameterSpec("tlqr.altitude_r", ALTITUDE_R, "R, altitude (U1), eq. 38"),
    ParameterSpec("tlqr.integral", False,
                  "LQI form (integral.py, not in the paper): integral of the angle and z "
                  "errors; false: eq. 34 as designed in the paper"),
    ParameterSpec("tlqr.attitude_qi_diag", [1.0, 1.0, 1.0],
                  "diag of Q_i, integrals of the (phi, theta, psi) errors (tlqr.integral)"),
    ParameterSpec("tlqr.altitude_qi", 1.0, "Q_i, integral of the z error (tlqr.integral)"),
    ParameterSpec("pd.kp", list(PD_KP),
                  "PD proportional gains (roll, pitch, yaw [N m/rad], altitude [N/m]); "
                  "from python -m coquad_control.tune_pd"),
    ParameterSpec("pd.kd", list(PD_KD),
                  "PD derivative gains (roll, pitch, yaw [N m s/rad], altitude [N s/m])"),
    ParameterSpec("pd.ki", [0.0, 0.0, 0.0, 0.0],
                  "PD integral gains (roll, pitch, yaw [N m/(rad s)], altitude [N/(m s)]); "
                  "zeros: eq. 22-24 as printed"),
    ParameterSpec("integral_limit", [6.0, 1.0, 4.0, 0.3],
                  "anti-windup bound of each integral term (U1 [N], Mx, My, Mz [N m]), TLQR "
                  "and PD"),
    ParameterSpec("integral_min_altitude_m", 0.05,
                  "[m] the integrators are held at zero below this altitude (on the ground)"),
    ParameterSpec("accel_feedforward", True,
                  "add I * euler_accel_d to the moments (reference acceleration feed-forward)"),
    ParameterSpec("min_tilt_cos", 0.5,
                  "lower bound of cos(phi) cos(theta) in the U_F tilt correction (errata 12)"),
    ParameterSpec("reference_timeout_s", 10.0,
                  "[s] wall time to wait for the reference of step k-1 before using the "
                  "newest: long, so a slow guidance keeps the run deterministic; after a "
                  "time-out the newest is used at once until references come again"),
    ParameterSpec("hold_timeout_s", 0.5,
                  "[s] sim time the last good command is held on non-finite input"),
    ParameterSpec("failsafe_thrust_ratio", 0.95,
                  "open-loop failsafe thrust (no usable state) as a fraction of M g"),
    ParameterSpec("failsafe_descent_rate_m_s", 0.5,
                  "[m/s] descent rate of the failsafe when the state is usable"),
))) + (
    ParameterSpec("lockstep", True,
                  "a state waits for the reference of step k-1 (reference_timeout_s): "
                  "deterministic; false (real time, set by the launcher's --mode): it takes "
                  "the newest reference at once, never waiting for guidance"),
)

ALLOCATOR_PARAMETERS: tuple[ParameterSpec, ...] = (   # all may change in flight
    ParameterSpec("mode", "weighted",
                  "'weighted' (D = W^-1 A^T (A W^-1 A^T)^-1, any layout) or 'paper' "
                  "(eq. 17 closed form, 2 agents on the x axis only)", dynamic=True),
    ParameterSpec("moment_force_weight_ratio", 0.0,
                  "omega_Mxy / omega_F of eq. 17 (w_M / w_F); 0 = 2 / l^2 (equal rotor effort)",
                  dynamic=True),
    ParameterSpec("yaw_reaction_compensation", True,
                  "with motor lag: the yaw set-point that makes drag plus the rotors' spin-up "
                  "reaction deliver the commanded yaw moment (yaw_reaction.py)", dynamic=True),
    ParameterSpec("desaturation", "scaling",
                  "a saturated command of a healthy vehicle: 'scaling' (yaw, then roll/pitch "
                  "scaled, then clipped) or 'priorities' (the constrained QP over every "
                  "rotor's limits, allocation_qp.py); with a fault always the QP",
                  dynamic=True),
)

#: how the allocator treats faults (fault_manager.py, fault_detection.py); set at the start
FAULT_PARAMETERS: tuple[ParameterSpec, ...] = (
    ParameterSpec("faults.detect", False,
                  "residual detection and isolation of rotor faults nobody reports "
                  "(fault_detection.py), from coquad/state and the rotor speeds allocated; "
                  "off by default: a plant unlike the believed vehicle (docs/faults.md) can "
                  "trip it"),
    ParameterSpec("faults.min_effectiveness", 0.2,
                  "[-] an isolated rotor that keeps less than this fraction of its thrust is "
                  "taken out of the allocation (its bounds zero)", 0.0, 0.99),
    *specs_of(DetectorConfig, "detector."),
)

#: everything each node declares: the vehicle, (the control rate,) its own
CONTROLLER_NODE_PARAMETERS: tuple[ParameterSpec, ...] = (
    *VEHICLE_PARAMETERS, CONTROL_RATE, *CONTROLLER_PARAMETERS)
ALLOCATOR_NODE_PARAMETERS: tuple[ParameterSpec, ...] = (*VEHICLE_PARAMETERS, CONTROL_RATE,
                                                        *ALLOCATOR_PARAMETERS,
                                                        *FAULT_PARAMETERS)


#: how ``TlqrWeights`` and ``ControllerConfig`` fields are filled: (parameter, conversion)
_TLQR_FIELDS = {f: (f"tlqr.{f}", conv) for f, conv in (
    ("attitude_q_diag", floats), ("attitude_r_diag", floats), ("altitude_q_diag", floats),
    ("altitude_r", float), ("design", str), ("integral", bool),
    ("attitude_qi_diag", floats), ("altitude_qi", float))}
_CORE_FIELDS = {
    "controller": ("controller", str), "rate_hz": ("control_rate_hz", float),
    "accel_feedforward": ("accel_feedforward", bool), "min_tilt_cos": ("min_tilt_cos", float),
    "hold_timeout_s": ("hold_timeout_s", float),
    "failsafe_thrust_ratio": ("failsafe_thrust_ratio", float),
    "failsafe_descent_rate_m_s": ("failsafe_descent_rate_m_s", float),
    "integral_limits": ("integral_limit", floats),
    "integral_min_altitude_m": ("integral_min_altitude_m", float)}


def controller_config(values: dict[str, Any]) -> ControllerConfig:
    """Validated ``ControllerConfig`` from parameter values (missing names: defaults)."""
    v = {p.name: p.default for p in (CONTROL_RATE, *CONTROLLER_PARAMETERS)}
    v.update({k: values[k] for k in values if k in v})
    weights = TlqrWeights(**{f: conv(v[name]) for f, (name, conv) in _TLQR_FIELDS.items()})
    return ControllerConfig(
        tlqr=weights, pd=PdGains(floats(v["pd.kp"]), floats(v["pd.kd"]), floats(v["pd.ki"])),
        **{f: conv(v[name]) for f, (name, conv) in _CORE_FIELDS.items()})


def allocator_config(values: dict[str, Any]) -> AllocatorConfig:
    """Validated ``AllocatorConfig`` from parameter values (missing names: defaults)."""
    v = {p.name: p.default for p in (CONTROL_RATE, *ALLOCATOR_PARAMETERS)}
    v.update({k: values[k] for k in values if k in v})
    return AllocatorConfig(mode=str(v["mode"]),
                           moment_force_weight_ratio=float(v["moment_force_weight_ratio"]),
                           yaw_reaction_compensation=v["yaw_reaction_compensation"],
                           dt_s=1.0 / float(v["control_rate_hz"]),
                           desaturation=str(v["desaturation"]))


def allocation_core(model: VehicleModel, values: dict[str, Any]) -> AllocationCore:
    """The allocator's step (``AllocationCore``) from its parameter values (missing names:
    defaults); raises ``ValueError`` naming the parameter."""
    config = allocator_config(values)
    v = {p.name: p.default for p in FAULT_PARAMETERS}
    v.update({k: values[k] for k in values if k in v})
    detector = (ResidualDetector(model, from_parameters(DetectorConfig, v, "detector."),
                                 1.0 / config.dt_s) if v["faults.detect"] else None)
    return AllocationCore(model, Allocator(model, config), detector,
                          float(v["faults.min_effectiveness"]))
