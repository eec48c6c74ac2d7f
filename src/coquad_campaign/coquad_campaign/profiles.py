"""The launcher's named profiles (``--profile``) and ``--set`` items as a case's arguments.

The profiles are the launcher's shipped files (coquad_bringup's ``config/profiles/NAME.yaml``,
read by ``coquad_bringup.profiles``): a campaign names them (``base.profile``, a ``profile``
factor or bundle key) and a case flies ``--profile NAME``, so its run.json records the
profile. ``WIND`` is the integral form of docs/robustness.md (``wind.yaml`` says why each
value); ``sets_of`` gives a profile's parameters, read from its file.
"""

from __future__ import annotations

import json

#: the wind-rejecting integral form of docs/robustness.md (campaigns/wind.yaml, wind_sweep.yaml)
WIND = "wind"


def set_args(sets: dict[str, object]) -> tuple[str, ...]:
    """Parameters as launcher arguments: ``("--set", "node:name=value", ...)``."""
    out: list[str] = []
    for key, value in sets.items():
        out += ["--set", f"{key}={json.dumps(value)}"]
    return tuple(out)


def profile_args(names) -> tuple[str, ...]:
    """Profiles as launcher arguments: ``("--profile", NAME, ...)``, in order."""
    return tuple(a for name in names for a in ("--profile", str(name)))


def sets_of(name: str) -> dict[str, object]:
    """The parameters of the profile ``name`` (a shipped name or a path), from its file;
    raises ``coquad_bringup.schema.UsageError`` for one that is not valid."""
    from coquad_bringup.profiles import load
    return load(name).sets
