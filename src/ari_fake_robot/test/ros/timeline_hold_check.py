#!/usr/bin/env python3
"""rostest client of timeline_hold.test: a held world timeline starts on ~start_timeline."""

import math
import time
import unittest

import rospy
import rostest
import tf2_ros
from spring_common.ros_node import init_node
from spring_common.ros_people import PeopleListener
from spring_common.testing import wait_for
from spring_common.world import load_world
from std_msgs.msg import Empty

T = 20.0  # timeout of every wait (s)
HELD_S = 10.0  # longer than p7's arrival time (6 s): it would have happened without the hold


class TestTimelineHold(unittest.TestCase):
    def test_people_wait_until_the_timeline_starts(self):
        tf = tf2_ros.Buffer()
        listener = tf2_ros.TransformListener(tf)  # noqa: F841 - fills tf
        people = PeopleListener(tf)
        appeared = []
        people.on_person_appeared(appeared.append)
        wait_for(lambda: people.person("p3"), T, "p3 (ahead) perceived while the timeline waits")
        x0, y0, _ = load_world(rospy.get_param("/world_file")).person("p3").pose
        deadline = time.monotonic() + HELD_S
        while time.monotonic() < deadline:
            p3 = people.person("p3")
            self.assertIsNotNone(p3, "p3 stays perceived")
            self.assertLess(math.hypot(p3.x - x0, p3.y - y0), 0.05, "p3 waits at its start")
            time.sleep(0.2)
        self.assertNotIn("p7", appeared, "p7's arrival (t = 6 s) waits for the timeline")
        start = rospy.Publisher("/fake_ari/start_timeline", Empty, queue_size=1, latch=True)
        start.publish(Empty())
        started = time.monotonic()
        wait_for(lambda: "p7" in appeared, T, "p7 arrives once the timeline runs")
        self.assertGreater(time.monotonic() - started, 4.0, "p7 arrived at t ~ 6 s, not at once")


if __name__ == "__main__":
    init_node("timeline_hold_check")
    rostest.rosrun("ari_fake_robot", "timeline_hold", TestTimelineHold)
