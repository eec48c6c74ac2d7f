"""The ``viz`` node: every topic of the graph, as it travels (CDR), on a Foxglove WebSocket
server, with its ``ros2msg`` schema (``channels_ros``): Foxglove or Lichtblick open
``ws://HOST:PORT`` and show the flight live, with the layout ``share/coquad_viz/layouts``.

Thin: a raw subscription per topic hands each message's bytes to its channel unchanged
(no deserialisation), from the topic's planned writer only (``coquad_ros.writer_gate``: the
view shows what the record holds); ``log_time`` is the message's header stamp (sim time,
read from its bytes as the recorder reads it; the newest one seen for a message without), so
the live view and ``run.mcap`` share a time axis. Off the critical path: a topic is
subscribed only while a client subscribes to its channel (``SYNC_PERIOD_S``), with
best-effort readers (``coquad_ros.qos.VIEW``: no writer keeps, resends or waits for anything
for them); the launcher waits for none of it; the server never blocks (a slow client's
messages are dropped for it). The counts (``view.ViewLedger``) are its status on
/diagnostics every ``status_period_s``.
"""

from __future__ import annotations

import logging

import foxglove
from foxglove import Channel, Context, Schema
from rclpy.node import Node

from coquad_model.params import vehicle_from_parameters
from coquad_ros import qos
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.msgdefs import message_class
from coquad_ros.node_main import node_main
from coquad_ros.parameters import declare_specs
from coquad_ros.wire import stamp_ns
from coquad_ros.writer_gate import WriterGate, with_values
from coquad_viz.channels_ros import MESSAGE_ENCODING, SCHEMA_ENCODING, channel_table
from coquad_viz.params import VIZ_NODE_PARAMETERS
from coquad_viz.view import ViewLedger

#: [s] wall: how often the subscriptions follow the clients' (the server's events come from
#: its own threads; rclpy's entities are made and destroyed in the executor's)
SYNC_PERIOD_S = 0.1


class _Clients:
    """The server's client events -> the ledger (``foxglove.websocket.ServerListener``)."""

    def __init__(self, ledger: ViewLedger) -> None:
        self.ledger = ledger

    def on_subscribe(self, client, channel) -> None:
        self.ledger.subscribe(client.id, channel.topic)

    def on_unsubscribe(self, client, channel) -> None:
        self.ledger.unsubscribe(client.id, channel.topic)


class _ServerLog(logging.Handler):
    """The SDK's log lines (its Rust log, bridged to Python's) -> the ledger."""

    def __init__(self, ledger: ViewLedger) -> None:
        super().__init__(logging.INFO)
        self.ledger = ledger

    def emit(self, record: logging.LogRecord) -> None:
        self.ledger.server_log(record.getMessage())


class VizNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("viz", **kwargs)
        v = declare_specs(self, VIZ_NODE_PARAMETERS)
        n_agents = vehicle_from_parameters(v).n_agents
        self.table = {c.topic: c for c in channel_table(n_agents, v["sensing"],
                                                        self.get_namespace())}
        foxglove.set_log_level("INFO")
        # held: the SDK disconnects a context's channels from its server when it is dropped
        self.foxglove_context = context = Context()
        self.server = None
        self.ledger = ledger = ViewLedger(
            self.table, v["backlog_messages"], "",
            per_step=[t for t, c in self.table.items() if c.per_step],
            period_ns=round(1e9 / v["control_rate_hz"]))
        logging.getLogger("foxglove").addHandler(_ServerLog(ledger))
        self.channels = {t: Channel(t, message_encoding=MESSAGE_ENCODING, context=context,
                                    schema=Schema(name=c.type, encoding=SCHEMA_ENCODING,
                                                  data=c.schema.encode()))
                         for t, c in self.table.items()}
        self.server = foxglove.start_server(
            name="coquad", host=v["host"], port=v["port"], context=context,
            server_listener=_Clients(ledger), message_backlog_size=v["backlog_messages"])
        ledger.address = f"ws://{v['host']}:{self.server.port}"
        #: [ns] the newest message time seen (sim time)
        self.time_ns = 0
        self.subscriptions_by_topic: dict = {}
        #: a contract topic is shown from its planned writer only, as the record has it
        self.writers = WriterGate(self)
        self.get_logger().info(f"live view on {ledger.address} ({len(self.table)} topics)")
        self._diag = DiagnosticsPublisher(self)
        self.create_timer(SYNC_PERIOD_S, self._sync)
        self.create_timer(v["status_period_s"], self._publish_status)

    def _sync(self) -> None:
        """Subscribe the topics a client wants, unsubscribe the others."""
        wanted, subs = self.ledger.wanted(), self.subscriptions_by_topic
        for topic in [t for t in subs if t not in wanted]:
            self.destroy_subscription(subs.pop(topic))
        for topic in [t for t in wanted if t not in subs]:
            c = self.table[topic]
            subs[topic] = self.create_subscription(
                message_class(c.type), topic,
                self.writers.wrap(topic, self._forward(topic, c.stamp_offset)), qos.VIEW,
                raw=True)

    def _forward(self, topic: str, offset: int | None):
        take, log = self.ledger.take, self.channels[topic].log

        def forward(data: bytes) -> None:
            stamp = None
            if offset is not None and len(data) >= offset + 8:
                self.time_ns = stamp = stamp_ns(data, offset)
            if take(topic, stamp):
                log(data, log_time=self.time_ns)
        return forward

    def _publish_status(self) -> None:
        self._diag.publish(with_values(self.ledger.status(), self.writers), self.time_ns)

    def destroy_node(self) -> None:
        if self.server is not None:
            self.server.stop()
        super().destroy_node()


main = node_main(VizNode)
