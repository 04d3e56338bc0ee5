#!/usr/bin/env python3
"""rostest client of nav_people.test: walking people, preemption, cancel, timeout, unreachable.

The robot and the people are measured from TF (the fake ARI's ROS4HRI frames, with an all-round
camera here so that no approach goes unmeasured); nav_vel and the fake ARI's collision reports
are recorded.
"""

import math
import unittest

import actionlib
import rospy
import rostest
from geometry_msgs.msg import Pose2D
from social_mpc_nav.ros_testing import Nav, Trace, wait_tracked
from spring_common.robot_model import RobotModel
from spring_common.ros_node import init_node
from spring_common.testing import wait_for

from spring_nvb_msgs.msg import NavigateAction, NavigateGoal, NavigateResult

INTIMATE_M = 0.45


class NavPeople(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        init_node("nav_people_rostest")
        cls.radius = RobotModel.from_urdf(rospy.get_param("/robot_description")).base_radius_m
        cls.params = rospy.get_param("/social_mpc")
        cls.trace = Trace()
        cls.nav = Nav(timeout_s=120.0)
        wait_for(cls.trace.pose, 30.0, "robot pose from TF")

    def stopped_after(self, t0, within_s=2.0):
        """nav_vel is zero within ``within_s`` after t0 and stays so for a second."""
        wait_for(lambda: rospy.get_time() > t0 + within_s + 1.0, within_s + 5.0, "time to pass")
        late = [c for c in self.trace.cmds_since(t0 + within_s)]
        self.assertGreater(len(late), 3, "no nav_vel after the goal ended")
        self.assertTrue(all(v == 0.0 and w == 0.0 for _, v, w in late),
                        f"nav_vel not zero {within_s} s after the goal ended")

    def test_00_a_followed_person_who_leaves_is_lost(self):
        wait_tracked(self.trace, "l1", 30.0)
        res, t0 = self.nav.run(90.0, target_type=NavigateGoal.TARGET_PERSON,
                               mode=NavigateGoal.MODE_FOLLOW, target_id="l1")
        self.assertEqual(res.status, NavigateResult.TARGET_LOST, res.message)
        self.assertIn("lost person 'l1': not seen for", res.message)
        self.assertIsNone(self.trace.person_at("l1", rospy.get_time(), 1.0), "l1 still there")
        self.stopped_after(rospy.get_time(), within_s=1.0)

    def test_01_pass_a_walking_person(self):
        # start when w1 walks west from its east end: they meet head-on on y = 0.5
        def walking_west_in_the_east():
            now = rospy.get_time()
            a, b = self.trace.person_at("w1", now - 0.5, 0.1), self.trace.person_at("w1", now, 0.1)
            return a is not None and b is not None and b[0] > 1.0 and b[0] < a[0] - 0.2
        wait_for(walking_west_in_the_east, 60.0, "w1 walking west in the east half")
        goal = (4.5, 0.5, 0.0)
        res, t0 = self.nav.run(90.0, pose=goal, timeout=80.0)
        t1 = rospy.get_time()
        self.assertEqual(res.status, NavigateResult.SUCCEEDED, res.message)
        x, y, _ = self.trace.pose()
        self.assertLess(math.hypot(x - goal[0], y - goal[1]), 0.25)
        self.assertEqual(self.trace.collisions_since(t0), [], "collision reported by the fake ARI")
        d = self.trace.min_distance("w1", t0, t1) - self.radius
        print(f"closest approach to w1: robot edge {d:.2f} m")
        self.assertTrue(math.isfinite(d), "w1 never measured while passing")
        # they met: w1 was ahead of the robot and then behind it
        xs = [(x, self.trace.person_at("w1", t, 0.08)) for t, x, _, _ in self.trace.robot_since(t0)
              if t <= t1]
        rel = [p[0] - x for x, p in xs if p is not None]
        self.assertTrue(rel and rel[0] > 1.0 and rel[-1] < -1.0, "the robot never passed w1")
        # a walker head-on: no intimate-space intrusion by the robot beyond a hand's width
        self.assertGreater(d, INTIMATE_M - 0.15)

    def test_02_follow_a_walking_person(self):
        res, _ = self.nav.run(60.0, pose=(-1.0, -0.8, 0.0), timeout=50.0)
        self.assertEqual(res.status, NavigateResult.SUCCEEDED, res.message)
        wait_tracked(self.trace, "f1", 10.0)
        res, t0 = self.nav.run(60.0, target_type=NavigateGoal.TARGET_PERSON,
                               mode=NavigateGoal.MODE_FOLLOW, target_id="f1", timeout=20.0)
        t1 = rospy.get_time()
        self.assertEqual(res.status, NavigateResult.SUCCEEDED, res.message)
        self.assertIn("followed 'f1'", res.message)
        self.assertGreater(res.duration, 19.0)
        follow = self.params["modes"]["follow_distance_m"]
        gaps = [math.hypot(p[0] - x, p[1] - y) for t, x, y, _ in self.trace.robot_since(t0 + 8.0)
                if t <= t1 and (p := self.trace.person_at("f1", t, 0.08)) is not None]
        self.assertGreater(len(gaps), 20, "f1 rarely seen while following")
        mean_gap = sum(gaps) / len(gaps)
        print(f"following f1: gap mean {mean_gap:.2f} m, min {min(gaps):.2f}, max {max(gaps):.2f}")
        self.assertLess(abs(mean_gap - follow), 0.8)
        self.assertGreater(min(gaps) - self.radius, INTIMATE_M - 0.05)
        self.assertGreater(self.trace.path_length(t0, t1), 3.0, "the robot did not follow")
        self.assertEqual(self.trace.collisions_since(t0), [])
        self.stopped_after(t1)

    def test_02b_guide_waits_for_a_person_who_falls_behind(self):
        P, GUIDE = NavigateGoal.TARGET_PERSON, NavigateGoal.MODE_GUIDE
        res, _ = self.nav.run(20.0, target_type=P, mode=GUIDE, target_id="s1",
                              pose=(4.0, 2.0, 0.0))
        self.assertEqual(res.status, NavigateResult.INVALID_GOAL, res.message)
        self.assertIn("inside an obstacle", res.message)
        res, _ = self.nav.run(60.0, target_type=P, mode=GUIDE, target_id="s1",
                              pose=(-3.9, -3.3, 0.0), timeout=50.0)
        self.assertEqual(res.status, NavigateResult.SUCCEEDED, res.message)
        # s1 stays where it is: the robot slows down, then waits guide_wait_distance_m away
        res, t0 = self.nav.run(60.0, target_type=P, mode=GUIDE, target_id="s1",
                               pose=(2.0, -3.3, 0.0), timeout=15.0)
        self.assertEqual(res.status, NavigateResult.TIMED_OUT, res.message)
        s1 = self.trace.person_at("s1", rospy.get_time(), 0.5)
        x, y, _ = self.trace.pose()
        gap = math.hypot(x - s1[0], y - s1[1])
        wait = self.params["modes"]["guide_wait_distance_m"]
        print(f"guide: waited {gap:.2f} m from s1")
        self.assertGreater(gap, self.params["modes"]["guide_slow_distance_m"])
        self.assertLess(gap, wait + 0.5)
        last = [v for t, v, _ in self.trace.cmds_since(t0) if t > t0 + 12.0]
        self.assertTrue(last and max(abs(v) for v in last) < 0.05, "not waiting for s1")

    def test_03_preemption_by_a_new_goal_then_cancel(self):
        other = actionlib.SimpleActionClient("/behaviour/navigate", NavigateAction)
        self.assertTrue(other.wait_for_server(rospy.Duration(10.0)))
        self.nav.send(pose=(-4.5, 2.5, 0.0))
        wait_for(lambda: len(self.nav.feedback) > 5, 20.0, "feedback of the first goal")
        second_fb = []
        other.send_goal(NavigateGoal(pose=Pose2D(-4.5, -2.5, 0.0)), feedback_cb=second_fb.append)
        first = self.nav.result(20.0)
        self.assertEqual(first.status, NavigateResult.PREEMPTED, first.message)
        self.assertIn("preempted by a new goal", first.message)
        wait_for(lambda: len(second_fb) > 5, 20.0, "feedback of the second goal")
        t_drive = rospy.get_time()
        wait_for(lambda: any(abs(v) > 0.05 for _, v, _ in self.trace.cmds_since(t_drive)), 20.0,
                 "the robot driving to the second goal")
        other.cancel_goal()
        self.assertTrue(other.wait_for_result(rospy.Duration(20.0)))
        second = other.get_result()
        self.assertEqual(second.status, NavigateResult.PREEMPTED, second.message)
        self.assertIn("cancelled", second.message)
        self.stopped_after(rospy.get_time(), within_s=1.0)

    def test_04_timeout(self):
        res, t0 = self.nav.run(30.0, pose=(4.5, -3.0, 0.0), timeout=2.0)
        self.assertEqual(res.status, NavigateResult.TIMED_OUT, res.message)
        self.assertIn("timeout of 2.0 s reached", res.message)
        self.assertGreater(res.duration, 1.9)
        self.assertLess(res.duration, 6.0)
        self.assertGreater(res.distance, 0.5)
        self.stopped_after(rospy.get_time(), within_s=1.0)

    def test_05_unreachable_goal_and_the_node_lives_on(self):
        res, _ = self.nav.run(30.0, pose=(4.25, 2.75, 0.0))  # inside the walled pen
        self.assertEqual(res.status, NavigateResult.UNREACHABLE, res.message)
        self.assertIn("path", res.message)
        self.assertIn("(4.25, 2.75)", res.message)
        res, _ = self.nav.run(30.0, pose=(0.5, 0.0, 0.0), frame="base_footprint")
        self.assertEqual(res.status, NavigateResult.SUCCEEDED, res.message)


if __name__ == "__main__":
    rostest.rosrun("social_mpc_nav", "nav_people", NavPeople)
