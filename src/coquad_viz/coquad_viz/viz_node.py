"""The ``viz`` node: every topic of the graph, as it travels (CDR), on a Foxglove WebSocket
server, with its ``ros2msg`` schema (``channels_ros``): Foxglove or Lichtblick open
``ws://HOST:PORT`` and show the flight live, with the layout ``share/coquad_viz/layouts``.

Thin: a raw subscription per topic hands each message's bytes to its channel unchanged
(no deserialisation); ``log_time`` is the sim time of the newest state (its stamp, read from
its bytes, as the recorder does), so the live view and ``run.mcap`` share a time axis.
Off the critical path: its readers are best effort (``coquad_ros.qos.VIEW``: no writer keeps,
resends or waits for anything for it), the launcher waits for none of it, and the server
never blocks (a slow client's messages are dropped for it). The counts (``view.ViewLedger``)
are its status on /diagnostics every ``status_period_s``.
"""

from __future__ import annotations

import logging

import foxglove
from foxglove import Channel, Context, Schema
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node

from coquad_ros import qos, topics
from coquad_ros.diagnostics import DiagnosticsPublisher
from coquad_ros.graph import resolve
from coquad_ros.msgdefs import message_class
from coquad_ros.node_main import node_main
from coquad_ros.parameters import declare_specs, declare_vehicle
from coquad_tools.cdr import stamp_ns
from coquad_viz.channels_ros import MESSAGE_ENCODING, SCHEMA_ENCODING, channel_table
from coquad_viz.params import VIZ_PARAMETERS
from coquad_viz.view import ViewLedger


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
        v = declare_specs(self, VIZ_PARAMETERS)
        n_agents = declare_vehicle(self).n_agents
        table = channel_table(n_agents, v["sensing"], self.get_namespace())
        foxglove.set_log_level("INFO")
        # held: the SDK disconnects a context's channels from its server when it is dropped
        self.foxglove_context = context = Context()
        self.server = None
        ledger = ViewLedger([c.topic for c in table], v["backlog_messages"], "")
        logging.getLogger("foxglove").addHandler(_ServerLog(ledger))
        self.server = foxglove.start_server(
            name="coquad", host=v["host"], port=v["port"], context=context,
            server_listener=_Clients(ledger), message_backlog_size=v["backlog_messages"])
        ledger.address = f"ws://{v['host']}:{self.server.port}"
        self.ledger, self.sim_time_ns = ledger, 0
        self.get_logger().info(f"live view on {ledger.address} ({len(table)} topics)")
        state = resolve(topics.STATE, self.get_namespace())
        for c in table:
            channel = Channel(c.topic, message_encoding=MESSAGE_ENCODING, context=context,
                              schema=Schema(name=c.type, encoding=SCHEMA_ENCODING,
                                            data=c.schema.encode()))
            lost = SubscriptionEventCallbacks(
                message_lost=lambda info, t=c.topic: ledger.dds_lost(t, info.total_count_change))
            self.create_subscription(message_class(c.type), c.topic,
                                     self._forward(c.topic, channel, c.topic == state),
                                     qos.VIEW, raw=True, event_callbacks=lost)
        self._diag = DiagnosticsPublisher(self)
        self.create_timer(v["status_period_s"], self._publish_status)

    def _forward(self, topic: str, channel: Channel, is_state: bool):
        take, log = self.ledger.take, channel.log

        def forward(data: bytes) -> None:
            if is_state:
                self.sim_time_ns = stamp_ns(data)
            if take(topic):
                log(data, log_time=self.sim_time_ns)
        return forward

    def _publish_status(self) -> None:
        self._diag.publish(self.ledger.status(), self.sim_time_ns)

    def destroy_node(self) -> None:
        if self.server is not None:
            self.server.stop()
        super().destroy_node()


main = node_main(VizNode)
