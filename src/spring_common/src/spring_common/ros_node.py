"""``init_node``: rospy.init_node, plus a repair of subscriptions that rospy leaves unconnected.

rospy hands each new publisher list to its connection thread through a queue, and that thread
keeps only the newest list of a topic. When a node subscribes at the moment a publisher of the
topic registers (a stack starting up), the master's ``publisherUpdate`` (naming the publisher)
can be queued before the answer to ``registerSubscriber`` (naming none yet): the thread then sees
only the empty list and never connects. Seen here on a loaded machine: the interaction manager
never received ``/behaviour/gesture/result`` (the server looked absent for good), a test never
received ``/odom``. `SubscriptionRepair` asks the master, every ``period_s``, for the publishers
of this node's subscriptions, and connects the subscription itself (``requestTopic`` to the
publisher, then rospy's TCPROS transport, as rospy's own connection thread does) to any publisher
it has not been connected to at two checks in a row (a connection being made now is left alone).
It goes around rospy's queue on purpose: a list queued there could hide a newer one, which is the
race itself.

`SubscriberWait` is the publisher's side of the same race, for a message that is sent once and
must not be lost (a gesture's trajectory): it waits until the publisher is connected to every
node that the master lists as a subscriber of its topic.
"""

from __future__ import annotations

import time
import xmlrpc.client
from collections.abc import Sequence

import rosgraph
import rospy
from rospy.impl.registration import get_topic_manager
from rospy.impl.tcpros import get_tcpros_handler

REPAIR_PERIOD_S = 2.0


class SubscriptionRepair:
    """Reconnects this node's subscriptions to publishers that rospy missed (see the module)."""

    def __init__(self, period_s: float = REPAIR_PERIOD_S) -> None:
        self._master = rosgraph.Master(rospy.get_name())
        self._unconnected: set[tuple[str, str]] = set()  # (topic, URI) seen at the last check
        self.repaired: list[tuple[str, str]] = []  # (topic, publisher URI) handed back to rospy
        self._timer = rospy.Timer(rospy.Duration(period_s), self._check)

    def shutdown(self) -> None:
        self._timer.shutdown()

    def _check(self, _event: rospy.timer.TimerEvent | None = None) -> None:
        try:
            self.check()
        except (OSError, xmlrpc.client.Error, rosgraph.MasterException):
            pass  # the master or a node is going away: the next period tries again

    def check(self) -> list[tuple[str, str]]:
        """One pass: the (topic, publisher URI) pairs handed back to rospy now."""
        manager = get_topic_manager()
        subscribed = {name for name, _ in manager.get_subscriptions()}
        if not subscribed:
            return []
        publishers, _, _ = self._master.getSystemState()
        found, unconnected = [], set()
        for topic, nodes in publishers:
            sub = manager.get_subscriber_impl(topic) if topic in subscribed else None
            if sub is None or len(sub.connections) >= len(nodes):
                continue
            uris = [u for u in (self._uri(node) for node in nodes) if u]
            missing = {(topic, u) for u in uris if not sub.has_connection(u)}
            unconnected |= missing
            for _, uri in sorted(missing & self._unconnected):  # still unconnected a period later
                if not sub.has_connection(uri) and self._connect(topic, uri):
                    found.append((topic, uri))
        self._unconnected = unconnected
        self.repaired += found
        return found

    @staticmethod
    def _connect(topic: str, uri: str) -> bool:
        """What rospy's ``_connect_topic`` does: ask the publisher for a TCPROS channel, then
        hand rospy the transport. False when the publisher does not answer (gone, refusing),
        rospy connected it meanwhile, or this node's subscriber went away meanwhile
        (unregistered: rospy's ``create_transport`` would fail on it with an AttributeError)."""
        tcpros = get_tcpros_handler()
        try:
            code, _, params = xmlrpc.client.ServerProxy(uri).requestTopic(
                rospy.get_name(), topic, tcpros.get_supported())
        except (OSError, xmlrpc.client.Error):
            return False
        if code != 1:
            return False
        # rospy's own thread may have connected meanwhile (requestTopic is slow at start-up): a
        # second connection to the publisher would make rospy drop the first, and what was on it
        sub = get_topic_manager().get_subscriber_impl(topic)
        if sub is not None and sub.has_connection(uri):
            return False
        try:
            code, _, _ = tcpros.create_transport(topic, uri, params)
        except AttributeError:  # unregistered between the check and the transport
            return False
        if code == 1:
            rospy.loginfo(f"ros_node: connected {topic} to {uri} (rospy had missed that publisher)")
        return code == 1

    def _uri(self, node: str) -> str:
        """The node's URI now (not cached: a node restarted under its name has a new one)."""
        try:
            return self._master.lookupNode(node)
        except rosgraph.MasterError:
            return ""  # gone meanwhile


class SubscriberWait:
    """Waits, before a one-off message, until each publisher reaches its topic's subscribers.

    A subscriber that the master lists but that is not connected yet would lose the message: a
    gesture's first trajectory, sent while the controller's subscription is being made (a stack
    starting, a controller respawned), never reaches the arm. A listed node that is still not
    connected after ``timeout_s`` (a process killed without unregistering) is logged and not
    waited for again while it stays unconnected.
    """

    def __init__(self, timeout_s: float, poll_s: float = 0.05) -> None:
        self.timeout_s = timeout_s
        self.poll_s = poll_s
        self._master = rosgraph.Master(rospy.get_name())
        self._given_up: set[tuple[str, str]] = set()  # (topic, node) not waited for again

    def wait(self, publishers: Sequence[rospy.Publisher]) -> dict[str, set[str]]:
        """Returns, per topic, the listed subscribers still unconnected (empty: all reached)."""
        deadline = time.monotonic() + self.timeout_s
        missing = self._unconnected(publishers)
        while missing and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(self.poll_s)
            missing = self._unconnected(publishers)
        for topic, nodes in missing.items():
            rospy.logwarn(f"{topic}: {', '.join(sorted(nodes))} subscribed but did not connect "
                          f"within {self.timeout_s:.1f} s; sending without waiting for them")
            self._given_up |= {(topic, node) for node in nodes}
        return missing

    def _unconnected(self, publishers: Sequence[rospy.Publisher]) -> dict[str, set[str]]:
        try:
            _, subscriptions, _ = self._master.getSystemState()
        except (OSError, xmlrpc.client.Error, rosgraph.MasterException):
            return {}  # no master to ask: send as rospy would
        listed = dict(subscriptions)
        me = rospy.get_name()
        missing = {}
        for pub in publishers:
            topic = pub.resolved_name
            connected = {c.endpoint_id for c in list(pub.impl.connections)}  # subscribers' names
            self._given_up -= {(topic, node) for node in connected}
            unconnected = {n for n in listed.get(topic, ())
                           if n != me and (topic, n) not in self._given_up} - connected
            if unconnected:
                missing[topic] = unconnected
        return missing


def init_node(name: str, repair_period_s: float = REPAIR_PERIOD_S, **kwargs: object
              ) -> SubscriptionRepair:
    """``rospy.init_node(name, **kwargs)`` and a running `SubscriptionRepair`: what every node
    and command-line client of the workspace starts with."""
    rospy.init_node(name, **kwargs)
    return SubscriptionRepair(repair_period_s)
