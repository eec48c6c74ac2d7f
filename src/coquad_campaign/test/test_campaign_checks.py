"""A campaign is refused before its first flight when a case could not fly; its workers die
with it; its --out is not another campaign's."""

from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import psutil
import pytest
import yaml

from coquad_campaign import cli, spec


def _campaign(factors: dict, **extra) -> dict:
    return {"name": "t", "base": {"scenario": "setpoint", "controller": "tlqr",
                                  "duration_s": 1.0}, "factors": factors, **extra}


def _refusal(doc: dict) -> str:
    from coquad_campaign import checks
    with pytest.raises(spec.CampaignError) as exc:
        checks.check(spec.from_dict(doc))
    return str(exc.value)


def test_a_grid_above_the_limit_is_refused_before_it_is_made(monkeypatch):
    doc = _campaign({f"sim:disturbance.force_ned_n[{i}]": {"range": [0, 1], "num": 100}
                     for i in range(3)})
    made = []
    monkeypatch.setattr(spec, "expand", lambda c: made.append(c) or [])
    with pytest.raises(spec.CampaignError, match="1000000 cases.*--max-cases 1000000"):
        spec.from_dict(doc)
    assert not made
    monkeypatch.undo()
    small = _campaign({"controller": ["tlqr", "pd"]}, repeat=3)
    assert spec.count_cases(spec.from_dict(small)) == len(spec.from_dict(small).cases) == 6
    with pytest.raises(spec.CampaignError, match="6 cases"):
        spec.from_dict(small, max_cases=5)


def test_a_range_on_an_integer_parameter_gives_integers():
    c = spec.from_dict(_campaign({"sim:seed": {"range": [1, 5], "num": 5}}))
    assert [case.factors["sim:seed"] for case in c.cases] == [1, 2, 3, 4, 5]
    assert all(isinstance(case.factors["sim:seed"], int) for case in c.cases)
    assert "sim:seed=3" in " ".join(c.cases[2].argv)
    with pytest.raises(spec.CampaignError, match="sim:seed is an integer"):
        spec.from_dict(_campaign({"sim:seed": {"range": [1, 2], "num": 3}}))


@pytest.mark.parametrize("factors, says", [
    ({"sim:no_such_parameter": [1.0]}, "no_such_parameter"),
    ({"sim:failsafe": ["hold", "no_such_mode"]}, "factors.sim:failsafe = 'no_such_mode'"),
    ({"sim:physics_rate_hz": {"uniform": [500.0, 1e9]}}, "physics_rate_hz"),
    ({"vehicle": ["square4", "sqare4"]}, "factors.vehicle = 'sqare4': --vehicle sqare4: no "
                                         "shipped vehicle"),
    ({"vehicle": ["square4"], "agents": [3]}, "--agents 3 --vehicle square4"),
    ({"profile": ["wind", "wnd"]}, "factors.profile = 'wnd': --profile wnd: no shipped profile "
                                   "of that name and no such file (did you mean 'wind'?)"),
])
def test_unknown_parameters_and_bad_values_are_refused_naming_them(factors, says):
    assert says in _refusal(_campaign(factors))


def test_an_index_past_a_list_parameter_names_its_length():
    with pytest.raises(spec.CampaignError,
                       match=r"sim:disturbance.force_ned_n has 3 elements \(indices 0..2\)"):
        spec.from_dict(_campaign({"sim:disturbance.force_ned_n[7]": [1.0]}))


def test_a_uniform_with_low_above_high_says_so():
    with pytest.raises(spec.CampaignError) as exc:
        spec.from_dict(_campaign({"sim:disturbance.force_ned_n[0]": {"uniform": [2, 1]}}))
    assert "low <= high" in str(exc.value) and "mean" not in str(exc.value)


def _write(path: Path, doc: dict) -> Path:
    path.write_text(yaml.safe_dump(doc))
    return path


def test_list_refuses_a_bad_campaign(tmp_path, capsys):
    f = _write(tmp_path / "bad.yaml", _campaign({"sim:no_such_parameter": [1.0]}))
    assert cli.main([str(f), "--out", str(tmp_path / "out"), "--list"]) == cli.EXIT_USAGE
    assert "no_such_parameter" in capsys.readouterr().err


def test_another_campaign_into_the_same_out_is_refused(tmp_path, capsys):
    out = tmp_path / "out"
    a = spec.from_dict(_campaign({"controller": ["tlqr", "pd"]}))
    out.mkdir()
    import json
    (out / "cases.json").write_text(json.dumps([{"id": c.id} for c in a.cases]))
    other = _write(tmp_path / "b.yaml", _campaign({"controller": ["pd"]}, seed=7))
    assert cli.main([str(other), "--out", str(out)]) == cli.EXIT_USAGE
    assert "another campaign" in capsys.readouterr().err
    assert cli.other_campaign(out, a.cases) == ""            # the same one resumes


def test_a_pool_worker_dies_with_the_campaign_process(tmp_path):
    # the parent: a campaign process whose one worker flies a long case
    code = (
        "import sys, time\n"
        "from coquad_campaign import execute, spec\n"
        "c = spec.from_dict({'base': {'scenario': 'setpoint', 'duration_s': 3000.0}, "
        "'factors': {'controller': ['tlqr']}})\n"
        "execute.run(c.cases, sys.argv[1], workers=1, record=False)\n")
    parent = subprocess.Popen([sys.executable, "-c", code, str(tmp_path / "out")])
    worker = None
    try:
        deadline = time.monotonic() + 60
        while worker is None and time.monotonic() < deadline:
            kids = [p for p in psutil.Process(parent.pid).children()
                    if "resource_tracker" not in " ".join(p.cmdline())]
            worker = kids[0] if kids else None
            if worker is None:
                assert parent.poll() is None, "the campaign process ended"
                psutil.wait_procs([psutil.Process(parent.pid)], timeout=0.2)
        assert worker is not None, "no worker started"
        # the worker has begun its case: its initializer has run
        while time.monotonic() < deadline and worker.cpu_times().user < 1.0:
            psutil.wait_procs([worker], timeout=0.2)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait()
        gone, alive = psutil.wait_procs([worker], timeout=20)
        assert not alive, f"worker {worker.pid} outlived its campaign"
    finally:
        if parent.poll() is None:
            parent.kill()
        if worker is not None and worker.is_running():
            worker.kill()


def test_a_fault_on_an_agent_the_vehicle_lacks_is_refused_before_the_flight():
    why = _refusal(_campaign({"faults": [[], ["at 0.5 s: agent 3 off"]]}))
    assert why == ("factors.faults = ['at 0.5 s: agent 3 off']: sim: faults[0]: 'at 0.5 s: "
                   "agent 3 off': agent 3: outside 1..2 (the vehicle has 2 agents)")
