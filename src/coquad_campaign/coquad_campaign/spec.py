"""The campaign file (YAML) and its cases. Pure: no ROS, no flight.

    name: robustness
    base:                      # one flight, as the launcher's options
      scenario: setpoint       # --scenario
      controller: tlqr         # --controller
      duration_s: 40           # --duration
      vehicle: square4         # --vehicle (optional): a shipped vehicle file's name, or a path
                               #   (relative to the working directory); or agents: N (--agents,
                               #   N agents along the beam)
      sensing: mocap           # --sensing (optional; ideal: the plant's state, no estimator)
      profile: wind            # --profile (optional): a launcher profile's name or path, or a
                               #   list of them (composed in order; `set` wins over them)
      faults: ["at 30 s: agent 2 off"]   # plant faults (optional): sim:faults, the text form
                               #   of coquad_sim.faults
      set:                     # any parameter, as --set NODE:NAME=VALUE
        sim:failsafe: hold
    factors:                   # what varies: a name of `base` or NODE:NAME (NAME[i]: element i)
      controller: [tlqr, pd]                          # a list of values
      vehicle: [beam2, square4, hexagon6]             # vehicle files (names or paths)
      "**:vehicle.payload.mass_kg": {range: [0.3, 0.9], num: 3}   # evenly spaced, ends included
      "sim:disturbance.force_ned_n[0]": {uniform: [-2.0, 2.0]}    # a random draw per case
      "sim:disturbance.gust_std_n": {normal: [0.5, 0.2], min: 0.0}
      profile: [[], wind, [wind, detector]]          # profiles (a name, a list or []), after
                                                      #   base.profile (in the summary: joined
                                                      #   with "+", "none" for [])
      faults:                                         # a list of fault lists, one per case
        - []                                          #   (in the summary: joined with "; ",
        - ["at 30 s: agent 2 off"]                    #   "none" for no fault)
        - ["at 30 s: agent 1 rotor 3 stops"]
      condition:                                      # a bundle: several parameters at once,
        - {name: calm, set: {}}                       #   named (the name is the factor's value
        - {name: wind, set: {"sim:wind.velocity_ned_m_s": [-5.0, 0.0, 0.0]}}   # in the summary)
        - {name: lost, scenario: circle, faults: ["at 55 s: agent 3 off"], set: {}}
        - {name: integral, profile: wind, set: {}}    #   and base options, faults or profiles
    design: grid               # grid: every combination of the list/range factors;
    samples: 20                #   sample: `samples` cases, every factor drawn (lists, ranges:
                               #   uniformly among their values)
    repeat: 1                  # repetitions of each case (each its own id and seed)
    paired: [controller]       # list factors that do not enter the seed: cases that differ
                               #   only in them meet the same draws and the same air (common
                               #   random numbers: TLQR and PD compared on equal terms); in a
                               #   sampled design every sample is flown once per value
    seed: 0                    # the campaign's seed: with the factors, every case's seed
    figures: false             # each case's figures (the campaign report has its own)
    record: true               # each case's run.mcap

Every case has a stable id: a hash of the base, its factor values before any draw (grid
point or sample index), its repetition and the campaign seed; its seed is derived from the id.
Random factors are drawn from that seed, and the sim's ``seed`` (noise, gusts) is the case's
seed unless a factor or the base sets ``sim:seed``. A case is its launcher arguments
(``Case.argv``): re-flown alone, in-process or in the graph, it gives the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import hashlib
import itertools
import json
from pathlib import Path
import re
from typing import Any

import numpy as np
import yaml

from coquad_campaign.profiles import profile_args, set_args
from coquad_guidance.missions.registry import DEFAULT_MISSION

#: base keys -> launcher option
OPTIONS = {"scenario": "--scenario", "controller": "--controller", "duration_s": "--duration",
           "agents": "--agents", "vehicle": "--vehicle", "mode": "--mode",
           "sensing": "--sensing"}
#: the plant faults of a case (base key and factor): the sim's ``faults`` parameter
FAULTS, FAULTS_PARAMETER = "faults", "sim:faults"
#: the launcher profiles of a case (base key, factor and bundle key): ``--profile``, in order
PROFILE = "profile"
DESIGNS = ("grid", "sample")
_INDEXED = re.compile(r"^(?P<name>[^\[\]]+)\[(?P<i>\d+)\]$")
_KEYS = {"name", "base", "factors", "design", "samples", "repeat", "seed", "figures", "record",
         "description", "paired"}


#: cases a campaign may have unless asked for more (``--max-cases``)
MAX_CASES = 10_000


class CampaignError(ValueError):
    """The campaign file is invalid: one line naming the key."""


def _template(name: str):
    """The value whose type the factor ``name`` takes: the base option's, or the schema
    default of NODE:NAME (of one element for NAME[i]); None if not known."""
    if name == "agents":
        return 2
    if name == "duration_s":
        return 1.0
    if ":" not in name:
        return None
    from coquad_bringup.schema import default_of
    m = _INDEXED.match(name)
    node, _, pname = (m.group("name") if m else name).partition(":")
    d = default_of(node, pname)
    if m:
        return d[0] if isinstance(d, (list, tuple)) and d else None
    return d


@dataclass(frozen=True)
class Factor:
    """One varied quantity: ``values`` (list or range) or a ``draw`` (uniform/normal)."""

    name: str
    values: tuple | None = None
    draw: tuple | None = None           # ("uniform", lo, hi) or ("normal", mean, std)
    bounds: tuple = (None, None)         # clip of a normal draw

    @property
    def random(self) -> bool:
        return self.draw is not None

    def sample(self, rng: np.random.Generator):
        if self.values is not None:
            return self.values[int(rng.integers(len(self.values)))]
        kind, a, b = self.draw
        v = float(rng.uniform(a, b) if kind == "uniform" else rng.normal(a, b))
        lo, hi = self.bounds
        if lo is not None:
            v = max(v, float(lo))
        return min(v, float(hi)) if hi is not None else v


@dataclass
class Case:
    id: str
    seed: int
    factors: dict[str, Any]              # factor name -> value flown
    argv: list[str]                      # the launcher's arguments (no --out)
    controller: str
    scenario: str
    repetition: int = 0


@dataclass
class Campaign:
    name: str
    base: dict[str, Any]
    factors: list[Factor]
    design: str = "grid"
    samples: int = 0
    repeat: int = 1
    seed: int = 0
    figures: bool = False
    record: bool = True
    paired: tuple[str, ...] = ()
    cases: list[Case] = field(default_factory=list)


def _factor(name: str, spec) -> Factor:
    where = f"factors.{name}"
    if isinstance(spec, list):
        if not spec:
            raise CampaignError(f"{where}: an empty list")
        return Factor(name, values=tuple(spec))
    if not isinstance(spec, dict):
        raise CampaignError(f"{where}: a list, or a mapping with values, range, uniform or "
                            "normal")
    if "values" in spec:
        return _factor(name, list(spec["values"]))
    if "range" in spec:
        lo, hi = (float(v) for v in spec["range"])
        num = int(spec.get("num", 2))
        if num < 1:
            raise CampaignError(f"{where}.num: must be >= 1")
        values = np.linspace(lo, hi, num).tolist()
        template = _template(name)
        if isinstance(template, int) and not isinstance(template, bool):
            # an integer parameter (sim:seed, agents) gets integers, or a clear refusal
            if any(not float(v).is_integer() for v in np.round(values, 9)):
                raise CampaignError(f"{where}: {name} is an integer; range {lo:g}..{hi:g} in "
                                    f"{num} values gives {', '.join(f'{v:g}' for v in values)}")
            values = [int(round(v)) for v in values]
        return Factor(name, values=tuple(values))
    for kind in ("uniform", "normal"):
        if kind in spec:
            a, b = (float(v) for v in spec[kind])
            if kind == "uniform" and b < a:
                raise CampaignError(f"{where}.uniform: [low, high] with low <= high, got "
                                    f"[{a:g}, {b:g}]")
            if kind == "normal" and b < 0:
                raise CampaignError(f"{where}.normal: [mean, std] with std >= 0, got "
                                    f"[{a:g}, {b:g}]")
            return Factor(name, draw=(kind, a, b), bounds=(spec.get("min"), spec.get("max")))
    raise CampaignError(f"{where}: needs values, range, uniform or normal")


def load(path: str | Path, max_cases: int = MAX_CASES) -> Campaign:
    """Read and check a campaign file; its cases are in ``Campaign.cases``."""
    try:
        doc = yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}
    except (OSError, yaml.YAMLError) as exc:
        raise CampaignError(f"{path}: {str(exc).splitlines()[0]}") from None
    return from_dict(doc, default_name=Path(path).stem, max_cases=max_cases)


def count_cases(c: Campaign) -> int:
    """The number of cases ``expand`` makes, without making them."""
    fixed = [f for f in c.factors if not f.random and
             (c.design == "grid" or f.name in c.paired)]
    n = c.samples if c.design == "sample" else 1
    for f in fixed:
        n *= len(f.values)
    return n * c.repeat


def from_dict(doc: dict, default_name: str = "campaign", max_cases: int = MAX_CASES) -> Campaign:
    if not isinstance(doc, dict):
        raise CampaignError("a campaign file is a mapping (base, factors, ...)")
    unknown = set(doc) - _KEYS
    if unknown:
        raise CampaignError(f"unknown key {sorted(unknown)[0]!r}; keys are {sorted(_KEYS)}")
    base = dict(doc.get("base") or {})
    for key in base:
        if key not in OPTIONS and key not in ("set", FAULTS, PROFILE):
            raise CampaignError(f"base.{key}: unknown; use one of {sorted(OPTIONS)}, "
                                f"{FAULTS}, {PROFILE} or set")
    factors = [_factor(str(k), v) for k, v in (doc.get("factors") or {}).items()]
    c = Campaign(name=str(doc.get("name", default_name)), base=base, factors=factors,
                 design=str(doc.get("design", "grid")), samples=int(doc.get("samples", 0)),
                 repeat=int(doc.get("repeat", 1)), seed=int(doc.get("seed", 0)),
                 figures=bool(doc.get("figures", False)), record=bool(doc.get("record", True)),
                 paired=tuple(str(n) for n in (doc.get("paired") or ())))
    by_name = {f.name: f for f in factors}
    for name in c.paired:
        if name not in by_name or by_name[name].random:
            raise CampaignError(f"paired: {name!r} is not a list or range factor")
    if c.design not in DESIGNS:
        raise CampaignError(f"design: must be one of {DESIGNS}, got {c.design!r}")
    if c.design == "sample" and c.samples < 1:
        raise CampaignError("samples: a sampled design needs samples >= 1")
    if c.repeat < 1:
        raise CampaignError("repeat: must be >= 1")
    n = count_cases(c)
    if n > max_cases:
        raise CampaignError(f"{n} cases, more than {max_cases}: give --max-cases {n} to fly "
                            "them all")
    c.cases = expand(c)
    return c


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"))


def _points(c: Campaign) -> list[dict]:
    """The design points before any random draw: {factor: value} (grid) or {"#sample": i}
    crossed with the paired factors (sample)."""
    if c.design == "sample":
        paired = [f for f in c.factors if f.name in c.paired]
        return [{"#sample": i, **dict(zip(c.paired, combo))} for i in range(c.samples)
                for combo in itertools.product(*(f.values for f in paired))]
    fixed = [f for f in c.factors if not f.random]
    return [dict(zip((f.name for f in fixed), combo))
            for combo in itertools.product(*(f.values for f in fixed))]


def _digest(c: Campaign, point: dict, rep: int) -> str:
    key = _canonical({"base": c.base, "point": point, "rep": rep, "seed": c.seed})
    return hashlib.sha256(key.encode()).hexdigest()


def expand(c: Campaign) -> list[Case]:
    cases = []
    for point in _points(c):
        unpaired = {k: v for k, v in point.items() if k not in c.paired}
        for rep in range(c.repeat):
            # the id from the whole point; the seed without the paired factors, so that their
            # cases meet the same draws
            case_id = _digest(c, point, rep)[:10]
            seed = int(_digest(c, unpaired, rep)[:8], 16) % (2**31 - 1)
            rng = np.random.default_rng(seed)
            values = {k: v for k, v in point.items() if k != "#sample"}
            for f in c.factors:
                if f.name not in values and (f.random or c.design == "sample"):
                    values[f.name] = f.sample(rng)
            cases.append(make_case(case_id, seed, c.base, values, rep))
    return cases


def _set_value(sets: dict, name: str, value) -> None:
    m = _INDEXED.match(name)
    if not m:
        sets[name] = value
        return
    base_name, i = m.group("name"), int(m.group("i"))
    if base_name not in sets:
        node, _, pname = base_name.partition(":")
        from coquad_bringup.schema import default_of
        d = default_of(node, pname)
        if not isinstance(d, (list, tuple)):
            raise CampaignError(f"factors.{name}: {base_name} is " + (
                "not a parameter of any node" if d is None else "not a list parameter"))
        sets[base_name] = list(d)
    vec = list(sets[base_name])
    if not 0 <= i < len(vec):
        raise CampaignError(f"factors.{name}: {base_name} has {len(vec)} elements "
                            f"(indices 0..{len(vec) - 1})")
    vec[i] = value
    sets[base_name] = vec


def _faults(value, where: str) -> list[str]:
    """A case's plant faults: a list of fault texts, each of the sim's form (its agent's range
    is checked when the case is planned, with the vehicle)."""
    from coquad_sim.faults import FaultError, parse_all
    if not isinstance(value, (list, tuple)):
        raise CampaignError(f"{where}: a list of faults (texts such as 'at 30 s: agent 2 "
                            f"off'), got {value!r}")
    try:
        parse_all(value, None, where)
    except FaultError as exc:
        raise CampaignError(str(exc)) from None
    return list(value)


def _profiles(value, where: str) -> list[str]:
    """A case's launcher profiles: a name (or path), a list of them, or none ([] or null);
    whether each exists is checked when the case is planned."""
    names = [] if value is None else [value] if isinstance(value, str) else value
    if not (isinstance(names, (list, tuple)) and all(isinstance(n, str) and n for n in names)):
        raise CampaignError(f"{where}: a profile's name or path, or a list of them, got "
                            f"{value!r}")
    return list(names)


def make_case(case_id: str, seed: int, base: dict, values: dict, rep: int = 0) -> Case:
    """A case from the base and its factor values (names of ``OPTIONS``, ``faults``,
    ``profile`` or NODE:NAME[i])."""
    options = {k: v for k, v in base.items() if k in OPTIONS}
    sets = dict(base.get("set") or {})
    profiles = _profiles(base.get(PROFILE), f"base.{PROFILE}")
    if FAULTS in base:
        sets[FAULTS_PARAMETER] = _faults(base[FAULTS], f"base.{FAULTS}")
    shown = dict(values)
    for name, v in values.items():
        if name in OPTIONS:
            options[name] = v
        elif name == FAULTS:
            sets[FAULTS_PARAMETER] = _faults(v, f"factors.{FAULTS}")
            shown[name] = "; ".join(v) or "none"
        elif name == PROFILE:
            chosen = _profiles(v, f"factors.{PROFILE}")
            profiles += chosen
            shown[name] = "+".join(chosen) or "none"
        elif isinstance(v, dict) and "set" in v:      # a bundle of parameters (and options)
            extra = set(v) - {"name", "set", FAULTS, PROFILE, *OPTIONS}
            if not isinstance(v["set"], dict) or ":" in name or extra:
                raise CampaignError(f"factors.{name}: a bundle is {{name: ..., set: "
                                    "{NODE:NAME: value, ...}, and base options, faults or "
                                    "profile}"
                                    + (f"; unknown {sorted(extra)}" if extra else ""))
            for k, bv in v["set"].items():
                _set_value(sets, str(k), bv)
            options.update({k: bv for k, bv in v.items() if k in OPTIONS})
            if FAULTS in v:
                sets[FAULTS_PARAMETER] = _faults(v[FAULTS], f"factors.{name}.{FAULTS}")
            profiles += _profiles(v.get(PROFILE), f"factors.{name}.{PROFILE}")
            shown[name] = str(v.get("name", _canonical(v["set"])))
        elif ":" in name:
            _set_value(sets, name, v)
        else:
            raise CampaignError(f"factors.{name}: a base option ({sorted(OPTIONS)}), "
                                f"{FAULTS} or NODE:NAME")
    if not any(k.partition(":")[2] == "seed" and k.partition(":")[0] in ("sim", "**")
               for k in sets):
        sets["sim:seed"] = seed
    argv = []
    for k, opt in OPTIONS.items():
        if k in options:
            argv += [opt, str(options[k])]
    argv += profile_args(profiles)
    argv += set_args({k: sets[k] for k in sorted(sets)})
    return Case(case_id, seed, shown, argv, str(options.get("controller", "tlqr")),
                str(options.get("scenario", DEFAULT_MISSION)), rep)
