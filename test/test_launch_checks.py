"""The launcher's and the inspector's argument checks, in-process (nothing starts)."""

from __future__ import annotations

import pytest

from coquad_bringup import planning
from coquad_bringup.cli import parse_args
from coquad_bringup.schema import UsageError, check_values
from coquad_model.schema import number


def _refused(argv: list[str], capsys) -> str:
    with pytest.raises(SystemExit) as exc:
        parse_args(argv)
    assert exc.value.code == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    return err


def test_a_node_both_without_and_only_is_refused(capsys):
    assert "--without sim --only sim" in _refused(["--without", "sim", "--only", "sim"],
                                                  capsys)


@pytest.mark.parametrize("value", ["1e9", "inf", "nan", "-1"])
def test_the_duration_is_bounded(value, capsys):
    assert f"{planning.MAX_DURATION_S:g}" in _refused(["--duration", value], capsys)


def test_the_longest_duration_is_accepted():
    longest = planning.MAX_DURATION_S
    assert parse_args(["--duration", f"{longest:g}"]).duration_s == longest


def test_params_naming_a_directory_says_so(tmp_path, capsys):
    err = _refused(["--params", str(tmp_path)], capsys)
    assert "is a directory" in err and "no such file" not in err


def test_a_huge_number_is_short_in_messages(capsys):
    assert len(_refused(["--domain-id", "9" * 300], capsys)) < 120
    with pytest.raises(UsageError) as exc:
        check_values("sim", {"physics_rate_hz": 10**300})
    assert len(str(exc.value)) < 150, str(exc.value)


@pytest.mark.parametrize("v, text", [(10**299, "1e+299"), (-(10**20) - 5, "-1e+20"),
                                     (123, "123"), (2.5e300, "2.5e+300"), ("x", "'x'")],
                         ids=["300-digits", "negative-21-digits", "short", "float", "text"])
def test_number_formats_like_g(v, text):
    assert number(v) == text


@pytest.mark.parametrize("argv", [["--timeout", "nan", "nodes"], ["nodes", "--timeout", "-1"],
                                  ["--timeout", "inf", "nodes"], ["hz", "/x", "--duration",
                                                                  "nan"]])
def test_inspect_refuses_a_non_finite_or_negative_time(argv, capsys):
    from coquad_tools.inspect import main
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert "finite" in capsys.readouterr().err


@pytest.mark.graph
def test_inspect_nodes_without_a_graph_exits_1(ros_domain, capfd):
    from coquad_tools.inspect import main
    assert main(["nodes", "--timeout", "0.5", "--settle", "0.2"]) == 1
    assert "no node" in capfd.readouterr().err
