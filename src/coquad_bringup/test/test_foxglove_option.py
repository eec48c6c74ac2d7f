"""``--foxglove [PORT]``: the launcher starts the viz node, sets its port (and its sensing
from ``--sensing``), and waits for none of it; without the option the view is not started."""

import pytest

from coquad_bringup.cli import parse_args
from coquad_bringup.planning import plan
from coquad_bringup.readiness import expected_endpoints
from coquad_ros import topics
from coquad_ros.graph import NODES, OBSERVERS, nodes_for, topic_specs
from coquad_viz.params import DEFAULT_PORT


def test_the_view_is_started_only_when_asked_for():
    assert "viz" not in parse_args([]).started() and "viz" not in nodes_for("mocap")
    assert "viz" in nodes_for("ideal", observers=True) and OBSERVERS == ("viz",)
    r = parse_args(["--foxglove"])
    assert r.foxglove == DEFAULT_PORT and "viz" in r.started()
    assert parse_args(["--foxglove", "9001"]).foxglove == 9001


def test_the_option_sets_the_port_and_the_sensing_profile_sets_the_topics():
    p = plan(parse_args(["--foxglove", "9001", "--sensing", "mocap", "--out", "unused"]))
    assert p.nodes[-1] == "viz"
    viz = p.node_parameters["viz"]
    assert (viz["port"], viz["sensing"], viz["host"]) == (9001, "mocap", "127.0.0.1")
    p = plan(parse_args(["--foxglove", "--set", "viz:port=0", "--set", "viz:host=0.0.0.0",
                         "--out", "unused"]))
    assert (p.node_parameters["viz"]["port"], p.node_parameters["viz"]["host"]) == \
        (0, "0.0.0.0")


@pytest.mark.parametrize("port", ["-1", "65536"])
def test_a_port_out_of_range_is_refused(port, capsys):
    with pytest.raises(SystemExit) as exc:
        parse_args(["--foxglove", port])
    assert exc.value.code == 1 and "--foxglove" in capsys.readouterr().err


def test_nothing_waits_for_the_view():
    started = {n.name for n in NODES if n.sensing is None}
    assert "viz" in started
    for spec in topic_specs(2):
        assert expected_endpoints(spec, started, False) == \
            expected_endpoints(spec, started - {"viz"}, False), spec.name
    diag = {s.name: s for s in topic_specs(2)}[topics.DIAGNOSTICS]
    assert "viz" in diag.publishers
    assert expected_endpoints(diag, started, True)[0] == len(diag.publishers) - 1
