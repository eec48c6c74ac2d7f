"""The inspector's view of a live graph: one hidden node, queries that leave it out."""

from __future__ import annotations

import os
import time

import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from coquad_ros.qos import keep_last
from coquad_ros.topics import CLOCK

SPIN_SLICE_S = 0.05
_OWN_PREFIX = "_coquad_inspect_"
UNKNOWN_NAME = "_UNKNOWN_"          # rmw's placeholder for a node not yet discovered


class Inspector:
    """One hidden node plus an executor; every query excludes the node's own endpoints."""

    def __init__(self, args):
        kw = {}
        if args.domain_id is not None:
            kw["domain_id"] = args.domain_id
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context, **kw)
        self.namespace = _norm_ns(args.namespace)
        self.name = f"{_OWN_PREFIX}{os.getpid()}"
        self.node = rclpy.create_node(self.name, namespace=self.namespace or "/",
                                      context=self.context, enable_rosout=False,
                                      start_parameter_services=False)
        self.executor = _make_executor(self.context)
        self.executor.add_node(self.node)
        self.show_all = args.all

    def close(self) -> None:
        try:
            self.node.destroy_node()
        finally:
            self.context.try_shutdown()

    # --- waiting -------------------------------------------------------------------------
    def spin_for(self, seconds: float) -> None:
        """Process callbacks for ``seconds`` (wall clock)."""
        deadline = time.monotonic() + seconds
        while self.context.ok():
            left = deadline - time.monotonic()
            if left <= 0:
                return
            self.executor.spin_once(timeout_sec=min(SPIN_SLICE_S, left))

    def spin_until(self, predicate, timeout_s: float) -> bool:
        """Spin until ``predicate()`` is true or ``timeout_s`` passes; returns the predicate."""
        deadline = time.monotonic() + timeout_s
        while self.context.ok():
            if predicate():
                return True
            left = deadline - time.monotonic()
            if left <= 0:
                return bool(predicate())
            self.executor.spin_once(timeout_sec=min(SPIN_SLICE_S, left))
        return False

    def wait_settled(self, snapshot, timeout_s: float, settle_s: float, expect=None) -> None:
        """Spin until ``expect`` (a name) is in ``snapshot()``, or until the snapshot is non-empty
        and unchanged for ``settle_s``, or until ``timeout_s``."""
        state = {"last": None, "since": time.monotonic()}

        def done():
            snap = snapshot()
            now = time.monotonic()
            if expect is not None:
                return any(expect == s or (isinstance(s, tuple) and expect == s[0])
                           for s in snap)
            if snap != state["last"]:
                state["last"], state["since"] = snap, now
                return False
            return bool(snap) and now - state["since"] >= settle_s

        self.spin_until(done, timeout_s)

    # --- queries -------------------------------------------------------------------------
    def resolve(self, name: str) -> str:
        if name.startswith("/"):
            return name.rstrip("/") or "/"
        return f"{self.namespace}/{name}" if self.namespace else f"/{name}"

    def _in_ns(self, full: str) -> bool:
        return not self.namespace or full == self.namespace or full.startswith(
            self.namespace + "/")

    def _visible(self, full: str) -> bool:
        return self.show_all or not any(p.startswith("_") for p in full.split("/") if p)

    def nodes(self) -> list[str]:
        out = []
        for name, ns in self.node.get_node_names_and_namespaces():
            if name.startswith(_OWN_PREFIX):
                continue
            full = (ns.rstrip("/") + "/" + name) if ns != "/" else "/" + name
            if self._in_ns(full) and self._visible(full):
                out.append(full)
        return sorted(set(out))

    def endpoints(self, topic: str) -> tuple[list, list]:
        pubs = [e for e in self.node.get_publishers_info_by_topic(topic)
                if not e.node_name.startswith(_OWN_PREFIX)]
        subs = [e for e in self.node.get_subscriptions_info_by_topic(topic)
                if not e.node_name.startswith(_OWN_PREFIX)]
        return pubs, subs

    def topics(self) -> list[tuple[str, list[str]]]:
        """Topics with at least one endpoint besides this node: [(name, types)]."""
        out = []
        for name, types in self.node.get_topic_names_and_types():
            if not (self._in_ns(name) or name == CLOCK) or not self._visible(name):
                continue
            pubs, subs = self.endpoints(name)
            if pubs or subs:
                out.append((name, sorted(types)))
        return sorted(out)

    def services(self) -> list[tuple[str, list[str]]]:
        out = []
        for name, types in self.node.get_service_names_and_types():
            if self._in_ns(name) and self._visible(name):
                out.append((name, sorted(types)))
        return sorted(out)

    def topic_type(self, topic: str) -> str | None:
        for name, types in self.node.get_topic_names_and_types():
            if name == topic and types and self.endpoints(topic)[0]:
                return types[0]
        return None


def _norm_ns(ns: str | None) -> str:
    if not ns:
        return ""
    return "/" + ns.strip("/") if ns.strip("/") else ""


def _make_executor(context):
    try:
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    except (ImportError, TypeError):  # pragma: no cover - older rclpy
        from rclpy.executors import SingleThreadedExecutor
        return SingleThreadedExecutor(context=context)



def subscription_qos(publishers, history: bool = True) -> QoSProfile:
    """A QoS that matches every publisher: reliable / transient-local only if all offer it
    (and ``history``: a rate measurement must not count the samples a transient-local writer
    keeps for late joiners, which arrive at once)."""
    reliable = bool(publishers) and all(
        p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers)
    latched = history and bool(publishers) and all(
        p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers)
    return keep_last(10, ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                     DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
