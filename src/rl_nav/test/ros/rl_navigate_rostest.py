#!/usr/bin/env python3
"""rostest client of rl_navigate.test: the RL server keeps the /behaviour/navigate contract.

Goals go through `social_mpc_nav`'s own client (``rosrun social_mpc_nav navigate.py``) as a user
sends them; what the robot did is measured outside the server (TF, nav_vel, the fake ARI's
collision reports) with `social_mpc_nav.ros_testing.Trace`.
"""

import math
import subprocess
import unittest

import rospy
import rostest
from social_mpc_nav.ros_testing import (
    Nav,
    Trace,
    idle_commands,
    outside_limits,
    wait_tracked,
    wrong_answers,
)
from spring_common.robot_model import BaseLimits, RobotModel
from spring_common.ros_node import init_node
from spring_common.testing import wait_for

from spring_nvb_msgs.msg import NavigateGoal, NavigateResult

INTIMATE_M = 0.45


def navigate(*args: str, timeout_s: float) -> subprocess.CompletedProcess:
    """``rosrun social_mpc_nav navigate.py ARGS``, its output printed for the log."""
    out = subprocess.run(["rosrun", "social_mpc_nav", "navigate.py", *args], capture_output=True,
                         text=True, timeout=timeout_s, check=False)
    print(f"navigate.py {' '.join(args)} -> {out.returncode}\n{out.stdout[-600:]}{out.stderr}")
    return out


class RlNavigate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        init_node("rl_navigate_rostest")
        cls.limits = BaseLimits.from_params(rospy.get_param("/mobile_base_controller"))
        cls.radius = RobotModel.from_urdf(rospy.get_param("/robot_description")).base_radius_m
        cls.params = rospy.get_param("/social_mpc")
        cls.trace = Trace()
        cls.nav = Nav(timeout_s=120.0)
        wait_for(cls.trace.pose, 30.0, "robot pose from TF")

    def assert_clear_of_people(self, t0, t1):
        for pid in self.trace.people:
            d = self.trace.min_distance(pid, t0, t1) - self.radius
            print(f"closest approach to {pid}: robot edge {d:.2f} m")
            self.assertGreaterEqual(d, INTIMATE_M - 0.05, f"inside {pid}'s intimate space")
        self.assertEqual(self.trace.collisions_since(t0), [], "the fake ARI reported a collision")

    def test_01_bad_goals_are_answered_as_the_mpc_server_does(self):
        P, G = NavigateGoal.TARGET_PERSON, NavigateGoal.TARGET_GROUP
        cases = [
            (dict(target_type=P, mode=NavigateGoal.MODE_JOIN, target_id="nobody"),
             NavigateResult.INVALID_GOAL, "unknown person 'nobody'"),
            (dict(target_type=G, mode=NavigateGoal.MODE_JOIN, target_id="g42"),
             NavigateResult.INVALID_GOAL, "unknown group 'g42'"),
            (dict(pose=(math.nan, 0.0, 0.0)), NavigateResult.INVALID_GOAL, "non-finite"),
            (dict(pose=(4.97, 1.0, 0.0)), NavigateResult.INVALID_GOAL, "inside an obstacle"),
            (dict(pose=(1.0, 0.0, 0.0), frame="odomx"), NavigateResult.INVALID_GOAL,
             "unknown frame 'odomx'"),
        ]
        self.assertEqual(wrong_answers(self.nav, cases), [])
        self.assertTrue(all(v == 0.0 for _, v, _ in self.trace.cmds_since(0.0)),
                        "a rejected goal moved the robot")
        out = navigate("--person", "nobody", timeout_s=30.0)
        self.assertEqual(out.returncode, 1)
        self.assertIn("result: INVALID_GOAL: unknown person 'nobody'", out.stdout)

    def test_02_join_a_person(self):
        wait_tracked(self.trace, "t1", 20.0)
        t0 = rospy.get_time()
        out = navigate("--person", "t1", "--mode", "join", "--timeout", "90", timeout_s=120.0)
        t1 = rospy.get_time()
        self.assertEqual(out.returncode, 0, out.stdout)
        self.assertIn("result: SUCCEEDED", out.stdout)
        self.assertIn("feedback: distance", out.stdout)
        px, py = self.trace.person_at("t1", t1, 30.0)
        x, y, yaw = self.trace.pose()
        ring = self.params["approach"]["person_distance_m"]
        tol = self.params["modes"]["join_tolerance_m"]
        self.assertAlmostEqual(math.hypot(px - x, py - y), ring, delta=tol + 0.15)
        facing = math.atan2(py - y, px - x)
        self.assertLess(abs(math.remainder(facing - yaw, 2 * math.pi)), 0.4)
        self.assert_clear_of_people(t0, t1)

    def test_03_reach_a_pose(self):
        goal = (-2.0, 1.0, math.pi)
        t0 = rospy.get_time()
        out = navigate("--pose", *map(str, goal), "--timeout", "100", timeout_s=130.0)
        t1 = rospy.get_time()
        self.assertEqual(out.returncode, 0, out.stdout)
        self.assertIn("result: SUCCEEDED", out.stdout)
        x, y, yaw = self.trace.pose()
        self.assertLess(math.hypot(x - goal[0], y - goal[1]),
                        self.params["modes"]["goal_tolerance_m"] + 0.05)
        self.assertLess(abs(math.remainder(yaw - goal[2], 2 * math.pi)),
                        self.params["modes"]["yaw_tolerance_rad"] + 0.05)
        self.assertGreater(self.trace.path_length(t0, t1), 2.0)
        self.assert_clear_of_people(t0, t1)

    def test_04_nav_vel_within_the_base_limits_and_zero_when_idle(self):
        cmds = self.trace.cmds_since(0.0)
        self.assertGreater(len(cmds), 50)
        self.assertEqual(outside_limits(cmds, self.limits), [], "nav_vel outside the base limits")
        idle = idle_commands(self.trace)
        self.assertGreater(len(idle), 5, "nav_vel not published while idle")
        self.assertTrue(all(v == 0.0 and w == 0.0 for _, v, w in idle), "non-zero while idle")


if __name__ == "__main__":
    rostest.rosrun("rl_nav", "rl_navigate", RlNavigate)
