"""spring_common.ros_node: connections that rospy leaves unmade, on both sides.

Subscriber side (`SubscriptionRepair`): a subscription that rospy left unconnected is connected
again. Publisher side (`SubscriberWait`): a one-off message waits for every listed subscriber to
be connected, gives up once on a listed node that never connects, and the gesture server, which
sends its trajectories so, refuses a motion whose controller nobody runs.

rospy's registration race (see the module) cannot be provoked on demand; its outcome can: the
subscriber has no connection to a publisher that the master lists, and rospy will not try again.
Closing the subscriber's side of the connection leaves exactly that. The repair that every node of
the workspace runs (``init_node``; this test process's too) must connect it again, and messages
must flow again. A subscriber unregistered between a check and its repair is left alone (rospy's
transport would fail on it).
"""

from __future__ import annotations

import subprocess
import threading

from spring_common.testing import wait_for

TOPIC = "/subscription_repair_test"
GHOST = "/ghost_subscriber"  # registered with the master by hand, never connects


def test_a_dropped_subscription_is_connected_again(ros_node, subscription_repair) -> None:  # noqa: ANN001
    import rospy
    from std_msgs.msg import String

    publisher = subprocess.Popen(["rostopic", "pub", "-r", "20", TOPIC, "std_msgs/String", "hi"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    received: list[float] = []
    lock = threading.Lock()

    def on_message(_msg: String) -> None:
        with lock:
            received.append(rospy.get_time())

    sub = rospy.Subscriber(TOPIC, String, on_message, queue_size=5)
    try:
        wait_for(lambda: received, 30.0, f"messages on {TOPIC}")
        for connection in list(sub.impl.connections):
            connection.close()  # what the race leaves: listed publisher, no connection
        wait_for(lambda: not sub.impl.connections, 5.0, "the connection closed")
        closed_at = rospy.get_time()
        wait_for(lambda: any(t > closed_at for t in received), 10.0,
                 "messages again after the repair")  # fmt: skip
        # the repair did it (rospy itself never retries: see the module)
        assert TOPIC in [topic for topic, _ in subscription_repair.repaired]
    finally:
        sub.unregister()
        publisher.terminate()
        publisher.wait(10)


def test_an_unregistered_subscriber_is_not_connected(ros_node, subscription_repair) -> None:  # noqa: ANN001
    import rosgraph
    import rospy
    from std_msgs.msg import String

    topic = f"{TOPIC}_gone"
    publisher = subprocess.Popen(["rostopic", "pub", "-r", "5", topic, "std_msgs/String", "hi"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    master = rosgraph.Master(rospy.get_name())
    try:
        def publisher_uri() -> str:
            nodes = dict(master.getSystemState()[0]).get(topic, [])
            return master.lookupNode(nodes[0]) if nodes else ""

        uri = wait_for(publisher_uri, 30.0, f"a publisher of {topic}")
        sub = rospy.Subscriber(topic, String, lambda _msg: None)
        sub.unregister()  # what happens between a check of the repair and its transport
        assert subscription_repair._connect(topic, uri) is False  # no AttributeError, no link
    finally:
        publisher.terminate()
        publisher.wait(10)


def test_a_one_off_message_waits_for_the_listed_subscribers(ros_node) -> None:  # noqa: ANN001
    import rosgraph
    import rospy
    from spring_common.ros_node import SubscriberWait
    from std_msgs.msg import String

    topic = f"{TOPIC}_once"
    pub = rospy.Publisher(topic, String, queue_size=1)
    master = rosgraph.Master(rospy.get_name())
    echo = subprocess.Popen(["rostopic", "echo", "-n", "1", topic], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        wait_for(lambda: dict(master.getSystemState()[1]).get(topic), 30.0,
                 f"rostopic echo subscribed to {topic}")  # fmt: skip
        assert SubscriberWait(timeout_s=20.0).wait([pub]) == {}
        assert pub.get_num_connections() == 1
        pub.publish(String(data="once"))  # one message, not repeated: it must not be lost
        out, _ = echo.communicate(timeout=20.0)
        assert echo.returncode == 0 and "data: \"once\"" in out, out
    finally:
        echo.kill()
        pub.unregister()


def test_a_subscriber_that_never_connects_is_waited_for_once(ros_node) -> None:  # noqa: ANN001
    import time

    import rosgraph
    import rospy
    from spring_common.ros_node import SubscriberWait
    from std_msgs.msg import String

    topic = f"{TOPIC}_ghost"
    pub = rospy.Publisher(topic, String, queue_size=1)
    ghost = rosgraph.Master(GHOST)
    ghost_api = "http://127.0.0.1:9/"  # nothing answers there
    ghost.registerSubscriber(topic, "std_msgs/String", ghost_api)
    try:
        reach = SubscriberWait(timeout_s=0.5)
        start = time.monotonic()
        assert reach.wait([pub]) == {pub.resolved_name: {GHOST}}
        assert time.monotonic() - start >= 0.5
        start = time.monotonic()
        assert reach.wait([pub]) == {}  # given up on: not waited for again
        assert time.monotonic() - start < 0.4
    finally:
        ghost.unregisterSubscriber(topic, ghost_api)
        pub.unregister()


def test_a_gesture_whose_controller_nobody_runs_is_refused(ros_node, launch) -> None:  # noqa: ANN001
    """The description and the gesture server without the fake ARI: no node subscribes to the
    controllers' command topics, so a gesture ends at once, saying so."""
    import actionlib
    import rospy

    from spring_nvb_msgs.msg import GestureAction, GestureGoal, GestureResult

    launch("spring_bringup", "robot.launch")
    launch("gesture_generation", "gesture.launch", co_speech="false")
    client = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
    assert client.wait_for_server(rospy.Duration(60.0)), "no /behaviour/gesture"
    client.send_goal(GestureGoal(name="wave"))
    assert client.wait_for_result(rospy.Duration(10.0)), "no result"
    result = client.get_result()
    assert client.get_state() == actionlib.GoalStatus.ABORTED, client.get_goal_status_text()
    assert result.error_code == GestureResult.OTHER_ERROR, result.message
    assert result.message == ("nothing subscribes to /arm_right_controller/command: is the "
                              "controller running? (nothing was sent)"), result.message
