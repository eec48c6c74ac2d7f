"""The launcher's installed configuration: the default parameters file, the shipped vehicle
and profile files and the Fast DDS participant profile of the graph's processes, all in this
package's share directory; and a run's own copy of that profile where the installed one does
not name its report topics."""

from __future__ import annotations

from collections.abc import Iterable, MutableMapping
from pathlib import Path

from ament_index_python.packages import get_package_share_directory

#: Fast DDS reads its XML profiles from the first of these that is set (3.x, then 2.x's name)
FASTDDS_PROFILE_VARIABLES = ("FASTDDS_DEFAULT_PROFILES_FILE", "FASTRTPS_DEFAULT_PROFILES_FILE")
#: a run's own Fast DDS profile, in its output directory (``run_fastdds_profile``)
RUN_FASTDDS_PROFILE = "fastdds.xml"     # rundir.RESULTS names it too
_FASTDDS_NS = "http://www.eprosima.com"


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
    from coquad_bringup.schema import UsageError, did_you_mean
    names = shipped(directory)
    if spec in names:
        return directory / f"{spec}.yaml"
    path = Path(spec)
    if path.is_file():
        return path
    hint = did_you_mean(spec, names)
    kind = option.removeprefix("--")
    raise UsageError(f"{option} {spec}: no shipped {kind} of that name and no such file"
                     f"{hint}; shipped: {', '.join(names)}")


def fastdds_profile_file() -> Path:
    """config/fastdds.xml: discovery, the writers' acknowledgements and the report writers'
    heartbeat (the file says why)."""
    return _share() / "fastdds.xml"


def middleware_environment(env: MutableMapping[str, str]) -> str:
    """Point ``env`` at coquad's Fast DDS profile unless it names one already; return the
    profile file in effect. Other middlewares ignore the variable."""
    for name in FASTDDS_PROFILE_VARIABLES:
        if env.get(name):
            return env[name]
    env[FASTDDS_PROFILE_VARIABLES[0]] = str(fastdds_profile_file())
    return env[FASTDDS_PROFILE_VARIABLES[0]]


def _named_writers(root) -> list:
    """The data writer profiles a writer gets by its topic's name (not the default one)."""
    return [w for w in root.iter(f"{{{_FASTDDS_NS}}}data_writer")
            if w.get("is_default_profile") != "true"]


def fastdds_profile_for(report_topics: Iterable[str]) -> str:
    """The installed profile with one report writer profile per topic of ``report_topics``
    (fully qualified) in place of its own, each a copy of its first: rmw_fastrtps picks a
    writer's profile by its topic's name, so a namespace or an agent beyond those the file
    names would otherwise get the default writer's heartbeat, acknowledged in about 26 ms
    instead of 6 (docs/decisions/0012-agent-status-heartbeat.md)."""
    import copy
    import xml.etree.ElementTree as ET

    ET.register_namespace("", _FASTDDS_NS)
    root = ET.parse(fastdds_profile_file()).getroot()
    (profiles,) = root.findall(f"{{{_FASTDDS_NS}}}profiles")
    named = _named_writers(root)
    for w in named:
        profiles.remove(w)
    for topic in report_topics:
        w = copy.deepcopy(named[0])
        w.set("profile_name", topic)
        profiles.append(w)
    ET.indent(root)
    note = (f"<!-- the launcher's copy of {fastdds_profile_file()} for one run: the same "
            "profiles, the agents' report writers those of the run's topics -->\n")
    return ('<?xml version="1.0" encoding="UTF-8" ?>\n' + note
            + ET.tostring(root, encoding="unicode") + "\n")


def run_fastdds_profile(in_effect: str, report_topics: Iterable[str]) -> str | None:
    """The profile a run writes for its own report topics (``fastdds_profile_for``), or None:
    the profile ``in_effect`` is not the installed one (the user's choice, kept) or names
    every topic already."""
    import xml.etree.ElementTree as ET

    installed = fastdds_profile_file()
    if Path(in_effect).resolve() != installed.resolve():
        return None
    topics = list(report_topics)
    named = {w.get("profile_name") for w in _named_writers(ET.parse(installed).getroot())}
    return None if named.issuperset(topics) else fastdds_profile_for(topics)
