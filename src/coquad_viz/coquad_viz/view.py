"""The live view's accounting: what it took from the graph and what it handed to the
Foxglove server, per topic and per client, as the view's status on /diagnostics. Pure.

The Foxglove SDK's server (foxglove-sdk 0.30) never blocks the caller of ``Channel.log``: it
puts the message on each subscribed client's bounded queue (``message_backlog_size``) and,
when that queue is full (a slow or stalled client), drops that client's oldest messages. It
does not expose how many it dropped; it logs ``outbox for client ADDR full``, at most once
per 30 s over all clients. So the view counts what is exact, and says what it cannot:

- per topic (the view subscribes a topic only while a client subscribes to its channel):
  ``received`` (taken from DDS), ``forwarded`` (handed to the server while a client
  was subscribed), and for a per-step topic ``lost``: the steps missing between two of its
  messages' stamps (its best-effort reader's queue overflowed or the transport dropped
  them; a sample lost after the newest one received is not known yet). Losses of the other
  topics are not counted: their stamps have no fixed spacing;
- per client: ``offered``, the messages handed to the server for it since it subscribed;
  what it did not read of them the server dropped, at least ``offered - backlog - what its
  socket buffers hold`` for a client that reads nothing;
- ``outbox_full``: the server's reports that it dropped a client's messages (per address).
"""

from __future__ import annotations

import re

from coquad_model.status import OK, WARN, Status

#: the SDK's log line when it drops a client's messages (send_lossy.rs)
_OUTBOX_FULL = re.compile(r"outbox for client (\S+) full")
STATUS_NAME = "viz: live view"


class ViewLedger:
    """The counts of one view of ``topic_names`` with a server of ``backlog`` messages per
    client. ``take`` runs in the view's executor, the client events in the server's threads:
    every shared container is replaced, never mutated while another thread may iterate it."""

    def __init__(self, topic_names, backlog: int, address: str, per_step=(),
                 period_ns: int = 4_000_000) -> None:
        self.topics = tuple(topic_names)
        self.backlog, self.address = backlog, address
        #: [ns] newest stamp of each per-step topic (one message per ``period_ns``)
        self._stamps: dict[str, int | None] = dict.fromkeys(per_step)
        self.period_ns = period_ns
        self.received = dict.fromkeys(self.topics, 0)
        self.forwarded = dict.fromkeys(self.topics, 0)
        self.lost = dict.fromkeys(self.topics, 0)
        #: topic -> clients subscribed to it (a tuple, replaced on each change)
        self.subscribers: dict[str, tuple[int, ...]] = dict.fromkeys(self.topics, ())
        #: (client, topic) -> ``forwarded[topic]`` when it subscribed; offered counted so far
        self._since: dict[tuple[int, str], int] = {}
        self._offered: dict[int, int] = {}
        self.outbox_full: dict[str, int] = {}

    def take(self, topic: str, stamp_ns: int | None = None) -> bool:
        """One message of ``topic`` (stamped ``stamp_ns``) from DDS: is it to be handed to the
        server (a client is subscribed)?"""
        self.received[topic] += 1
        if stamp_ns is not None and topic in self._stamps:
            last = self._stamps[topic]
            if last is not None and stamp_ns > last:
                self.lost[topic] += max(0, round((stamp_ns - last) / self.period_ns) - 1)
            self._stamps[topic] = stamp_ns if last is None else max(last, stamp_ns)
        if self.subscribers[topic]:
            self.forwarded[topic] += 1
            return True
        return False

    def wanted(self) -> set[str]:
        """The topics a client is subscribed to."""
        return {t for t, clients in list(self.subscribers.items()) if clients}

    def subscribe(self, client: int, topic: str) -> None:
        if topic not in self.subscribers or client in self.subscribers[topic]:
            return
        self._since[(client, topic)] = self.forwarded[topic]
        self._offered.setdefault(client, 0)
        self.subscribers[topic] = (*self.subscribers[topic], client)

    def unsubscribe(self, client: int, topic: str) -> None:
        if client not in self.subscribers.get(topic, ()):
            return
        self.subscribers[topic] = tuple(c for c in self.subscribers[topic] if c != client)
        self._offered[client] += self.forwarded[topic] - self._since.pop((client, topic))
        if topic in self._stamps and not self.subscribers[topic]:
            self._stamps[topic] = None     # unsubscribed: the gap until again is not a loss

    def server_log(self, text: str) -> bool:
        """A line of the SDK's log: counted when it says a client's outbox was full."""
        m = _OUTBOX_FULL.search(text)
        if m:
            self.outbox_full[m.group(1)] = self.outbox_full.get(m.group(1), 0) + 1
        return m is not None

    def offered(self, client: int) -> int:
        """Messages handed to the server for ``client`` since it first subscribed."""
        live = sum(self.forwarded[t] - n for (c, t), n in list(self._since.items())
                   if c == client)
        return self._offered.get(client, 0) + live

    def clients(self) -> tuple[int, ...]:
        return tuple(sorted(self._offered))

    def status(self) -> Status:
        """The view's status: WARN once the server reported a full outbox or DDS lost
        samples for the view (the graph never waits for it either way)."""
        subscribed = sorted({c for cs in self.subscribers.values() for c in cs})
        lost = sum(self.lost.values())
        full = sum(self.outbox_full.values())
        if full or lost:
            level = WARN
            message = (f"serving {self.address}: dropped for slow clients "
                       f"({full} outbox-full reports), {lost} samples lost before the view")
        else:
            level, message = OK, (f"serving {self.address}: {len(subscribed)} subscribed "
                                  "clients")
        values = [("address", self.address), ("backlog_messages", self.backlog),
                  ("clients_subscribed", len(subscribed)),
                  ("received", sum(self.received.values())),
                  ("forwarded", sum(self.forwarded.values())), ("lost", lost),
                  ("outbox_full_reports", full)]
        values += [(f"outbox_full {a}", n) for a, n in sorted(self.outbox_full.items())]
        values += [(f"client_{c}.offered", self.offered(c)) for c in self.clients()]
        for t in self.topics:
            values += [(f"{t}.received", self.received[t]), (f"{t}.forwarded",
                                                              self.forwarded[t])]
            if self.lost[t]:
                values.append((f"{t}.lost", self.lost[t]))
        return Status(STATUS_NAME, level, message, tuple(values))
