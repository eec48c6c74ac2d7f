"""Full ``ros2msg`` message definitions, as rosbag2 writes them into MCAP schemas.

The definition of ``pkg/msg/Type`` is its ``.msg`` text followed by the text of every message
type it uses, recursively, each after a separator line and ``MSG: pkg/Type``. Foxglove,
PlotJuggler and ``ros2 bag`` decode a recording with nothing but these schemas.
"""

from __future__ import annotations

from functools import cache
import importlib
from pathlib import Path
import re

from ament_index_python.packages import get_package_share_directory

_SEPARATOR = "=" * 80
_BUILTIN = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
            "int32", "uint32", "int64", "uint64", "string", "wstring"}


def _msg_path(full_type: str) -> Path:
    pkg, kind, name = _split(full_type)
    return Path(get_package_share_directory(pkg)) / kind / f"{name}.msg"


def _split(full_type: str) -> tuple[str, str, str]:
    parts = full_type.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or not all(parts):
        raise ValueError(f"not a message type name: {full_type!r}")
    return parts[0], parts[1], parts[2]


def message_class(full_type: str):
    """``pkg/msg/Type`` (or ``pkg/Type``) -> the Python message class (what
    rosidl_runtime_py's get_message does, without needing it installed)."""
    pkg, kind, name = _split(full_type)
    module = importlib.import_module(f"{pkg}.{kind}")
    try:
        return getattr(module, name)
    except AttributeError:
        raise ValueError(f"{pkg}.{kind} has no type {name}") from None


def _dependencies(text: str, pkg: str) -> list[str]:
    """Complex field types of a .msg text, as ``pkg/msg/Type``."""
    deps = []
    for line in text.splitlines():
        tokens = line.split("#", 1)[0].split()
        if len(tokens) < 2:
            continue
        base = re.split(r"[\[<]", tokens[0], maxsplit=1)[0]
        if base in _BUILTIN:
            continue
        if base == "Header":
            base = "std_msgs/Header"
        p, _, n = _split(base if "/" in base else f"{pkg}/{base}")
        deps.append(f"{p}/msg/{n}")
    return deps


@cache
def message_definition(full_type: str) -> str:
    """The concatenated ros2msg definition of ``pkg/msg/Type`` (or ``pkg/Type``)."""
    pkg, _, name = _split(full_type)
    root = _msg_path(full_type).read_text(encoding="utf-8")
    out, seen, queue = [root.rstrip("\n")], {f"{pkg}/msg/{name}"}, _dependencies(root, pkg)
    while queue:
        dep = queue.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text = _msg_path(dep).read_text(encoding="utf-8")
        p, _, n = _split(dep)
        out += [_SEPARATOR, f"MSG: {p}/{n}", text.rstrip("\n")]
        queue += _dependencies(text, p)
    return "\n".join(out) + "\n"
