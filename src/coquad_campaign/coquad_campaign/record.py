"""The runner's flight record, kept as plain values while flying (cheap), then either written
as ``run.mcap`` (the messages the graph's nodes publish, as the recorder writes them: one
channel per topic, ros2msg schemas, CDR from rclpy's serializer, ``log_time`` = the state's sim
time) or handed to the report as an in-memory ``coquad_tools.recording.Flight`` (the very
rows ``read_run`` makes of a record), or both.

``Record`` is the runner's sink (``runner.Flight.run``). ``write`` fills each message as the
node that publishes it does (frames, stamps, steps, the nodes' conversions and telemetry).
"""

from __future__ import annotations

from pathlib import Path

from coquad_ros import topics

#: the library field of the MCAP header (the recorder's is coquad_tools.recorder)
LIBRARY = "coquad_campaign.record"
STATE, ODOM, MARKERS = "/" + topics.STATE, "/" + topics.ODOMETRY, "/" + topics.MARKERS
REFMARKERS = "/" + topics.REFERENCE_MARKERS
REFERENCE, POSREF = "/" + topics.REFERENCE, "/" + topics.POSITION_REFERENCE
COMMAND, ERROR = "/" + topics.SYSTEM_COMMAND, "/" + topics.TRACKING_ERROR
DIAGNOSTICS = "/" + topics.DIAGNOSTICS
WIND = "/" + topics.WIND
TRUTH, SENSOR_STEP = "/" + topics.GROUND_TRUTH, "/" + topics.SENSOR_STEP


