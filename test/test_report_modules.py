"""The pure metric functions of coquad_tools.metrics, the report's options, its imports."""

import subprocess
import sys

import numpy as np
import pytest

from coquad_tools import metrics as mx
from coquad_tools.analysis import Options


def test_settling_time_edge_cases():
    t = np.arange(5.0)
    assert mx.settling_time(t, [0.0, 0.0, 0.0, 0.0, 0.0], 0.1) == 0.0
    assert mx.settling_time(t, [1.0, 1.0, 1.0, 1.0, 1.0], 0.1) is None
    # |e| = 1.0 at t=1 and 0.0 at t=2: crosses 0.5 half-way
    assert mx.settling_time(t, [1.0, 1.0, 0.0, 0.0, 0.0], 0.5) == pytest.approx(1.5)
    # leaves the band again later: the last crossing counts
    assert mx.settling_time(t, [1.0, 0.0, 0.0, 1.0, 0.0], 0.5) == pytest.approx(3.5)


def test_step_gaps_and_options():
    g = mx.step_gaps([0, 1, 2, 2, 5, 6, 9])
    assert g["missing"] == 4 and g["duplicates"] == 1 and g["gaps"] == [[2, 5], [6, 9]]
    assert mx.step_gaps(range(10))["missing"] == 0
    with pytest.raises(ValueError, match="band_frac"):
        Options(band_frac=float("nan"))
    with pytest.raises(ValueError, match="scenario"):
        Options(scenario="loop")


def test_report_modules_import_without_ros():
    """The report works on any machine with the record alone: no rclpy, no message packages."""
    # coquad_ros.topics is plain names (the record's channels), so the glue package itself may
    # be imported; what it wraps may not
    blocked = ["rclpy", "coquad_interfaces", "std_msgs", "diagnostic_msgs",
               "builtin_interfaces", "rosgraph_msgs", "coquad_ros.graph", "coquad_ros.qos",
               "coquad_ros.node_main", "coquad_ros.msgdefs"]
    code = "\n".join(["import sys",
                      *(f"sys.modules[{m!r}] = None" for m in blocked),
                      "import coquad_tools.metrics, coquad_tools.analysis, coquad_tools.reporting",
                      "import coquad_tools.recording, coquad_tools.figures, coquad_tools.report",
                      "print('ok')"])
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and "ok" in r.stdout, r.stderr
