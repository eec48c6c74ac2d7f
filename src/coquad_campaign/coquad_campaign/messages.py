"""The messages of a runner's ``Record``, filled as the nodes fill them, serialized (CDR).

One reused message per topic, as each node keeps one: the sim's agent reports, state,
odometry and markers (their writers, ``coquad_ros.odometry_wire`` and ``marker_wire``), the
guidance's references, the controller's command and tracking error, the allocator's agent
commands, the sim's statuses; with sensing the sim's sensor messages and manifests as it
filled them, its truth and the estimator's state.
"""

from __future__ import annotations

from collections.abc import Iterator

from coquad_campaign import record as rec
from coquad_model.stamps import time_ns
from coquad_ros import topics


def step_messages(r, types: dict) -> Iterator[tuple[str, int, bytes]]:
    """(topic, log time [ns], CDR) of every message of the record ``r``, step by step."""
    import numpy as np
    from rclpy.serialization import serialize_message as ser

    from coquad_ros import conversions as cv
    from coquad_ros import telemetry
    from coquad_ros.marker_wire import MarkerWriter, ReferenceMarkerWriter
    from coquad_ros.odometry_wire import OdometryWriter
    m = {t: cls() for t, cls in types.items()}
    m.update({rec.STATE: cv.new_state(), rec.REFERENCE: cv.new_reference(),
              rec.POSREF: cv.new_position_reference(), rec.COMMAND: cv.new_system_command(),
              rec.ERROR: cv.new_tracking_error(), rec.ODOM: OdometryWriter(),
              rec.WIND: telemetry.new_wind(), rec.MARKERS: MarkerWriter(r.model),
              rec.REFMARKERS: ReferenceMarkerWriter()})
    if rec.TRUTH in m:
        m[rec.TRUTH] = cv.new_state()
    agent_topics = ["/" + topics.agent_command(j + 1) for j in range(r.n_agents)]
    for j, t in enumerate(agent_topics):
        m[t] = cv.new_agent_command(j + 1)
    status_topics = ["/" + topics.agent_status(j + 1) for j in range(r.n_agents)]
    for j, t in enumerate(status_topics):
        m[t] = cv.new_agent_status(j + 1)
    ri = 0
    diags = sorted(r.diagnostic_msgs, key=lambda d: (d.header.stamp.sec, d.header.stamp.nanosec))
    di = 0
    answers = {row[0]: i for i, row in enumerate(r.references)}
    agents = [{row[0]: row for row in rows} for rows in r.agent_rows]
    for i, srow in enumerate(r.states):
        k = srow[0]
        ns, q, odometry, markers, thrusts = r.extra[i]
        sec, nsec = divmod(ns, 1_000_000_000)
        x = np.array([v for part in srow[2:] for v in part])
        while ri < len(r.reports) and r.reports[ri][0] <= ns:   # before the state, as the sim
            rns, rep = r.reports[ri]
            ri += 1
            msg = m[status_topics[rep.agent - 1]]
            msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(rns, 1_000_000_000)
            yield status_topics[rep.agent - 1], ns, ser(cv.fill_agent_status(msg, rep))
        if r.estimates:           # sensing: the sim's sensors, the truth, the estimator's state
            _ns, measured, manifest = r.sensor_msgs[i]
            for name, msg in measured:
                yield "/" + name, ns, ser(msg)
            yield rec.SENSOR_STEP, ns, ser(manifest)
            s = m[rec.TRUTH]
            s.header.stamp.sec, s.header.stamp.nanosec, s.step = sec, nsec, k
            yield rec.TRUTH, ns, ser(cv.fill_state(s, x))
            est = np.array([v for part in r.estimates[i][2:] for v in part])
        else:
            est = x
        s = m[rec.STATE]
        s.header.stamp.sec, s.header.stamp.nanosec, s.step = sec, nsec, k
        yield rec.STATE, ns, ser(cv.fill_state(s, est))
        if odometry:
            yield rec.ODOM, ns, m[rec.ODOM].pack(x, q, sec, nsec)
        if markers:
            yield rec.MARKERS, ns, m[rec.MARKERS].pack(x, sec, nsec, thrusts)
        if k in r.winds:
            yield rec.WIND, ns, ser(telemetry.fill_wind(m[rec.WIND], r.winds[k][1], sec, nsec))
        while di < len(diags) and time_ns(diags[di].header.stamp) <= ns:
            yield rec.DIAGNOSTICS, ns, ser(diags[di])
            di += 1
        a = answers.get(k)
        if a is None:
            continue
        ref, pos = r.references[a], r.position_references[a]
        cmd, err = r.commands[a], r.errors[a]
        msg = m[rec.REFERENCE]
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = sec, nsec, k
        yield rec.REFERENCE, ns, ser(cv.fill_reference(msg, np.array(
            [*ref[2], *ref[3], *ref[4], ref[5], ref[6], ref[7]])))
        msg = m[rec.POSREF]
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = sec, nsec, k
        yield rec.POSREF, ns, ser(cv.fill_position_reference(msg, np.array(
            [*pos[2], *pos[3], *pos[4], *pos[5], pos[6]])))
        if k % telemetry.REFERENCE_MARKER_EVERY_STEPS == 0:
            yield rec.REFMARKERS, ns, m[rec.REFMARKERS].pack(msg.position_ned_m,
                                                             msg.setpoint_ned_m, sec, nsec)
        msg = m[rec.COMMAND]
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = sec, nsec, k
        yield rec.COMMAND, ns, ser(cv.fill_system_command(msg, [cmd[2], *cmd[3]]))
        msg = m[rec.ERROR]
        msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = sec, nsec, k
        yield rec.ERROR, ns, ser(cv.fill_tracking_error(msg, [*err[2], *err[3], err[4], err[5]],
                                                        err[6]))
        for t, rows in zip(agent_topics, agents):
            row = rows.get(k)
            if row is None:
                continue
            msg = m[t]
            msg.header.stamp.sec, msg.header.stamp.nanosec, msg.step = sec, nsec, k
            yield t, ns, ser(cv.fill_agent_command(msg, row[2:6], row[6]))
    for d in diags[di:]:
        st = d.header.stamp
        yield rec.DIAGNOSTICS, time_ns(st), ser(d)
