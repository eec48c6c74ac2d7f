"""The live view's accounting (coquad_viz.view), without ROS or a server."""

from coquad_model.status import OK, WARN
from coquad_viz.view import STATUS_NAME, ViewLedger

TOPICS = ("/coquad/state", "/agent_1/cmd")


def values(ledger):
    return dict(ledger.status().values)


def test_a_message_is_forwarded_only_while_a_client_is_subscribed():
    v = ViewLedger(TOPICS, 16, "ws://127.0.0.1:8765")
    assert v.take("/coquad/state") is False
    v.subscribe(3, "/coquad/state")
    assert v.take("/coquad/state") is True and v.take("/agent_1/cmd") is False
    v.unsubscribe(3, "/coquad/state")
    assert v.take("/coquad/state") is False
    s = values(v)
    assert (s["/coquad/state.received"], s["/coquad/state.forwarded"]) == (3, 1)
    assert (s["received"], s["forwarded"], s["clients_subscribed"]) == (4, 1, 0)


def test_offered_counts_each_clients_messages_since_it_subscribed():
    v = ViewLedger(TOPICS, 16, "")
    v.subscribe(1, "/coquad/state")
    for _ in range(5):
        v.take("/coquad/state")
    v.subscribe(2, "/coquad/state")
    v.subscribe(2, "/agent_1/cmd")
    v.subscribe(2, "/agent_1/cmd")           # a repeated subscription counts once
    for _ in range(3):
        v.take("/coquad/state")
        v.take("/agent_1/cmd")
    v.unsubscribe(2, "/agent_1/cmd")
    v.take("/agent_1/cmd")                    # nobody subscribed: not offered to anyone
    assert (v.offered(1), v.offered(2)) == (8, 6)
    v.unsubscribe(1, "/coquad/state")
    v.take("/coquad/state")
    assert (v.offered(1), v.offered(2)) == (8, 7)
    assert values(v)["client_1.offered"] == 8 and v.clients() == (1, 2)


def test_a_gap_in_a_per_step_topics_stamps_is_counted_lost():
    v = ViewLedger(TOPICS, 16, "", per_step=["/agent_1/cmd"], period_ns=4_000_000)
    v.subscribe(1, "/agent_1/cmd")
    for k in (0, 1, 2, 5, 6, 6, 4, 10):     # 3, 4 missing (4 comes late), 7..9 missing
        v.take("/agent_1/cmd", 4_000_000 * k)
    assert v.lost["/agent_1/cmd"] == 5
    v.take("/coquad/state", 0)
    v.take("/coquad/state", 400_000_000)     # not a per-step topic of this ledger
    assert v.lost["/coquad/state"] == 0
    v.unsubscribe(1, "/agent_1/cmd")         # the gap while nobody wants it is no loss
    v.subscribe(1, "/agent_1/cmd")
    v.take("/agent_1/cmd", 4_000_000 * 50)
    assert v.lost["/agent_1/cmd"] == 5


def test_the_servers_outbox_full_reports_and_losses_make_it_warn():
    v = ViewLedger(TOPICS, 16, "ws://h:1", per_step=["/agent_1/cmd"], period_ns=10)
    assert v.status().level == OK and v.status().name == STATUS_NAME
    assert v.server_log("Registered client 127.0.0.1:5") is False
    assert v.server_log("outbox for client 127.0.0.1:40000 full") is True
    v.server_log("outbox for client 127.0.0.1:40000 full")
    v.take("/agent_1/cmd", 0)
    v.take("/agent_1/cmd", 50)
    s = v.status()
    assert s.level == WARN and "2 outbox-full reports" in s.message
    d = dict(s.values)
    assert (d["outbox_full 127.0.0.1:40000"], d["outbox_full_reports"], d["lost"],
            d["/agent_1/cmd.lost"]) == (2, 2, 4, 4)
    assert "/coquad/state.lost" not in d        # only the topics that lost something


def test_the_view_wants_the_topics_a_client_is_subscribed_to():
    v = ViewLedger(TOPICS, 16, "")
    assert v.wanted() == set()
    v.subscribe(1, "/agent_1/cmd")
    v.subscribe(2, "/agent_1/cmd")
    v.subscribe(2, "/not/a/channel")        # ignored
    assert v.wanted() == {"/agent_1/cmd"}
    v.unsubscribe(1, "/agent_1/cmd")
    assert v.wanted() == {"/agent_1/cmd"}
    v.unsubscribe(2, "/agent_1/cmd")
    assert v.wanted() == set()
