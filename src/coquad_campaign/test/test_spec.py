"""Campaign files: factors, designs, stable case ids and seeds, launcher arguments. Pure."""

from __future__ import annotations

import pytest

from coquad_campaign import spec

BASE = {"scenario": "setpoint", "duration_s": 5, "set": {"sim:failsafe": "hold"}}


def campaign(**kw):
    return spec.from_dict({"base": BASE, **kw})


def test_grid_crosses_lists_and_ranges_with_repetitions():
    c = campaign(factors={"controller": ["tlqr", "pd"],
                          "**:vehicle.payload.mass_kg": {"range": [0.3, 0.9], "num": 3}},
                 repeat=2)
    assert len(c.cases) == 12
    assert len({k.id for k in c.cases}) == 12
    assert len({k.seed for k in c.cases}) == 12
    masses = sorted({k.factors["**:vehicle.payload.mass_kg"] for k in c.cases})
    assert masses == pytest.approx([0.3, 0.6, 0.9])
    case = c.cases[0]
    assert case.argv[:4] == ["--scenario", "setpoint", "--controller", "tlqr"]
    assert "--set" in case.argv and "sim:failsafe=\"hold\"" in case.argv
    assert f"sim:seed={case.seed}" in case.argv


def test_ids_and_draws_are_stable_and_do_not_depend_on_other_levels():
    a = campaign(factors={"controller": ["tlqr", "pd"],
                          "sim:disturbance.gust_std_n": {"uniform": [0.0, 1.0]}}, seed=3)
    b = campaign(factors={"controller": ["tlqr", "pd"],
                          "sim:disturbance.gust_std_n": {"uniform": [0.0, 1.0]}}, seed=3)
    assert [(k.id, k.seed, k.argv) for k in a.cases] == [(k.id, k.seed, k.argv) for k in b.cases]
    wider = campaign(factors={"controller": ["tlqr", "pd", "tlqr2"][:3],
                              "sim:disturbance.gust_std_n": {"uniform": [0.0, 1.0]}}, seed=3)
    assert {k.id for k in a.cases} <= {k.id for k in wider.cases}
    other_seed = campaign(factors={"controller": ["tlqr"]}, seed=4)
    assert other_seed.cases[0].id not in {k.id for k in a.cases}


def test_sampled_design_with_vector_element_and_clipped_normal():
    c = campaign(design="sample", samples=20,
                 factors={"sim:disturbance.force_ned_n[1]": {"uniform": [-2.0, 2.0]},
                          "sim:disturbance.gust_std_n": {"normal": [0.1, 1.0], "min": 0.0},
                          "controller": ["tlqr", "pd"]})
    assert len(c.cases) == 20
    for k in c.cases:
        assert k.factors["sim:disturbance.gust_std_n"] >= 0.0
        force = next(a for a in k.argv if a.startswith("sim:disturbance.force_ned_n="))
        x, y, z = (float(v) for v in force.split("=")[1].strip("[]").split(","))
        assert x == 0.0 and z == 0.0 and -2.0 <= y <= 2.0
    assert {k.controller for k in c.cases} == {"tlqr", "pd"}


def test_paired_controllers_meet_the_same_draws_and_air():
    wind = {"uniform": [-5.0, 5.0]}
    grid = campaign(factors={"controller": ["tlqr", "pd"], "sim:wind.velocity_ned_m_s[0]": wind,
                             "**:vehicle.payload.mass_kg": [0.3, 0.6]}, paired=["controller"])
    assert len(grid.cases) == 4 and len({k.id for k in grid.cases}) == 4
    by = {(k.controller, k.factors["**:vehicle.payload.mass_kg"]): k for k in grid.cases}
    for m in (0.3, 0.6):
        t, p = by["tlqr", m], by["pd", m]
        assert t.seed == p.seed and f"sim:seed={t.seed}" in p.argv
        w = "sim:wind.velocity_ned_m_s[0]"
        assert t.factors[w] == p.factors[w]
    assert by["tlqr", 0.3].seed != by["tlqr", 0.6].seed
    sampled = campaign(design="sample", samples=3, paired=["controller"],
                       factors={"controller": ["tlqr", "pd"],
                                "sim:wind.velocity_ned_m_s[1]": wind})
    assert len(sampled.cases) == 6 and {k.controller for k in sampled.cases} == {"tlqr", "pd"}
    draws = {}
    for k in sampled.cases:
        draws.setdefault(k.seed, set()).add(k.factors["sim:wind.velocity_ned_m_s[1]"])
    assert len(draws) == 3 and all(len(v) == 1 for v in draws.values())
    unpaired = campaign(factors={"controller": ["tlqr", "pd"]})
    assert len({k.seed for k in unpaired.cases}) == 2     # not paired unless asked


def test_explicit_sim_seed_is_kept():
    c = campaign(factors={"sim:seed": [5, 6]})
    assert [a for k in c.cases for a in k.argv if a.startswith("sim:seed")] == \
        ["sim:seed=5", "sim:seed=6"]


def test_the_vehicle_is_a_base_option_and_a_factor():
    c = spec.from_dict({"base": {**BASE, "vehicle": "square4"},
                        "factors": {"controller": ["tlqr", "pd"]}})
    assert all(k.argv[k.argv.index("--vehicle") + 1] == "square4" for k in c.cases)
    c = campaign(factors={"vehicle": ["beam2", "hexagon6"]})
    assert [k.argv[k.argv.index("--vehicle") + 1] for k in c.cases] == ["beam2", "hexagon6"]
    assert [k.factors["vehicle"] for k in c.cases] == ["beam2", "hexagon6"]


