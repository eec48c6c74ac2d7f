"""A campaign's parameters checked before the first flight, as the launcher checks them.

The base alone, then the base with each value of each factor (a list's or range's values; a
draw's ends, or its mean and bounds), each through the launcher's own checks
(``case.plan_of``): an unknown node or parameter, a value of the wrong type or out of range is
refused with the factor and the value named, before anything flies. Values are checked one
factor at a time (the sum of the factors' values, not their product): a combination that only
fails together is that case's crash.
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


def check(c: Campaign) -> None:
    """Raise ``CampaignError`` naming the first factor (or the base) a case would fail on."""
    from coquad_bringup.schema import UsageError, number
    from coquad_campaign.case import plan_of
    probes: list[tuple[str, dict]] = [("base", {})]
    for f in c.factors:
        for v in probe_values(f):
            shown = v.get("name", v) if isinstance(v, dict) else number(v)
            probes.append((f"factors.{f.name} = {shown}", {f.name: v}))
    seen: set[tuple[str, ...]] = set()
    for where, values in probes:
        case = make_case("check", 0, c.base, values)
        if tuple(case.argv) in seen:
            continue
        seen.add(tuple(case.argv))
        try:
            plan_of(case.argv)
        except (UsageError, ValueError) as exc:
            raise CampaignError(f"{where}: {str(exc).splitlines()[0]}") from None
