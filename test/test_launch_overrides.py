"""The launcher's inputs: --set typed like the schema, and every bad input refused in one line
before anything starts (typos, contradictions, broken files, bad values)."""

from __future__ import annotations

import subprocess
import sys

import pytest
import yaml

from coquad_bringup import cli, planning
from coquad_bringup.planning import LaunchRequest, UsageError


def plan(*argv: str):
    return planning.plan(cli.parse_args(list(argv)))


def sets(*items: str) -> dict:
    return yaml.safe_load(plan(*(x for i in items for x in ("--set", i))).overrides_yaml)


def test_integer_for_a_double_becomes_a_double():
    doc = sets("**:control_rate_hz=500", "guidance:setpoint_xy_ned_m=[2,1]")
    rate = doc["/**"]["ros__parameters"]["control_rate_hz"]
    xy = doc["/**/guidance"]["ros__parameters"]["setpoint_xy_ned_m"]
    assert rate == 500.0 and isinstance(rate, float)
    assert xy == [2.0, 1.0] and all(isinstance(v, float) for v in xy)


def test_exponent_without_a_dot_is_a_number_as_in_ros():
    doc = sets("**:vehicle.quad.rotor_inertia_kg_m2=6e-5", "sim:noise.position_std_m=1E-3")
    assert doc["/**"]["ros__parameters"]["vehicle.quad.rotor_inertia_kg_m2"] == 6e-5
    assert doc["/**/sim"]["ros__parameters"]["noise.position_std_m"] == 1e-3


def test_other_values_kept_as_given():
    sim = sets("sim:failsafe=hold", "sim:autostart=true",
               "sim:marker_decimation=5")["/**/sim"]["ros__parameters"]
    assert (sim["failsafe"], sim["autostart"], sim["marker_decimation"]) == ("hold", True, 5)


@pytest.mark.parametrize(("item", "says"), [
    ("control_rate_hz=500", "expected NODE:NAME=VALUE"),
    ("contrler:controller=pd", "unknown node 'contrler' (did you mean 'controller'?)"),
    ("sim:failsafe_typo=hold", "node 'sim' has no parameter 'failsafe_typo' (did you mean "
                               "'failsafe'?)"),
    ("**:contrl_rate_hz=100", "no node has a parameter 'contrl_rate_hz' (did you mean "
                              "'control_rate_hz'?)"),
    ("controller:controller=pd", "use --controller"),
    ("guidance:mission=circle", "use --scenario"),
    ("sim:failsafe=explode", "sim: failsafe: must be one of"),
    ("sim:marker_decimation=0", "outside [1"),
    ("sim:lockstep_timeout_s=fast", "must be a number"),
    ("**:vehicle.quad.mass_kg=-1", "vehicle.quad.mass_kg"),
])
def test_bad_set_refused_naming_what_is_wrong(item, says):
    with pytest.raises(UsageError, match=None) as info:
        plan("--set", item)
    assert says in str(info.value) and "\n" not in str(info.value)


def test_options_and_the_parameters_file_say_what_flies(tmp_path):
    p = plan()
    assert (p.scenario, p.controller, p.mode, p.duration_s) == ("setpoint", "tlqr",
                                                                 "lockstep", 40.0)
    params = tmp_path / "p.yaml"
    params.write_text("/**/controller:\n  ros__parameters:\n    controller: pd\n"
                      "guidance:\n  ros__parameters:\n    mission: circle\n")
    p = plan("--params", str(params))
    assert (p.controller, p.scenario, p.duration_s) == ("pd", "circle", 110.0)
    assert p.node_parameters["controller"]["controller"] == "pd"
    assert p.run_info()["controller"] == "pd"
    assert plan("--params", str(params), "--controller", "tlqr").controller == "tlqr"


@pytest.mark.parametrize(("text", "says"), [
    ("sim: [unclosed", "--params"),
    ("- a list\n", "not a ROS 2 parameters file"),
    ("simm:\n  ros__parameters:\n    mode: lockstep\n", "section 'simm' names no coquad node "
                                                        "(did you mean 'sim'?)"),
    ("sim:\n  mode: lockstep\n", "has no ros__parameters"),
    ("sim:\n  ros__parameters:\n    modee: lockstep\n", "'modee' (did you mean 'mode'?)"),
    ("controller:\n  ros__parameters:\n    lockstep: maybe\n",
     "controller: lockstep: must be a boolean"),
])
def test_bad_parameters_file_refused(tmp_path, text, says):
    params = tmp_path / "bad.yaml"
    params.write_text(text)
    with pytest.raises(UsageError) as info:
        plan("--params", str(params))
    assert says in str(info.value)


