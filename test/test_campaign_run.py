"""Campaigns end to end, in-process: a local campaign with its summary and report, a bad value
refused before any case flies, cases that fail reported without stopping the others, resume
after an interruption, a 4-case campaign on a local Ray instance, and one case from the
command line (``python -m coquad_campaign.fly``). Short flights (the mechanics, not the
missions)."""

from __future__ import annotations

import csv
import json

import pytest

from coquad_campaign import cli, execute, spec
from coquad_campaign import fly as fly_cli

BASE = {"scenario": "setpoint", "duration_s": 1.0}


def write_campaign(tmp_path, factors, **kw):
    path = tmp_path / "c.yaml"
    import yaml
    path.write_text(yaml.safe_dump({"name": "t", "base": BASE, "factors": factors,
                                    "record": False, **kw}))
    return path


def rows(out):
    with open(out / "summary.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_local_campaign_with_failing_cases(tmp_path):
    path = write_campaign(tmp_path, {"controller": ["tlqr", "pd"],
                                     "**:vehicle.payload.mass_kg": [0.3, 0.6],
                                     "sim:disturbance.gust_std_n": {"uniform": [0.0, 0.5]}},
                          design="grid")
    doc = spec.load(path)
    assert len(doc.cases) == 4
    # a value the schema refuses is refused before any case flies, naming it
    refused = tmp_path / "refused.yaml"
    import yaml
    d = yaml.safe_load(path.read_text())
    d["factors"]["**:vehicle.payload.mass_kg"] = [0.3, 0.6, -1.0]
    refused.write_text(yaml.safe_dump(d))
    assert cli.main([str(refused), "--out", str(tmp_path / "no"), "--no-figures"]) == \
        cli.EXIT_USAGE
    assert not (tmp_path / "no" / "summary.csv").exists()
    # cases the runner refuses when they fly (it flies lockstep only): reported as crashed,
    # the others flown
    extra = tmp_path / "c4.yaml"
    d = yaml.safe_load(path.read_text())
    d["factors"] = {"controller": ["tlqr", "pd"], "mode": ["lockstep", "realtime"]}
    extra.write_text(yaml.safe_dump(d))
    out = tmp_path / "out"
    code = cli.main([str(extra), "--out", str(out), "--workers", "2", "--no-figures"])
    table = rows(out)
    assert len(table) == 4
    assert code == cli.EXIT_FAILED
    for r in table:
        assert r["id"] and r["controller"] in ("tlqr", "pd") and r["status"]
        assert "final_horizontal_error_m" in r and "position_rms_m" in r
    bad = [r for r in table if r["mode"] == "realtime"]
    assert len(bad) == 2 and all(r["status"] == "crashed" for r in bad)
    assert all("lockstep only" in r["summary"] for r in bad)
    good = [r for r in table if r not in bad]
    assert all(r["status"] != "crashed" and r["position_rms_m"] for r in good)
    for r in good:
        m = json.loads((out / "cases" / r["id"] / "metrics.json").read_text())
        assert m["verdict"]["status"] == r["status"]
        assert (out / "cases" / r["id"] / "run.json").exists()
    report = (out / "report.md").read_text()
    assert "Controllers side by side" in report and "Worst cases" in report
    assert "coquad_launch.py" in report


def test_resume_after_an_interruption_flies_only_what_is_left(tmp_path):
    path = write_campaign(tmp_path, {"controller": ["tlqr", "pd"], "sim:seed": [1, 2]})
    camp = spec.load(path)
    out = tmp_path / "out"
    # "interrupted" after two cases; a third left a run directory without a result
    first = execute.run(camp.cases[:2], out, workers=1, record=False)
    execute.case_dir(out, camp.cases[2]).mkdir(parents=True)
    stamps = {c.id: (execute.case_dir(out, c) / execute.RESULT).stat().st_mtime_ns
              for c in camp.cases[:2]}
    lines = []
    results = execute.run(camp.cases, out, workers=1, record=False, say=lines.append)
    assert "2 done before, 2 to fly" in lines[0]
    assert [r["id"] for r in results] == [c.id for c in camp.cases]
    assert results[:2] == first
    for c in camp.cases[:2]:
        assert (execute.case_dir(out, c) / execute.RESULT).stat().st_mtime_ns == stamps[c.id]
    again = []
    execute.run(camp.cases, out, workers=1, say=again.append)
    assert "4 done before, 0 to fly" in again[0]


def test_four_case_campaign_on_a_local_ray_instance(tmp_path):
    """Ray and the process pool fly the same cases (a launcher profile as a factor too)."""
    ray = pytest.importorskip("ray")
    path = write_campaign(tmp_path, {"controller": ["tlqr", "pd"], "profile": [[], "wind"]})
    camp = spec.load(path)
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        results = execute.run(camp.cases, tmp_path / "ray", ray="local", record=False)
    finally:
        ray.shutdown()
    local = execute.run(camp.cases, tmp_path / "local", workers=2, record=False)
    assert len(results) == 4
    keys = ("status", "final_horizontal_error_m", "position_rms_m", "altitude_rms_m")
    assert [[r[k] for k in keys] for r in results] == [[r[k] for k in keys] for r in local]
    for where in ("ray", "local"):
        flown = {c.factors["profile"]: [p["name"] for p in json.loads(
            (execute.case_dir(tmp_path / where, c) / "run.json").read_text())["profiles"]]
            for c in camp.cases}
        assert flown == {"none": [], "wind": ["wind"]}, where


def test_one_case_from_the_command_line(tmp_path, capsys):
    """The launcher's arguments (``--out`` is the command's), the run directory the launcher
    writes (run.mcap included), the verdict's exit code."""
    out = tmp_path / "case"
    code = fly_cli.main(["--controller", "pd", "--duration", "1", "--no-report", "--out",
                         str(out)])
    verdict = json.loads((out / "metrics.json").read_text())["verdict"]
    assert code == verdict["exit_code"] == 6, verdict      # 1 s: far from the goal
    run = json.loads((out / "run.json").read_text())
    assert (run["controller"], run["duration_s"], run["runner"]) == ("pd", 1.0, "in-process")
    assert (out / "run.mcap").is_file() and (out / "launch_params.yaml").is_file()
    said = capsys.readouterr().out
    assert said.startswith("[coquad_campaign.fly] ") and f"-> {out} " in said, said