@pytest.mark.parametrize("doc, word", [
    ({"base": {"speed": 1}}, "base.speed"),
    ({"factors": {"x": 3}}, "factors.x"),
    ({"design": "latin"}, "design"),
    ({"design": "sample"}, "samples"),
    ({"colour": 1}, "colour"),
    ({"factors": {"controller": []}}, "empty"),
    ({"factors": {"controller": ["tlqr"]}, "paired": ["mass"]}, "paired"),
])
def test_bad_files_are_one_line_naming_the_key(doc, word):
    with pytest.raises(spec.CampaignError, match=word):
        spec.from_dict(doc)


def test_plant_faults_in_the_base_and_as_a_factor():
    c = spec.from_dict({"base": {**BASE, "faults": ["at 3 s: agent 1 rotor 2 thrust 0.5"]},
                        "factors": {"faults": [[], ["at 2 s: agent 2 off",
                                                    "at 4 s: agent 1 link lost"]]}})
    assert [k.factors["faults"] for k in c.cases] == [
        "none", "at 2 s: agent 2 off; at 4 s: agent 1 link lost"]      # the factor replaces
    assert 'sim:faults=[]' in c.cases[0].argv
    assert 'sim:faults=["at 2 s: agent 2 off", "at 4 s: agent 1 link lost"]' in c.cases[1].argv
    only_base = spec.from_dict({"base": {**BASE, "faults": ["agent 2 off"]}})
    assert 'sim:faults=["agent 2 off"]' in only_base.cases[0].argv


@pytest.mark.parametrize("doc, named", [
    ({"base": {**BASE, "faults": "agent 2 off"}}, "base.faults: a list of faults"),
    ({"base": BASE, "factors": {"faults": ["agent 2 off"]}}, "factors.faults: a list of faults"),
    ({"base": BASE, "factors": {"faults": [["at -1 s: agent 2 off"]]}},
     r"factors.faults\[0\]: 'at -1 s: agent 2 off': at -1 s: the time must be >= 0"),
])
def test_bad_plant_faults_are_refused_by_name(doc, named):
    with pytest.raises(spec.CampaignError, match=named):
        spec.from_dict(doc)


def test_a_bundle_may_set_base_options_and_faults():
    c = spec.from_dict({"base": {**BASE, "vehicle": "square4"}, "factors": {"case": [
        {"name": "hold", "set": {}},
        {"name": "beam, circle, lost", "vehicle": "beam2", "scenario": "circle",
         "faults": ["at 5 s: agent 1 off"], "set": {"sim:failsafe": "hold"}}]}})
    hold, lost = c.cases
    assert hold.factors["case"] == "hold" and "--vehicle" in hold.argv
    assert hold.argv[hold.argv.index("--vehicle") + 1] == "square4"
    assert lost.scenario == "circle" and lost.argv[lost.argv.index("--vehicle") + 1] == "beam2"
    assert 'sim:faults=["at 5 s: agent 1 off"]' in lost.argv
    assert "sim:failsafe=\"hold\"" in lost.argv
    with pytest.raises(spec.CampaignError, match="unknown \\['color'\\]"):
        spec.from_dict({"base": BASE, "factors": {"case": [{"name": "x", "color": 1,
                                                             "set": {}}]}})


def _profiles(case) -> list[str]:
    return [case.argv[i + 1] for i, a in enumerate(case.argv) if a == "--profile"]


def test_launcher_profiles_in_the_base_as_a_factor_and_in_a_bundle():
    c = spec.from_dict({"base": {**BASE, "profile": "detector"},
                        "factors": {"profile": [[], "wind", ["wind", "realtime"]]}})
    assert [_profiles(k) for k in c.cases] == [["detector"], ["detector", "wind"],
                                               ["detector", "wind", "realtime"]]
    assert [k.factors["profile"] for k in c.cases] == ["none", "wind", "wind+realtime"]
    assert len({k.id for k in c.cases}) == 3
    listed = spec.from_dict({"base": {**BASE, "profile": ["wind", "./mine.yaml"]}})
    assert _profiles(listed.cases[0]) == ["wind", "./mine.yaml"]
    bundled = spec.from_dict({"base": BASE, "factors": {"form": [
        {"name": "paper", "set": {}},
        {"name": "integral", "profile": "wind", "set": {"controller:pd.ki": [3.0, 10.0, 0.7,
                                                                           5.0]}}]}})
    paper, integral = bundled.cases
    assert _profiles(paper) == [] and _profiles(integral) == ["wind"]
    assert integral.factors["form"] == "integral"
    # the profiles come before --set, which wins over them
    assert integral.argv.index("--profile") < integral.argv.index("--set")
    assert "controller:pd.ki=[3.0, 10.0, 0.7, 5.0]" in integral.argv
    assert _profiles(spec.from_dict({"base": BASE}).cases[0]) == []


@pytest.mark.parametrize("doc, named", [
    ({"base": {**BASE, "profile": 3}}, "base.profile: a profile's name or path"),
    ({"base": BASE, "factors": {"profile": [["wind", 2]]}}, "factors.profile: a profile's"),
    ({"base": BASE, "factors": {"f": [{"name": "x", "profile": {"a": 1}, "set": {}}]}},
     "factors.f.profile: a profile's"),
])
def test_a_bad_profile_value_is_refused_by_name(doc, named):
    with pytest.raises(spec.CampaignError, match=named):
        spec.from_dict(doc)