class Record:
    """Collects one flight (see module). Rows are ``read_run``'s: (step, stamp [s], fields)."""

    def __init__(self, model) -> None:
        self.model = model
        self.n_agents = model.n_agents
        self.states: list[tuple] = []
        # (ns, q, odometry?, markers?, rotor thrusts [N] or None) per state, for odom/markers
        self.extra: list[tuple] = []
        self.references: list[tuple] = []
        self.position_references: list[tuple] = []
        self.commands: list[tuple] = []
        self.errors: list[tuple] = []
        self.agent_rows: list[list[tuple]] = [[] for _ in range(self.n_agents)]
        # the agents' reports (agent_j/status), (stamp [ns], AgentReport) in release order
        self.reports: list[tuple[int, object]] = []
        self.diagnostic_msgs: list = []
        self.winds: dict[int, tuple] = {}     # step -> (ns, wind NED [m/s])
        # sensing: the estimator's states (rows as ``states``, which then hold the truth) and
        # per step the sensor messages and the manifest, as the sim filled them
        self.estimates: list[tuple] = []
        self.sensor_msgs: list[tuple[int, list, object]] = []
        self.sensor_counts: dict[str, int] = {}
        self.sensor_types: dict[str, type] = {}

    # --- the sink (hot path: appends only) -------------------------------------------------
    def state(self, k: int, ns: int, x, xl, q, odometry: bool, markers: bool,
              rotor_thrusts_n=None) -> None:
        t = ns // 1_000_000_000 + (ns % 1_000_000_000) * 1e-9
        self.states.append((k, t, xl[0:3], xl[3:6], xl[6:9], xl[9:12], xl[12:15]))
        self.extra.append((ns, q, odometry, markers, rotor_thrusts_n))

    def agent_status(self, k: int, ns: int, reports) -> None:
        self.reports += [(ns, r) for r in reports]

    def wind(self, k: int, ns: int, wind_ned_m_s) -> None:
        self.winds[k] = (ns, tuple(wind_ned_m_s))

    def answers(self, k: int, ns: int, ref, pos, cmd, err, degraded: bool) -> None:
        t = ns // 1_000_000_000 + (ns % 1_000_000_000) * 1e-9
        self.references.append((k, t, ref[0:3], ref[3:6], ref[6:9], ref[9], ref[10], ref[11]))
        self.position_references.append((k, t, pos[0:3], pos[3:6], pos[6:9], pos[9:12],
                                         pos[12]))
        self.commands.append((k, t, cmd[0], cmd[1:4]))
        self.errors.append((k, t, err[0:3], err[3:6], err[6], err[7], degraded))

    def agents(self, k: int, ns: int, rows, saturated) -> None:
        t = ns // 1_000_000_000 + (ns % 1_000_000_000) * 1e-9
        for out, r, s in zip(self.agent_rows, rows, saturated):
            out.append((k, t, r[0], r[1], r[2], r[3], s))

    def diagnostics(self, msg) -> None:
        self.diagnostic_msgs.append(msg)

    def sensing(self, k: int, ns: int, measured: list, manifest, xl) -> None:
        t = ns // 1_000_000_000 + (ns % 1_000_000_000) * 1e-9
        self.estimates.append((k, t, xl[0:3], xl[3:6], xl[6:9], xl[9:12], xl[12:15]))
        self.sensor_msgs.append((ns, measured, manifest))
        counts = self.sensor_counts
        for name, msg in measured:
            if name in counts:
                counts[name] += 1
            else:
                counts[name] = 1
                self.sensor_types["/" + name] = type(msg)

    # --- what the report reads -------------------------------------------------------------
    def counts(self) -> dict[str, int]:
        from coquad_ros.telemetry import REFERENCE_MARKER_EVERY_STEPS
        c = {STATE: len(self.states), ODOM: sum(1 for e in self.extra if e[2]),
             MARKERS: sum(1 for e in self.extra if e[3]), REFERENCE: len(self.references),
             POSREF: len(self.position_references), COMMAND: len(self.commands),
             ERROR: len(self.errors), DIAGNOSTICS: len(self.diagnostic_msgs),
             WIND: len(self.winds),
             REFMARKERS: sum(1 for row in self.position_references
                             if row[0] % REFERENCE_MARKER_EVERY_STEPS == 0)}
        c.update({"/" + topics.agent_command(j + 1): len(r)
                  for j, r in enumerate(self.agent_rows)})
        for _ns, r in self.reports:
            t = "/" + topics.agent_status(r.agent)
            c[t] = c.get(t, 0) + 1
        if self.estimates:
            c[TRUTH], c[STATE] = len(self.states), len(self.estimates)
            c[SENSOR_STEP] = len(self.sensor_msgs)
            c.update({"/" + name: n for name, n in self.sensor_counts.items()})
        return {k: v for k, v in c.items() if v}

    def flight(self, directory: Path, run: dict):
        """The ``coquad_tools.recording.Flight`` that ``read_run`` would make of the record."""
        import numpy as np

        from coquad_tools.record_writer import type_name
        from coquad_tools.recording import SERIES_FIELDS, Flight, add_diagnostics, series
        types = {t: type_name(cls) for t, cls in self._types().items()}
        counts = self.counts()
        f = Flight(directory=Path(directory), run=run, counts=counts,
                   types={t: types[t] for t in counts})
        for key, rows in (("state", self.states), ("reference", self.references),
                          ("position_reference", self.position_references),
                          ("system_command", self.commands), ("tracking_error", self.errors)):
            setattr(f, key, series(rows, SERIES_FIELDS[key]))
        f.agents = {j + 1: series(r, SERIES_FIELDS["agent"])
                    for j, r in enumerate(self.agent_rows) if r}
        for _ns, r in self.reports:
            f.agent_status.setdefault(r.agent, []).append(r)
        if self.estimates:           # as read_run: the estimate is coquad/state, the truth
            f.estimate = series(self.estimates, SERIES_FIELDS["state"])
        for msg in self.diagnostic_msgs:
            add_diagnostics(f, msg)
        if self.states:
            f.state_steps_raw = np.array([r[0] for r in self.states], dtype=np.int64)
        return f

    # --- the file -------------------------------------------------------------------------
    def _types(self) -> dict:
        from coquad_ros.msgdefs import message_class
        names = [topics.STATE, topics.ODOMETRY, topics.MARKERS, topics.REFERENCE,
                 topics.POSITION_REFERENCE, topics.REFERENCE_MARKERS, topics.SYSTEM_COMMAND,
                 topics.TRACKING_ERROR, topics.DIAGNOSTICS, topics.WIND]
        base = len(names)
        if self.estimates:
            names += [topics.GROUND_TRUTH, topics.SENSOR_STEP]
        types = {"/" + t: message_class(topics.MESSAGE_TYPES[t]) for t in names[:base]}
        command = message_class(topics.AGENT_COMMAND_TYPE)
        types.update({"/" + topics.agent_command(j + 1): command for j in range(self.n_agents)})
        status = message_class(topics.AGENT_STATUS_TYPE)
        types.update({"/" + topics.agent_status(j + 1): status for j in range(self.n_agents)})
        types.update({"/" + t: message_class(topics.MESSAGE_TYPES[t]) for t in names[base:]})
        if self.estimates:
            types.update(self.sensor_types)
        return types

    def write(self, directory: Path) -> Path:
        """``directory/run.mcap``: every message, per step in the order the graph makes them."""
        from coquad_campaign.messages import step_messages
        from coquad_tools.record_writer import write_mcap
        types = self._types()
        used = self.counts()
        return write_mcap(Path(directory) / "run.mcap", LIBRARY,
                          {t: cls for t, cls in types.items() if t in used},
                          step_messages(self, types))