@pytest.mark.parametrize(("argv", "says"), [
    (["--duration", "inf"], "--duration inf: must be a finite number"),
    (["--duration", "-2"], "--duration -2"),
    (["--namespace", "9bad ns"], "--namespace '9bad ns'"),
    (["--respawn", "planner"], "unknown node 'planner'"),
    (["--domain-id", "300"], "--domain-id 300"),
])
def test_bad_options_are_one_line_exit_1(argv, says):
    r = subprocess.run([sys.executable, "-m", "coquad_bringup", *argv], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 1, r.stderr
    assert says in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_a_bad_input_leaves_the_previous_run_alone(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    for name in ("run.mcap", "metrics.json", "report.md"):
        (out / name).write_text("previous")
    params = tmp_path / "broken.yaml"
    params.write_text("sim: [unclosed")
    r = subprocess.run([sys.executable, "-m", "coquad_bringup", "--params", str(params),
                        "--out", str(out)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert all((out / n).read_text() == "previous" for n in ("run.mcap", "metrics.json",
                                                                 "report.md"))


def test_a_read_only_out_is_one_line(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if _root_bypasses(ro):
            pytest.skip("running as root: permissions do not stop writes")
        r = subprocess.run([sys.executable, "-m", "coquad_bringup", "--out", str(ro / "x")],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 9 and "cannot write there" in r.stderr, r.stderr
    finally:
        ro.chmod(0o700)


def _root_bypasses(d) -> bool:
    try:
        (d / ".t").write_text("")
        (d / ".t").unlink()
        return True
    except OSError:
        return False


def test_a_replaced_sim_needs_an_estimator_that_steps_without_its_manifest():
    with pytest.raises(UsageError, match="step_source to odometry .* or timer"):
        plan("--without", "sim", "--sensing", "odometry")
    with pytest.raises(UsageError, match="step_source to imu"):
        plan("--without", "sim", "--sensing", "mocap")
    plan("--without", "sim", "--sensing", "odometry", "--set", "estimator:step_source=odometry")
    with pytest.raises(UsageError, match="step_source timer steps on the system clock"):
        plan("--without", "sim", "--sensing", "odometry", "--set", "estimator:step_source=timer")
    plan("--without", "sim", "--sensing", "odometry", "--mode", "realtime", "--set",
         "estimator:step_source=timer", "--set", "**:use_sim_time=false")
    plan("--sensing", "odometry")                          # the sim steps it
    plan("--without", "sim", "--without", "estimator", "--sensing", "mocap")


def test_the_mode_tells_the_estimator_and_the_controller_whether_the_plant_waits():
    for node in ("estimator", "controller"):
        assert plan("--sensing", "odometry").node_parameters[node]["lockstep"] is True
        assert plan("--mode", "realtime").node_parameters[node]["lockstep"] is False
        with pytest.raises(UsageError, match="use --mode"):
            plan("--set", f"{node}:lockstep=false")


def test_a_request_in_code_plans_as_the_same_options_do(tmp_path):
    """The planning API: a LaunchRequest -> the plan the command line makes of its options."""
    argv = ["--scenario", "circle", "--controller", "pd", "--agents", "3", "--sensing", "mocap",
            "--set", "sim:seed=7", "--domain-id", "17", "--out", str(tmp_path)]
    by_cli = plan(*argv)
    by_code = planning.plan(LaunchRequest(scenario="circle", controller="pd", agents=3,
                                          sensing="mocap", sets=("sim:seed=7",), domain_id=17,
                                          out=tmp_path))
    assert by_code.overrides_yaml == by_cli.overrides_yaml
    assert by_code.node_parameters == by_cli.node_parameters
    assert by_code.run_info() == by_cli.run_info()
    assert by_code.nodes == ("recorder", "sim", "estimator", "allocator", "controller",
                             "guidance")
    assert set(by_code.placement) >= set(by_code.nodes)
    assert by_code.environment["ROS_DOMAIN_ID"] == "17"
    assert by_code.node_parameters["sim"]["sensing.profile"] == "mocap"
    assert "estimator" not in planning.plan(LaunchRequest(out=tmp_path)).nodes


@pytest.mark.parametrize(("argv", "says"), [
    (["--duration", "-2"], "--duration -2"),
    (["--scenario", "loop"], "invalid choice: 'loop'"),
    (["--agents", "two"], "invalid int value: 'two'"),
    (["--bogus"], "unrecognized arguments: --bogus"),
    (["--set", "sim:sensing.profile=mocap"], "use --sensing"),
])
def test_launcher_arguments_refused_as_an_exception(argv, says):
    """Code holding launcher arguments (a campaign's case) gets a UsageError, no exit."""
    with pytest.raises(UsageError) as info:
        cli.request_from_argv(argv)
    assert says in str(info.value) and "\n" not in str(info.value)


def test_a_request_is_checked_as_the_command_line_is(tmp_path):
    for request, says in ((LaunchRequest(without=("planner",)), "unknown node 'planner'"),
                          (LaunchRequest(settle_s=-1.0), "--settle -1"),
                          (LaunchRequest(params=tmp_path / "none.yaml"), "no such file"),
                          (LaunchRequest(sensing="radar"), "--sensing 'radar'")):
        with pytest.raises(UsageError, match=None) as info:
            planning.plan(request)
        assert says in str(info.value), request
