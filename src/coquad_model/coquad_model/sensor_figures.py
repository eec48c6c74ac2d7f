"""The sensor figures the simulated sensors and the estimator's model of them share. Pure.

Each is defined once, in its sensor kind's module (``coquad_model.sensor_kinds``, ``figures``:
default, unit, description); the sim declares them as ``sensing.<kind>.<name>``
(``coquad_sim.sensor_params``; noise bounds allow 0: the noise off), the estimator as
``<kind>.<name>`` with a positive lower bound (a filter needs a non-zero variance). On
hardware the estimator's are set from the sensors' data sheets.
"""

from __future__ import annotations

from coquad_model.schema import ParameterSpec
from coquad_model.sensor_kinds import KINDS

#: ``"<kind>.<name>"`` -> spec
FIGURES: dict[str, ParameterSpec] = {s.name: s for k in KINDS.values() for s in k.figures}


def figure(name: str) -> ParameterSpec:
    """The shared spec of ``"<kind>.<name>"`` (KeyError if it is not shared)."""
    return FIGURES[name]
