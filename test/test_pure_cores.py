"""Principle 1: every core module imports with rclpy (and every message package) unavailable.

Convention: node modules are named ``*_node.py``, a node's other ROS-side modules ``*_ros.py``
(the sim's graph queries); coquad_ros is the ROS glue. Everything else in the coquad packages
is pure.
"""

from pathlib import Path
import subprocess
import sys

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGES = ["coquad_model", "coquad_sim", "coquad_control", "coquad_guidance", "coquad_estimation",
            "coquad_viz", "coquad_px4"]
BLOCKED = ["rclpy", "coquad_interfaces", "builtin_interfaces", "std_msgs", "nav_msgs",
           "geometry_msgs", "rcl_interfaces", "coquad_ros", "sensor_msgs", "px4_msgs"]


def core_modules():
    for pkg in PACKAGES:
        for f in sorted((SRC / pkg / pkg).rglob("*.py")):
            if f.stem.endswith(("_node", "_ros")):
                continue
            rel = f.relative_to(SRC / pkg).with_suffix("")
            yield ".".join(p for p in rel.parts if p != "__init__")


def test_core_modules_import_without_rclpy():
    modules = list(core_modules())
    assert {"coquad_model.mixing", "coquad_px4.offboard"} <= set(modules)
    code = "\n".join([
        "import sys",
        *(f"sys.modules[{m!r}] = None" for m in BLOCKED),
        "import importlib",
        f"for m in {modules!r}: importlib.import_module(m)",
        "print('imported', len(" + repr(modules) + "))",
    ])
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_the_in_process_runner_flies_without_rclpy():
    """The runner loops over the same cores as the nodes, and keeps the flight's record in
    memory, with rclpy unavailable (only writing the record's CDR bytes needs rclpy's
    serializer)."""
    code = "\n".join([
        "import sys",
        "sys.modules['rclpy'] = None",
        "from coquad_campaign.case import plan_of",
        "from coquad_campaign.record import Record",
        "from coquad_campaign.runner import Flight",
        "f = Flight(plan_of(['--duration', '0.2']).node_parameters)",
        "f.run(Record(f.model))",
        "print('steps', f.steps)",
    ])
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["steps", "50"], r.stdout
