"""The control-law protocol: what the controller core asks of a law each control period. Pure.

A law is anything with the methods of ``ControlLaw``; the core (``controller_core``) owns the
step protocol around it (no reference yet, non-finite inputs, hold, failsafe) and the law only
maps one control period's inputs to the system command:

* in: sim time ``t_s`` [s] of the state, the control period ``dt_s`` [s], the state ``x``
  (15 floats, ``coquad_model.layout``: CG position and velocity NED, ZYX Euler angles and
  their rates, body rates FRD) and the attitude/altitude reference ``ref`` (12 floats,
  ``coquad_model.layout``: the ``X_d`` of paper eq. 25 and 32 with acceleration
  feed-forward). Both finite: the core never gives a law a NaN.
* out: a ``LawOutput``: ``command`` = ``(U_F, U_Mx, U_My, U_Mz)``, the total thrust [N] along
  -z body and the moments [N m] about the system CG in the body frame FRD (paper eq. 14/19,
  what ``coquad/system_command`` carries and the allocator splits, eq. 17-18); ``error``: the
  8 tracking errors ``X - X_d`` (3 angles [rad], 3 angle rates [rad/s], z [m], z rate [m/s],
  what ``coquad/tracking_error`` carries); ``diagnostics``: any law-specific values, as
  ``(name, value)`` pairs.

A law that keeps state between periods (integrators, filters) clears it in ``reset`` (the
core calls it while the vehicle is held on the ground) and may continue from the law it
replaces in ``take_state`` (a parameter change in flight).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

if TYPE_CHECKING:
    from coquad_control.controller_core import ControllerConfig
    from coquad_model.model import VehicleModel

#: the number of tracking errors a law reports (``coquad_interfaces/TrackingError``)
N_ERRORS = 8


@dataclass(frozen=True)
class LawOutput:
    """One control period's answer (see the module docstring for units and frames)."""

    #: ``(U_F [N] along -z body, U_Mx, U_My, U_Mz [N m] body FRD)`` about the system CG
    command: tuple[float, float, float, float]
    #: ``X - X_d``: roll, pitch, yaw [rad], their rates [rad/s], z [m], z rate [m/s] (NED)
    error: tuple[float, ...]
    #: law-specific values (integrator states, ...) as ``(name, value)`` pairs
    diagnostics: tuple[tuple[str, float], ...] = ()


@runtime_checkable
class ControlLaw(Protocol):
    """What a control law implements (module docstring)."""

    def step(self, t_s: float, dt_s: float, x: Sequence[float], ref: Sequence[float]
             ) -> LawOutput:
        """The command for the state ``x`` at sim time ``t_s`` tracking ``ref``."""
        ...

    def reset(self) -> None:
        """Forget the state kept between periods (the vehicle is held on the ground)."""
        ...

    def take_state(self, previous: ControlLaw) -> None:
        """Continue from ``previous``'s internal state where compatible (a retune in flight);
        a no-op otherwise."""
        ...

    def describe(self) -> str:
        """One line for the node's log: the law and its gains."""
        ...


#: a law's factory: design the law for the vehicle and the configuration, prove it usable, or
#: raise ``ValueError`` (``lqr_design.DesignError`` is one) naming the parameter and the reason
LawFactory = Callable[["VehicleModel", "ControllerConfig"], ControlLaw]
