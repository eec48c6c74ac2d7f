"""Named profiles: ``--profile NAME|PATH`` -> the parameters and launcher options of one
documented form (the wind-rejecting integral form, the real-time set-up, ...).

A profile file is YAML with a ``description`` (what the form is, where its results are),
``set`` (``NODE:NAME: value``, as ``--set NODE:NAME=VALUE``) and, where the form needs them,
``options``: launcher options, the keys of ``OPTIONS``. The shipped ones are this package's
``config/profiles/NAME.yaml``; ``--profile NAME`` takes a shipped one, anything else is a path
to one (as ``--vehicle``).

Several profiles compose in order: a later profile's parameter or option wins over an earlier
one's. ``--set`` wins over every profile, an option given on the command line over a profile's
(``apply_options``); ``--params`` and ``--vehicle`` are under them. Each parameter is checked
as a ``--set`` is (``overrides.check_item``: a known node, no launcher option's, declared by
the node's schema), then its value against its spec, naming the profile file; the plan checks
every node's values as a whole (``schema.check_values``). run.json records each profile as
flown (``Profile.record``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from coquad_bringup import config
from coquad_bringup.schema import UsageError, did_you_mean

#: a profile's launcher options: key -> (the ``LaunchRequest`` field, the command line's option)
OPTIONS = {"mode": ("mode", "--mode"), "sensing": ("sensing", "--sensing"),
           "fifo": ("fifo", "--fifo"), "cpu_latency": ("cpu_latency_us", "--cpu-latency"),
           "pin_chain": ("pin_chain", "--pin-chain"), "without": ("without", "--without")}
_KEYS = ("description", "set", "options")


@dataclass(frozen=True)
class Profile:
    """One profile file, read and checked: ``name`` as given (a shipped name or a path)."""

    name: str
    path: Path
    description: str
    sets: dict[str, Any]          # "NODE:NAME" -> value, typed as the node's schema
    options: dict[str, Any]       # OPTIONS key -> value

    def items(self) -> list[tuple[str, str, Any]]:
        """The parameters as ``(node, name, value)``, in the file's order."""
        return [(*key.split(":", 1), value) for key, value in self.sets.items()]

    def record(self) -> dict:
        """What run.json keeps of it."""
        return {"name": self.name, "file": str(self.path), "description": self.description,
                "set": dict(self.sets), "options": dict(self.options)}


def names() -> tuple[str, ...]:
    """The shipped profiles, sorted."""
    return config.shipped(config.profiles_dir())


def resolve(spec: str) -> Path:
    """The file ``--profile spec`` names: a shipped profile's, else the path ``spec``; raises
    ``UsageError`` listing the shipped ones."""
    return config.shipped_or_path("--profile", spec, config.profiles_dir())


def load(spec: str) -> Profile:
    """Read and check the profile ``spec`` names; raises ``UsageError``, one line starting
    with ``--profile SPEC (FILE)``, naming what is wrong."""
    from coquad_bringup.overrides import read_named_yaml
    path = resolve(spec)
    where, doc = read_named_yaml("--profile", spec, path)
    if not isinstance(doc, dict) or set(doc) - set(_KEYS):
        extra = sorted(set(doc) - set(_KEYS)) if isinstance(doc, dict) else []
        raise UsageError(f"{where}: a profile is a mapping of {', '.join(_KEYS)}"
                         + (f"; unknown key {extra[0]!r}" if extra else ""))
    description = doc.get("description")
    if not isinstance(description, str) or not description.strip():
        raise UsageError(f"{where}: needs a description (what the form is, where it is "
                         "documented)")
    sets, options = doc.get("set") or {}, doc.get("options") or {}
    if not isinstance(sets, dict) or not isinstance(options, dict):
        raise UsageError(f"{where}: set and options are mappings (NODE:NAME: value; "
                         f"{', '.join(OPTIONS)})")
    return Profile(spec, path, " ".join(description.split()),
                   {str(k): _parameter(str(k), v, where) for k, v in sets.items()},
                   {str(k): _option(str(k), v, where) for k, v in options.items()})


def load_all(specs) -> tuple[Profile, ...]:
    return tuple(load(s) for s in specs)


def _parameter(key: str, value, where: str):
    """One ``NODE:NAME: value`` of a profile: checked as a ``--set`` is, typed, in bounds."""
    from coquad_bringup import schema
    from coquad_bringup.overrides import check_item, typed_like
    from coquad_model.schema import check_value
    node, sep, name = key.partition(":")
    if not (sep and node and name):
        raise UsageError(f"{where}: set {key!r}: expected NODE:NAME")
    check_item(node, name, where)
    typed = typed_like(value, schema.default_of(node, name))
    spec = schema.spec_of(node, name)
    if spec is not None:
        try:
            check_value(spec, typed)
        except (ValueError, TypeError) as exc:
            raise UsageError(f"{where}: {node}: {exc}") from None
    return typed


def _option(key: str, value, where: str):
    """One launcher option of a profile, of the command line's type and choices."""
    from coquad_ros.graph import NODE_NAMES, SENSING_PROFILES
    from coquad_sim.config import MODES
    if key not in OPTIONS:
        hint = did_you_mean(key, OPTIONS)
        raise UsageError(f"{where}: options.{key}: not a profile option{hint}; they are "
                         f"{', '.join(OPTIONS)}")
    option = OPTIONS[key][1]
    choices = {"mode": MODES, "sensing": SENSING_PROFILES}.get(key)
    if choices is not None and value not in choices:
        raise UsageError(f"{where}: {option} {value!r}: must be one of {', '.join(choices)}")
    if key in ("fifo", "cpu_latency") and (not isinstance(value, int) or isinstance(value, bool)):
        raise UsageError(f"{where}: {option} {value!r}: must be an integer")
    if key == "pin_chain" and not isinstance(value, bool):
        raise UsageError(f"{where}: {option} {value!r}: must be true or false")
    if key == "without":
        if not (isinstance(value, list) and all(n in NODE_NAMES for n in value)):
            raise UsageError(f"{where}: {option} {value!r}: must be a list of nodes "
                             f"({', '.join(NODE_NAMES)})")
        return tuple(value)
    return value


def options_of(specs) -> dict[str, Any]:
    """The ``LaunchRequest`` fields the profiles' options give, composed in order."""
    out: dict[str, Any] = {}
    for p in load_all(specs):
        out.update({OPTIONS[k][0]: v for k, v in p.options.items()})
    return out


def apply_options(fields: dict[str, Any], specs) -> dict[str, Any]:
    """``fields`` (``LaunchRequest`` keyword arguments, None or empty where the command line
    gave nothing) with the profiles' options where the command line gave none."""
    out = dict(fields)
    for name, value in options_of(specs).items():
        if out.get(name) in (None, ()):
            out[name] = value
    return out
