"""When the graph is connected: the endpoints of the contract the launcher waits for."""

from __future__ import annotations

from dataclasses import replace
import re

from coquad_ros import topics
from coquad_ros.graph import AGENT_STATUS_PATTERN, OBSERVERS

#: a replacement need not read these: it may keep its own clock, and need not take the
#: recorder's back-pressure
NOT_READ_BY_REPLACEMENTS = (topics.CLOCK, topics.RECORD_PROGRESS)
#: the sim's lockstep manifest: a plant that replaces the sim need not publish it (the
#: estimator then steps on its inputs' stamps or a timer, ``estimator.step_source``)
NOT_PUBLISHED_BY_REPLACEMENTS = (topics.SENSOR_STEP,)


def _optional_for_replacements(name: str) -> bool:
    """Topics a node replacing the sim need not publish: the manifest, and the agents'
    reports (a driver without them flies; the allocator then acts on its residuals only)."""
    return name in NOT_PUBLISHED_BY_REPLACEMENTS or re.fullmatch(AGENT_STATUS_PATTERN,
                                                                  name) is not None


def expected_endpoints(spec, started: set[str], other_hosts: bool,
                       nowhere: frozenset[str] = frozenset()) -> tuple[int, int]:
    """(publishers, subscribers) of one topic the launcher waits for before the start.

    ``--only`` (``other_hosts``): the rest of the contract runs elsewhere, wait for all of it,
    the recorder of another host included (started before its subscriptions, it would miss
    the first steps), except the nodes in ``nowhere`` (``--without`` beside ``--only``: no
    host runs them). ``--without``: a replacement (a driver, your controller)
    need only do what the started nodes need (docs/interfaces.md, "Replacing a node"): one
    publisher of a topic a started node (not the recorder) subscribes to, one subscriber of a
    topic a started node publishes; the telemetry only the recorder listens to is optional.
    An observer (``coquad_ros.graph.OBSERVERS``, the live view) is waited for by no one.
    """
    started = set(started) - set(OBSERVERS)
    spec = replace(spec, publishers=tuple(p for p in spec.publishers if p not in OBSERVERS),
                   subscribers=tuple(s for s in spec.subscribers if s not in OBSERVERS))
    if other_hosts:
        skip = nowhere - started
        return (len([p for p in spec.publishers if p not in skip]),
                len([s for s in spec.subscribers if s not in skip]))
    users = [s for s in spec.subscribers if s != "recorder"]
    pubs = len([p for p in spec.publishers if p in started])
    if not pubs and _optional_for_replacements(spec.name):
        return 0, 0
    if any(p not in started for p in spec.publishers) and any(s in started for s in users):
        pubs += 1
    subs = len([s for s in users if s in started])
    # a replacement must listen to what it needs
    if pubs and any(s not in started for s in users) and \
            spec.name not in NOT_READ_BY_REPLACEMENTS:
        subs += 1
    if pubs and "recorder" in spec.subscribers and "recorder" in started:
        subs += 1
    return pubs, subs
