"""Every package in src/ declares, in its package.xml, what its Python code imports.

Generic over src/*/package.xml (new packages are checked as they land): runtime code
(everything but test/ and setup.py) needs ``depend`` or ``exec_depend``; tests may also use
``test_depend``. Third-party modules map to their rosdep keys; ROS packages are their own key.
"""

from __future__ import annotations

import ast
from pathlib import Path
import sys
import xml.etree.ElementTree as ET

import pytest

SRC = Path(__file__).resolve().parents[2]

#: Python module -> rosdep key, for modules whose key is not their own name
ROSDEP_KEYS = {
    "numpy": "python3-numpy",
    "scipy": "python3-scipy",
    "control": "python3-control",     # python-control
    "yaml": "python3-yaml",
    "pytest": "python3-pytest",
    "mcap": "python3-mcap",
    "mcap_ros2": "python3-mcap",
    "zstandard": "python3-zstandard",
    "psutil": "python3-psutil",
    "ray": "python3-ray-pip",        # no distribution package: rosdep installs it with pip
    "daqp": "python3-daqp-pip",      # the same
    "matplotlib": "python3-matplotlib",
    "foxglove": "python3-foxglove-sdk-pip",   # PyPI only (foxglove-sdk): rosdep's pip installer
    "websockets": "python3-websockets",
}
#: ROS packages: the module name is the package name (and its rosdep key)
ROS_SUFFIXES = ("_msgs", "_srvs", "_interfaces")
ROS_MODULES = {"rclpy", "ament_index_python", "launch", "launch_ros", "rosidl_runtime_py",
               "rosbag2_py", "tf2_ros", "message_filters"}
RUNTIME_TAGS = ("depend", "exec_depend")
TEST_TAGS = (*RUNTIME_TAGS, "test_depend")


def packages() -> list[Path]:
    return sorted(p.parent for p in SRC.glob("*/package.xml"))


def declared(package_dir: Path, tags: tuple[str, ...]) -> set[str]:
    root = ET.parse(package_dir / "package.xml").getroot()
    return {e.text.strip() for tag in tags for e in root.iter(tag) if e.text}


def imported(files: list[Path]) -> dict[str, str]:
    """Top-level modules imported by ``files`` (absolute imports) -> the first file's name."""
    out: dict[str, str] = {}
    for f in files:
        for node in ast.walk(ast.parse(f.read_text(encoding="utf-8"), str(f))):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for n in names:
                out.setdefault(n.split(".")[0], f.relative_to(SRC).as_posix())
    return out


def rosdep_key(module: str) -> str | None:
    """The key a module needs; None for the standard library."""
    if module in sys.stdlib_module_names or module == "__future__":
        return None
    if module in ROSDEP_KEYS:
        return ROSDEP_KEYS[module]
    if module in ROS_MODULES or module.endswith(ROS_SUFFIXES) or module.startswith("coquad_"):
        return module
    raise AssertionError(f"module {module!r}: add its rosdep key to ROSDEP_KEYS")


def python_files(package_dir: Path, tests: bool) -> list[Path]:
    files = [f for f in package_dir.rglob("*.py") if f.name != "setup.py"]
    return [f for f in files if ("test" in f.relative_to(package_dir).parts[:1]) == tests]


@pytest.mark.parametrize("package_dir", packages(), ids=lambda p: p.name)
def test_package_xml_declares_every_import(package_dir):
    name = package_dir.name
    missing = []
    for tests, tags in ((False, RUNTIME_TAGS), (True, TEST_TAGS)):
        have = declared(package_dir, tags)
        for module, where in sorted(imported(python_files(package_dir, tests)).items()):
            key = rosdep_key(module)
            if key is not None and key != name and key not in have:
                missing.append(f"{key} ({'test_' if tests else 'exec_'}depend; {where})")
    assert not missing, f"{name}/package.xml does not declare: " + ", ".join(missing)


def test_the_check_sees_the_packages():
    names = {p.name for p in packages()}
    assert {"coquad_model", "coquad_sim", "coquad_control", "coquad_ros"} <= names
    assert rosdep_key("control") == "python3-control" and rosdep_key("math") is None
