"""QoS profiles of the coquad graph, named once (principle 5).

Everything on the lockstep path is RELIABLE: a lost state or command would stall the step
(lockstep) or silently hold an old command (real time), and the flight record must lose
nothing. A reliable writer can only resend what its history still holds, so the depth (100
samples, 0.1-0.4 s of steps) covers a busy recorder's retransmission window; it is bounded
memory, and in lockstep only one step is in flight, so no control backlog can build.
"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

_DEPTH = 100


def keep_last(depth: int, reliability: ReliabilityPolicy,
              durability: DurabilityPolicy) -> QoSProfile:
    """A keep-last profile (every topic profile of coquad and of its PX4 bridge is one): the
    newest ``depth`` samples, with ``reliability`` and ``durability``."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth, reliability=reliability,
                      durability=durability)


#: state, references, system command, per-agent commands. TRANSIENT_LOCAL because DDS matches
#: a writer and a reader separately on each side: a reader can see the writer (and the graph
#: be "connected") before the writer has matched the reader, and a volatile sample written in
#: that window never reaches it (seen: step 0 of a lockstep run lost, the failsafe flew it).
#: With transient-local writer and reader, the writer sends its history when it matches.
#: A reader that joins late (a restarted node) first gets up to _DEPTH old samples: every
#: message carries its step, and the step protocol ignores stale ones.
CONTROL = keep_last(_DEPTH, ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)

#: agent_j/status: a report is published on change and at the driver's heartbeat; a reader
#: that joins late (a restarted allocator) gets the newest ones at once (transient local)
AGENT_STATUS = keep_last(10, ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)

#: telemetry for tools (odometry, markers, tracking errors, diagnostics): reliable too, so that
#: the recorder loses nothing and RViz/Foxglove's default (reliable) subscriptions match.
TELEMETRY = keep_last(_DEPTH, ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE)

#: /clock: rclpy's time source subscribes best-effort, which matches a reliable writer.
CLOCK = keep_last(_DEPTH, ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE)

#: goals: reliable, transient-local so that a goal published just before the guidance
#: subscribed is still delivered once.
GOAL = keep_last(1, ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)

#: recorder subscriptions: deep queue so that a burst while writing loses nothing.
RECORDER = keep_last(1000, ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE)

#: observers that only want the newest sample and take it when they poll (the launcher's
#: monitor): best effort keep-last 1 matches the reliable writers and costs them nothing.
LATEST = keep_last(1, ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.VOLATILE)

#: observers that take every sample of the last moments when they poll (the launcher's view of
#: the diagnostics): best effort, so a slow poller costs the writers nothing.
POLLED = keep_last(50, ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.VOLATILE)

#: the live view's readers (``coquad_viz``) of every topic: best effort, so that no writer
#: keeps a sample, resends it, or waits for an acknowledgement for it (the sim's wait for its
#: reports' readers, decision 0012, counts only reliable readers); keep last 50 (0.2 s of
#: steps) is a burst of a busy viewer's executor, older samples are dropped and counted
VIEW = keep_last(50, ReliabilityPolicy.BEST_EFFORT, DurabilityPolicy.VOLATILE)

#: service servers: every request kept until it is answered (rcl's default keeps 10, and a
#: burst of calls then goes unanswered)
SERVICE = QoSProfile(history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)
