"""Isolation rules of the launcher (coquad_bringup.census), without a graph."""

from coquad_bringup import census

GRAPH = [("sim", "/"), ("guidance", "/"), ("controller", "/"), ("allocator", "/"),
         ("recorder", "/"), ("launcher", "/")]


def test_a_free_domain_or_another_namespace_is_accepted():
    assert census.before_start([], "", set(), False) == []
    assert census.before_start(GRAPH, "team_b", set(), False) == []
    assert census.before_start([("sim", "/team_a")], "/team_a/", {"sim"}, False) == []


def test_another_graph_is_refused_with_its_nodes_named():
    found = census.before_start(GRAPH, "", set(), False)
    assert found == ["/sim", "/guidance", "/controller", "/allocator", "/recorder", "/launcher"]
    text = census.refusal(found, 121)
    assert text.startswith("domain 121 already holds coquad nodes") and "--namespace" in text
    assert census.before_start([("sim", "/team_a")], "team_a", set(), False) == ["/team_a/sim"]


def test_nodes_stated_to_run_elsewhere_are_accepted_once():
    # --without sim: a driver provides the plant; --only: the other host's launcher too
    assert census.before_start([("sim", "/")], "", {"sim"}, False) == []
    assert census.before_start([("sim", "/"), ("sim", "/")], "", {"sim"}, False) == ["/sim"]
    assert census.before_start([("sim", "/"), ("launcher", "/")], "", {"sim"}, True) == []
    assert census.before_start([("launcher", "/")], "", set(), False) == ["/launcher"]


def test_duplicates_in_flight():
    assert census.duplicates(GRAPH, "", False) == []
    twice = GRAPH + [("sim", "/"), ("launcher", "/")]
    assert census.duplicates(twice, "", False) == ["/sim x2", "/launcher x2"]
    assert census.duplicates(twice, "", True) == ["/sim x2"]    # two launchers: distributed


def test_a_respawned_nodes_ghost_is_expected():
    ghost = GRAPH + [("controller", "/")]
    assert census.duplicates(ghost, "", False) == ["/controller x2"]
    assert census.duplicates(ghost, "", False, {"controller": 1}) == []
    assert census.duplicates(ghost + [("sim", "/")], "", False, {"controller": 1}) == ["/sim x2"]


def test_a_role_the_flight_does_not_have_is_refused_in_flight():
    """A node named ``estimator`` in a flight without one would be taken for the writer of
    coquad/state (coquad_ros.writers): the census names it."""
    planned = {"sim", "guidance", "controller", "allocator", "recorder"}
    assert census.duplicates(GRAPH, "", False, planned=planned) == []
    intruder = GRAPH + [("estimator", "/")]
    assert census.duplicates(intruder, "", False, planned=planned) == [
        "/estimator (not in this flight)"]
    assert census.duplicates(intruder, "", False, planned=planned | {"estimator"}) == []
    assert census.duplicates(intruder, "", False) == []        # no plan given: counts only
