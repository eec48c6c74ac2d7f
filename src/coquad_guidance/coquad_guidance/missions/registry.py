"""The mission registry: every mission the system flies, one ``MissionSpec`` each.

To add a mission: write its module (a ``MissionSpec`` named ``SPEC``, see
``coquad_guidance.missions.base``), add it to ``_MODULES`` below, and give it a test and its
docs. The guidance, the launcher's ``--scenario``, the analysis, the verdict, the report and
the campaigns read what they need of it from here.
"""

from __future__ import annotations

from coquad_guidance.missions import circle, figure8, setpoint, waypoints
from coquad_guidance.missions.base import MissionSpec

_MODULES = (setpoint, circle, waypoints, figure8)

#: name -> spec, in registration order (the first is the default mission)
REGISTRY: dict[str, MissionSpec] = {m.SPEC.name: m.SPEC for m in _MODULES}
#: the mission names (``--scenario`` choices)
MISSIONS: tuple[str, ...] = tuple(REGISTRY)
DEFAULT_MISSION = MISSIONS[0]
#: [s] simulated time a run of each mission needs with the default parameters (launcher default)
DEFAULT_DURATION_S: dict[str, float] = {n: s.default_duration_s for n, s in REGISTRY.items()}


def spec(name: str) -> MissionSpec:
    """The registered mission ``name``; ``KeyError`` naming the choices if there is none."""
    try:
        return REGISTRY[name]
    except KeyError:
        raise KeyError(f"no mission {name!r}; registered: {', '.join(MISSIONS)}") from None


def specs() -> tuple[MissionSpec, ...]:
    """Every registered mission, in registration order."""
    return tuple(REGISTRY.values())


def own_parameters() -> tuple:
    """The ``ParameterSpec`` the missions declare themselves (guidance schema)."""
    return tuple(p for s in specs() for p in s.parameters if not isinstance(p, str))


def tolerance_defaults() -> dict[str, float]:
    """Every mission's verdict tolerances, name -> default (a name shared by two missions
    must have one default)."""
    out: dict[str, float] = {}
    for s in specs():
        for t in s.tolerances:
            if out.setdefault(t.name, t.default) != t.default:
                raise ValueError(f"tolerance {t.name}: two defaults ({out[t.name]}, "
                                 f"{t.default})")
    return out


def summary_columns() -> dict:
    """summary.csv column -> value of a run's metrics, of every mission."""
    return {k: f for s in specs() for k, f in s.summary.items()}


def infer(segments: list) -> str:
    """The mission of a record that does not say: the first that recognises its set-point
    segments, else the default."""
    return next((s.name for s in specs() if s.recognises and s.recognises(segments)),
                DEFAULT_MISSION)
