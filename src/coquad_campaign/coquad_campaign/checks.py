"""A campaign's parameters checked before the first flight, as the launcher checks them.

The base alone, then every value of every factor (a list's or range's values; a draw's ends,
or its mean and bounds) through the launcher's own checks (``case.plan_of``): an unknown node
or parameter, a value of the wrong type or out of range is refused with the factor and the
value named, before anything flies. Each value is checked once, beside one value of each other
factor (not every combination: one that fails only in another combination is that case's
crash).
"""

from __future__ import annotations

from coquad_campaign.spec import Campaign, CampaignError, Factor, make_case


def probe_values(f: Factor) -> list:
    """The values of ``f`` that are checked."""
    if f.values is not None:
        return list(f.values)
    kind, a, b = f.draw
    lo, hi = f.bounds
    ends = [a, b] if kind == "uniform" else [a]
    ends += [float(x) for x in (lo, hi) if x is not None]

    def clip(v: float) -> float:
        v = max(v, float(lo)) if lo is not None else v
        return min(v, float(hi)) if hi is not None else v
    return [clip(v) for v in ends]


def _shown(name: str, v) -> str:
    from coquad_model.schema import number
    return f"{name} = {v.get('name', v) if isinstance(v, dict) else number(v)}"


def _refusal(c: Campaign, values: dict) -> str:
    """Why the case of the base with ``values`` would not fly ('' if it would)."""
    from coquad_bringup.schema import UsageError
    from coquad_campaign.case import plan_of
    try:
        plan_of(make_case("check", 0, c.base, values).argv)
    except (UsageError, ValueError) as exc:
        return str(exc).splitlines()[0]
    return ""


def check(c: Campaign) -> None:
    """Raise ``CampaignError`` naming the first factor (or the base) a case would fail on.

    Probe k sets every factor to its k-th checked value (cycling the shorter ones): as many
    probes as the longest factor has values. A probe refused is taken apart factor by factor
    to name the one at fault."""
    why = _refusal(c, {})
    if why:
        raise CampaignError(f"base: {why}")
    values = {f.name: probe_values(f) for f in c.factors}
    for k in range(max((len(v) for v in values.values()), default=0)):
        probe = {name: vs[k % len(vs)] for name, vs in values.items()}
        if not _refusal(c, probe):
            continue
        for name, v in probe.items():
            why = _refusal(c, {name: v})
            if why:
                raise CampaignError(f"factors.{_shown(name, v)}: {why}")
        raise CampaignError("factors " + ", ".join(_shown(n, v) for n, v in probe.items())
                            + f" together: {_refusal(c, probe)}")
