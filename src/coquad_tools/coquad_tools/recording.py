"""Read a coquad flight record (``run.mcap`` + optional ``run.json``) into numpy arrays.

The record follows the contract of docs/interfaces.md: one channel per topic, ``ros2msg``
schemas with the full concatenated definition, CDR payloads. Messages are decoded from the
schema text with mcap_ros2 (no ROS message packages needed), only for the topics the report
uses; every other topic is only counted. Topics are matched by suffix, so a run under a
namespace (``/NS/coquad/state``) reads the same. Time axes come from ``header.stamp`` (sim
time) and ``step``, never from ``log_time``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import json
from pathlib import Path
import re

from mcap.reader import NonSeekingReader
from mcap_ros2.decoder import DecoderFactory
import numpy as np

from coquad_model.stamps import time_s
from coquad_ros import topics
from coquad_ros.agent_status import read_agent_status

MCAP_NAME = "run.mcap"
RUN_JSON_NAME = "run.json"
#: the recorder's metadata record of the writers it refused (coquad_tools.recorder)
REFUSED_METADATA = "coquad.refused_writers"

_AGENT_RE = re.compile(r"(?:^|/)" + topics.agent_topic_pattern("cmd") + "$")
_STATUS_RE = re.compile(r"(?:^|/)" + topics.agent_topic_pattern("status") + "$")
# suffix -> key of the series it feeds
_SUFFIXES = {"/" + name: key for name, key in (
    (topics.STATE, "state"),
    (topics.GROUND_TRUTH, "ground_truth"),
    (topics.REFERENCE, "reference"),
    (topics.POSITION_REFERENCE, "position_reference"),
    (topics.SYSTEM_COMMAND, "system_command"),
    (topics.TRACKING_ERROR, "tracking_error"),
    (topics.DIAGNOSTICS, "diagnostics"),
)}


class RecordError(Exception):
    """The run directory or its MCAP file cannot be used (missing, empty, unreadable)."""


@dataclass
class Series:
    """Time series of one topic, sorted by step: ``step`` (n,) int, ``t_s`` (n,) sim time [s]
    from header.stamp, and named arrays of shape (n,) or (n, 3)."""

    step: np.ndarray
    t_s: np.ndarray
    fields: dict[str, np.ndarray]

    def __len__(self) -> int:
        return int(self.step.size)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.fields[name]


@dataclass
class Flight:
    """Everything the report needs from one run directory."""

    directory: Path
    run: dict                                  # run.json, {} when absent
    counts: dict[str, int]                     # messages per topic (full names)
    types: dict[str, str]                      # topic -> schema name
    # the flown state: the sim's ground truth when the run had one (sensing on), else
    # coquad/state; mission metrics are computed on it
    state: Series | None = None
    estimate: Series | None = None             # coquad/state when a ground truth exists
    reference: Series | None = None            # AttitudeReference
    position_reference: Series | None = None
    system_command: Series | None = None
    tracking_error: Series | None = None
    agents: dict[int, Series] = field(default_factory=dict)   # j (1-based) -> AgentCommand
    # j (1-based) -> its driver's reports (agent_j/status) in record order, as
    # ``coquad_model.agent_health.AgentReport`` (``coquad_ros.agent_status.read_agent_status``)
    agent_status: dict[int, list] = field(default_factory=dict)
    diagnostics: dict[str, dict] = field(default_factory=dict)  # status name -> last status
    # every status of the sim in record order: (stamp [s], values), for failsafe intervals
    sim_status_history: list[tuple[float, dict]] = field(default_factory=list)
    # every status in record order, by name: (stamp [s], level, message, values)
    status_history: dict[str, list[tuple[float, int, str, dict]]] = field(default_factory=dict)
    state_steps_raw: np.ndarray | None = None   # every state step as recorded (for gaps)
    truncated: bool = False                    # the file ended early (recorder killed)
    # the writers the recorder refused (not recorded): its metadata ``REFUSED_METADATA``,
    # ``coquad_ros.writers.TopicWriters.values``'s keys -> messages refused
    refused_writers: dict[str, int] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


def _stamp_s(header) -> float:
    return time_s(header.stamp)


def _row_state(m):
    return (m.step, _stamp_s(m.header), m.position_ned_m, m.velocity_ned_m_s, m.euler_rad,
            m.euler_rate_rad_s, m.body_rate_frd_rad_s)


def _row_reference(m):
    return (m.step, _stamp_s(m.header), m.euler_rad, m.euler_rate_rad_s, m.euler_accel_rad_s2,
            m.z_ned_m, m.z_rate_ned_m_s, m.z_accel_ned_m_s2)


def _row_position_reference(m):
    return (m.step, _stamp_s(m.header), m.position_ned_m, m.velocity_ned_m_s, m.accel_ned_m_s2,
            m.setpoint_ned_m, m.yaw_rad)


def _row_system_command(m):
    return (m.step, _stamp_s(m.header), m.thrust_n, m.moment_frd_nm)


def _row_tracking_error(m):
    return (m.step, _stamp_s(m.header), m.euler_error_rad, m.euler_rate_error_rad_s,
            m.z_error_m, m.z_rate_error_m_s, m.degraded)


def _row_agent(m):
    return (m.step, _stamp_s(m.header), m.thrust_n, m.moment_x_nm, m.moment_y_nm,
            m.moment_z_nm, m.saturated)


_LAYOUT = {
    "state": (_row_state, ["position_ned_m", "velocity_ned_m_s", "euler_rad",
                           "euler_rate_rad_s", "body_rate_frd_rad_s"]),
    "ground_truth": (_row_state, ["position_ned_m", "velocity_ned_m_s", "euler_rad",
                                  "euler_rate_rad_s", "body_rate_frd_rad_s"]),
    "reference": (_row_reference, ["euler_rad", "euler_rate_rad_s", "euler_accel_rad_s2",
                                   "z_ned_m", "z_rate_ned_m_s", "z_accel_ned_m_s2"]),
    "position_reference": (_row_position_reference, ["position_ned_m", "velocity_ned_m_s",
                                                     "accel_ned_m_s2", "setpoint_ned_m",
                                                     "yaw_rad"]),
    "system_command": (_row_system_command, ["thrust_n", "moment_frd_nm"]),
    "tracking_error": (_row_tracking_error, ["euler_error_rad", "euler_rate_error_rad_s",
                                             "z_error_m", "z_rate_error_m_s", "degraded"]),
    "agent": (_row_agent, ["thrust_n", "moment_x_nm", "moment_y_nm", "moment_z_nm",
                           "saturated"]),
}


#: the fields of each series (``Flight.state.fields`` ...; ``agent``: ``Flight.agents[j]``)
SERIES_FIELDS = {key: names for key, (_row, names) in _LAYOUT.items()}


def series(rows: list, names: list[str]) -> Series | None:
    """Rows (step, t, f1, f2, ...) -> Series sorted by step, first occurrence of a step kept."""
    if not rows:
        return None
    step = np.array([r[0] for r in rows], dtype=np.int64)
    t_s = np.array([r[1] for r in rows], dtype=float)
    cols = {n: np.array([r[2 + i] for r in rows], dtype=float) for i, n in enumerate(names)}
    order = np.argsort(step, kind="stable")
    step_sorted = step[order]
    keep = np.ones(step_sorted.size, dtype=bool)
    keep[1:] = step_sorted[1:] != step_sorted[:-1]
    idx = order[keep]
    return Series(step=step[idx], t_s=t_s[idx], fields={n: c[idx] for n, c in cols.items()})


def _classify(topic: str) -> tuple[str, int] | None:
    m = _AGENT_RE.search(topic)
    if m:
        return "agent", int(m.group(1))
    m = _STATUS_RE.search(topic)
    if m:
        return "agent_status", int(m.group(1))
    for suffix, key in _SUFFIXES.items():
        if topic == suffix or topic.endswith(suffix):
            return key, 0
    return None


def parse_value(text: str):
    """A diagnostic value (a string) as the bool, int or float it spells, else the string."""
    if text in ("True", "False", "true", "false"):
        return text in ("True", "true")
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def add_diagnostics(flight: Flight, msg) -> None:
    """One DiagnosticArray into ``flight.diagnostics`` (the newest status per name),
    ``status_history`` (every status) and ``sim_status_history`` (the sim's)."""
    t_s = _stamp_s(msg.header)
    for status in msg.status:
        values = {kv.key: parse_value(kv.value) for kv in status.values}
        level = int(status.level) if not isinstance(status.level, bytes) else status.level[0]
        flight.diagnostics[status.name] = {
            "level": level, "message": status.message, "hardware_id": status.hardware_id,
            "values": values, "t_s": t_s}
        flight.status_history.setdefault(status.name, []).append(
            (t_s, level, status.message, values))
        if "sim" in status.name.lower():
            flight.sim_status_history.append((t_s, values))


def refused_writers(path: Path) -> dict[str, int]:
    """The last ``REFUSED_METADATA`` record of the MCAP file ``path`` ({} if none; a file cut
    short is read up to the cut)."""
    out: dict[str, int] = {}
    with open(path, "rb") as f:
        try:
            for record in NonSeekingReader(f).iter_metadata():
                if record.name == REFUSED_METADATA:
                    out = {k: int(v) for k, v in record.metadata.items()}
        except Exception:  # noqa: BLE001, S110 - a cut file ends with any of several errors
            pass
    return out


def read_run(directory: str | Path) -> Flight:
    """Read ``directory/run.mcap`` (required) and ``directory/run.json`` (optional).

    Raises RecordError if the MCAP file is missing or holds no message at all. A file cut short
    (recorder killed before it wrote the summary) is read up to the cut and flagged
    ``truncated``.
    """
    directory = Path(directory)
    path = directory / MCAP_NAME if directory.is_dir() else directory
    if path.name != MCAP_NAME and path.suffix == ".mcap":
        directory = path.parent
    if not path.is_file():
        raise RecordError(f"no flight record: {path} does not exist")
    run = {}
    run_json = directory / RUN_JSON_NAME
    warnings: list[str] = []
    if run_json.is_file():
        try:
            run = json.loads(run_json.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            warnings.append(f"{run_json} unreadable ({exc}); ignored")
    counts: dict[str, int] = {}
    types: dict[str, str] = {}
    rows: dict[str, list] = {k: [] for k in _LAYOUT if k != "agent"}
    agent_rows: dict[int, list] = {}
    decoders: dict[int, object] = {}
    routes: dict[int, tuple[str, int] | None] = {}
    factory = DecoderFactory()
    truncated = False
    flight = Flight(directory=directory, run=run, counts=counts, types=types,
                    warnings=warnings)
    with open(path, "rb") as f:
        reader = NonSeekingReader(f)
        try:
            for schema, channel, message in reader.iter_messages(log_time_order=False):
                topic = channel.topic
                counts[topic] = counts.get(topic, 0) + 1
                route = routes.get(channel.id, False)
                if route is False:
                    route = _classify(topic)
                    routes[channel.id] = route
                    types[topic] = schema.name if schema is not None else ""
                    if route is not None:
                        dec = factory.decoder_for(channel.message_encoding, schema)
                        if dec is None:
                            warnings.append(f"{topic}: cannot decode ({channel.message_encoding}"
                                            f" / {schema.encoding if schema else 'no schema'})")
                            routes[channel.id] = route = None
                        decoders[channel.id] = dec
                if route is None:
                    continue
                msg = decoders[channel.id](message.data)
                key, j = route
                if key == "agent":
                    agent_rows.setdefault(j, []).append(_row_agent(msg))
                elif key == "agent_status":
                    flight.agent_status.setdefault(j, []).append(read_agent_status(msg))
                elif key == "diagnostics":
                    add_diagnostics(flight, msg)
                else:
                    rows[key].append(_LAYOUT[key][0](msg))
        except Exception as exc:  # noqa: BLE001 - a cut file ends with any of several errors
            truncated = True
            warnings.append(f"{path}: record ends early ({type(exc).__name__}: {exc}); "
                            "read what precedes")
    if not counts:
        raise RecordError(f"{path} holds no message")
    flight.truncated = truncated
    flight.refused_writers = refused_writers(path)
    for key in rows:
        if key in ("diagnostics", "ground_truth"):
            continue
        setattr(flight, key, series(rows[key], _LAYOUT[key][1]))
    flight.agents = {j: series(r, _LAYOUT["agent"][1]) for j, r in sorted(agent_rows.items())}
    if rows["state"]:
        flight.state_steps_raw = np.array([r[0] for r in rows["state"]], dtype=np.int64)
    truth = series(rows["ground_truth"], _LAYOUT["ground_truth"][1])
    if truth is not None:
        flight.estimate, flight.state = flight.state, truth
    return flight
