"""The launcher's named profiles: the shipped ones valid and saying what they are; ``--profile``
resolved (a name or a path), composed in order, under ``--set`` and the explicit options,
refused as ``--set`` is (naming the profile file), and recorded in run.json."""

from __future__ import annotations

import json

import pytest

from coquad_bringup import cli, profiles
from coquad_bringup.exits import EXIT_USAGE
from coquad_bringup.planning import LaunchRequest, UsageError, plan

SHIPPED = ("detector", "px4", "realtime", "realtime-odometry", "wind")


def plan_of(*argv: str):
    return plan(cli.request_from_argv(list(argv)))


def write(tmp_path, text: str, name: str = "mine.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_the_shipped_profiles_are_installed_described_and_plan():
    assert profiles.names() == SHIPPED
    for name in SHIPPED:
        p = profiles.load(name)
        assert p.description and (p.sets or p.options), name
        r = cli.request_from_argv(["--profile", name])
        assert r.profiles == (name,)
        plan(r)                                    # every node's values valid as a whole


def test_a_profile_sets_its_parameters_over_the_parameters_file():
    p = plan_of("--profile", "wind")
    assert p.node_parameters["controller"]["tlqr.integral"] is True
    assert p.node_parameters["guidance"]["pd.max_bank_rad"] == 0.6981
    assert p.sections["guidance"]["pd.kp_rad_m"] == 0.65           # in launch_params.yaml
    assert "pd.kp_rad_m: 0.65" in p.overrides_yaml


def test_profiles_compose_in_order_a_later_one_wins(tmp_path):
    slow = write(tmp_path, "description: slow\nset:\n  guidance:pd.kp_rad_m: 0.3\n"
                 "  '**:control_rate_hz': 200.0\noptions:\n  fifo: 10\n", "slow.yaml")
    p = plan_of("--profile", "wind", "--profile", slow)
    assert p.node_parameters["guidance"]["pd.kp_rad_m"] == 0.3
    assert p.node_parameters["guidance"]["pd.kd_rad_s_m"] == 0.4      # wind's, not replaced
    p = plan_of("--profile", slow, "--profile", "wind")
    assert p.node_parameters["guidance"]["pd.kp_rad_m"] == 0.65
    p = plan_of("--profile", "realtime", "--profile", slow)
    assert {p.node_parameters[n]["control_rate_hz"] for n in ("sim", "controller")} == {200.0}
    assert (p.request.fifo, p.request.mode) == (10, "realtime")      # options: the later's
    # a later profile's '**' value wins over an earlier one's for one node
    every = write(tmp_path, "description: every\nset:\n  '**:pd.kp_rad_m': 0.3\n", "e.yaml")
    assert plan_of("--profile", "wind", "--profile", every).node_parameters["guidance"][
        "pd.kp_rad_m"] == 0.3


def test_set_wins_over_every_profile_even_for_another_node():
    p = plan_of("--profile", "wind", "--set", "guidance:pd.kp_rad_m=0.5")
    assert p.node_parameters["guidance"]["pd.kp_rad_m"] == 0.5
    p = plan_of("--profile", "px4", "--set", "**:use_sim_time=true",
                "--set", "estimator:use_sim_time=false")
    assert p.node_parameters["estimator"]["use_sim_time"] is False   # its own, in one layer
    assert p.node_parameters["guidance"]["use_sim_time"] is True
    p = plan_of("--profile", "wind", "--set", "**:pd.kp_rad_m=0.5")      # wind's is guidance's
    assert p.node_parameters["guidance"]["pd.kp_rad_m"] == 0.5


def test_an_explicit_option_wins_over_a_profiles():
    r = cli.request_from_argv(["--profile", "realtime"])
    assert (r.mode, r.fifo, r.cpu_latency_us, r.sensing) == ("realtime", 50, 0, "ideal")
    r = cli.request_from_argv(["--profile", "realtime", "--mode", "lockstep", "--fifo", "20"])
    assert (r.mode, r.fifo, r.cpu_latency_us) == ("lockstep", 20, 0)
    r = cli.request_from_argv(["--profile", "px4"])
    assert (r.sensing, r.without, r.mode) == ("odometry", ("sim",), "realtime")
    r = cli.request_from_argv(["--profile", "px4", "--sensing", "ideal", "--without", "guidance"])
    assert (r.sensing, r.without) == ("ideal", ("guidance",))


@pytest.mark.parametrize(("text", "says"), [
    ("description: x\nset:\n  sim:failsafe_typo: hold\n",
     "node 'sim' has no parameter 'failsafe_typo' (did you mean 'failsafe'?)"),
    ("description: x\nset:\n  contrler:controller: pd\n",
     "unknown node 'contrler' (did you mean 'controller'?)"),
    ("description: x\nset:\n  sim:marker_decimation: 0\n",
     "sim: marker_decimation: 0 is outside [1"),
    ("description: x\nset:\n  sim:failsafe: explode\n", "failsafe: must be one of"),
    ("description: x\nset:\n  controller:controller: pd\n", "use --controller"),
    ("description: x\nset:\n  sim:sensing.profile: mocap\n", "use --sensing"),
    ("description: x\nset:\n  control_rate_hz: 100.0\n", "expected NODE:NAME"),
    ("set:\n  sim:seed: 3\n", "needs a description"),
    ("description: x\ncolour: red\n", "unknown key 'colour'"),
    ("description: x\noptions:\n  mod: realtime\n", "not a profile option (did you mean 'mode'?)"),
    ("description: x\noptions:\n  mode: fast\n", "--mode 'fast': must be one of"),
    ("description: x\noptions:\n  fifo: high\n", "--fifo 'high': must be an integer"),
    ("description: x\noptions:\n  without: [planner]\n", "must be a list of nodes"),
    ("description: [unclosed\n", "--profile"),
])
def test_a_bad_profile_is_refused_naming_its_file(tmp_path, text, says):
    path = write(tmp_path, text)
    with pytest.raises(UsageError) as info:
        plan_of("--profile", path)
    message = str(info.value)
    assert says in message and message.startswith(f"--profile {path}") and "\n" not in message


def test_a_shipped_profile_refused_names_its_installed_file(tmp_path, monkeypatch):
    """The same check for a shipped name: the message names the file the name resolved to."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("description: x\nset:\n  guidance:pd.kp_typo: 1.0\n")
    monkeypatch.setattr(profiles.config, "profiles_dir", lambda: tmp_path)
    with pytest.raises(UsageError, match=rf"^--profile bad \({bad}\): node 'guidance' has no "
                                         r"parameter 'pd.kp_typo'"):
        cli.request_from_argv(["--profile", "bad"])


def test_the_command_line_refuses_a_bad_profile_in_one_line_exit_1(tmp_path, capsys):
    path = write(tmp_path, "description: x\nset:\n  guidance:pd.kp_typo: 1.0\n")
    with pytest.raises(SystemExit) as info:
        cli.parse_args(["--profile", path])
    assert info.value.code == EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"coquad_launch: --profile {path}: node 'guidance' has no parameter")
    assert "\n" not in err


def test_an_unknown_profile_name_lists_the_shipped_ones():
    with pytest.raises(UsageError) as info:
        plan_of("--profile", "wnd")
    assert str(info.value) == ("--profile wnd: no shipped profile of that name and no such "
                               "file (did you mean 'wind'?); shipped: " + ", ".join(SHIPPED))


def test_a_path_is_a_profile_too(tmp_path):
    path = write(tmp_path, "description: mine\nset:\n  sim:failsafe: hold\n")
    p = plan_of("--profile", path)
    assert p.node_parameters["sim"]["failsafe"] == "hold"
    assert p.run_info()["profiles"] == [{"name": path, "file": path, "description": "mine",
                                         "set": {"sim:failsafe": "hold"}, "options": {}}]


def test_run_json_records_each_profile_as_flown():
    info = plan_of("--profile", "realtime", "--profile", "wind", "--mode", "lockstep").run_info()
    json.dumps(info)
    realtime, wind = info["profiles"]
    assert realtime["name"] == "realtime" and realtime["file"].endswith("profiles/realtime.yaml")
    assert realtime["options"] == {"mode": "realtime", "fifo": 50, "cpu_latency": 0}
    assert realtime["set"] == {"**:control_rate_hz": 500.0}
    assert wind["set"] == profiles.load("wind").sets and "docs/robustness.md" in \
        wind["description"]
    assert info["mode"] == "lockstep"                   # what flew: the explicit option
    assert plan_of().run_info()["profiles"] == []


def test_a_request_made_in_code_flies_its_profiles_parameters():
    assert plan(LaunchRequest(profiles=("wind",))).node_parameters["guidance"][
        "pd.kp_rad_m"] == 0.65
    with pytest.raises(UsageError, match="^--profile wnd: no shipped profile"):
        plan(LaunchRequest(profiles=("wnd",)))
