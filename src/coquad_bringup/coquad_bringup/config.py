"""The launcher's installed configuration: the default parameters file, the shipped vehicle
and profile files and the Fast DDS participant profile of the graph's processes, all in this
package's share directory."""

from __future__ import annotations

from collections.abc import MutableMapping
from pathlib import Path

from ament_index_python.packages import get_package_share_directory

#: Fast DDS reads its XML profiles from the first of these that is set (3.x, then 2.x's name)
FASTDDS_PROFILE_VARIABLES = ("FASTDDS_DEFAULT_PROFILES_FILE", "FASTRTPS_DEFAULT_PROFILES_FILE")


def _share() -> Path:
    return Path(get_package_share_directory("coquad_bringup")) / "config"


def default_params_file() -> Path:
    return _share() / "coquad.yaml"


def vehicles_dir() -> Path:
    """config/vehicles/: the shipped vehicle files (``vehicles``), ``NAME.yaml`` each."""
    return _share() / "vehicles"


def profiles_dir() -> Path:
    """config/profiles/: the shipped profiles (``profiles``), ``NAME.yaml`` each."""
    return _share() / "profiles"


def shipped(directory: Path) -> tuple[str, ...]:
    """The shipped files of ``directory`` (vehicles, profiles): their names, sorted."""
    return tuple(sorted(p.stem for p in directory.glob("*.yaml")))


def shipped_or_path(option: str, spec: str, directory: Path) -> Path:
    """The file ``option spec`` names (``--vehicle``, ``--profile``): the shipped
    ``directory/spec.yaml``, else the path ``spec``; raises ``UsageError`` listing the shipped
    ones."""
    import difflib

    from coquad_bringup.schema import UsageError
    names = shipped(directory)
    if spec in names:
        return directory / f"{spec}.yaml"
    path = Path(spec)
    if path.is_file():
        return path
    near = difflib.get_close_matches(spec, names, n=1, cutoff=0.6)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    kind = option.removeprefix("--")
    raise UsageError(f"{option} {spec}: no shipped {kind} of that name and no such file"
                     f"{hint}; shipped: {', '.join(names)}")


def fastdds_profile_file() -> Path:
    """config/fastdds.xml: announce every 1 s (the file says why)."""
    return _share() / "fastdds.xml"


def middleware_environment(env: MutableMapping[str, str]) -> str:
    """Point ``env`` at coquad's Fast DDS profile unless it names one already; return the
    profile file in effect. Other middlewares ignore the variable."""
    for name in FASTDDS_PROFILE_VARIABLES:
        if env.get(name):
            return env[name]
    env[FASTDDS_PROFILE_VARIABLES[0]] = str(fastdds_profile_file())
    return env[FASTDDS_PROFILE_VARIABLES[0]]
