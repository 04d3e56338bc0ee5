#!/usr/bin/env python3
"""rostest client of the fake ARI (fake_ari.test): base, joints, eyes, maps, bad input.

The robot starts at the origin facing a box whose near face is at x = 2.5 m. The cases run in
order (numbered) because they share the robot: forward drive, backward clamp and timeout,
collision with the box, turn clamp; joints, eyes and errors do not move the base.
"""

import math
import os
import subprocess
import threading
import time
import unittest

import rospkg
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Point, PointStamped, Twist, Vector3
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import JointState
from spring_common.robot_model import BaseLimits, RobotModel
from spring_common.ros_node import init_node
from spring_common.testing import wait_for
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

BOX_FACE_X = 2.5


class Recorder:
    """Keeps every message of a topic (thread-safe)."""

    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.messages = []
        self.sub = rospy.Subscriber(topic, msg_type, self._on, queue_size=200)

    def _on(self, msg):
        with self.lock:
            self.messages.append(msg)

    def since(self, index=0):
        with self.lock:
            return list(self.messages[index:])

    def mark(self):
        with self.lock:
            return len(self.messages)

    def latest(self):
        with self.lock:
            return self.messages[-1] if self.messages else None


class FakeAriTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        init_node("fake_ari_rostest")
        cls.model = RobotModel.from_urdf(rospy.get_param("/robot_description"))
        cls.limits = BaseLimits.from_params(rospy.get_param("/mobile_base_controller"))
        cls.odom = Recorder("/odom", Odometry)
        cls.joints = Recorder("/joint_states", JointState)
        cls.collisions = Recorder("/fake_ari/collision", String)
        cls.errors = Recorder("/fake_ari/errors", String)
        cls.map = Recorder("/map", OccupancyGrid)
        cls.grid = Recorder("/slam/grid_map", OccupancyGrid)
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)
        cls.cmd = rospy.Publisher("nav_vel", Twist, queue_size=1)
        cls.head = rospy.Publisher("/head_controller/command", JointTrajectory, queue_size=1)
        cls.arm = rospy.Publisher("/arm_left_controller/command", JointTrajectory, queue_size=1)
        cls.look = rospy.Publisher("/robot_face/look_at", PointStamped, queue_size=1)
        wait_for(lambda: cls.odom.latest() and cls.joints.latest(), 60.0, "fake ARI running")
        wait_for(lambda: cls.cmd.get_num_connections() and cls.head.get_num_connections()
                 and cls.look.get_num_connections() and cls.arm.get_num_connections(),
                 20.0, "fake ARI subscribed")

    # -- helpers ------------------------------------------------------------------------------
    def drive(self, v, w, seconds):
        """Publishes (v, w) at 20 Hz for ``seconds`` of wall time (pacing, not waiting)."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.cmd.publish(Twist(linear=_vec(v), angular=_vec(0, 0, w)))
            time.sleep(0.05)

    def wait_stopped(self):
        def stopped():
            recent = self.odom.since(max(self.odom.mark() - 5, 0))
            return len(recent) == 5 and all(
                m.twist.twist.linear.x == 0 and m.twist.twist.angular.z == 0 for m in recent)
        wait_for(stopped, 10.0, "base stopped")

    def base_in_map(self):
        t = self.tf.lookup_transform("map", "base_footprint", rospy.Time(0), rospy.Duration(2))
        q = t.transform.rotation
        return (t.transform.translation.x, t.transform.translation.y,
                2 * math.atan2(q.z, q.w))

    def joint(self, name):
        msg = self.joints.latest()
        return msg.position[msg.name.index(name)]

    def trajectory(self, pub, names, points):
        msg = JointTrajectory(joint_names=names)
        for t, positions in points:
            msg.points.append(JointTrajectoryPoint(positions=positions,
                                                   time_from_start=rospy.Duration(t)))
        pub.publish(msg)

    def expect_error(self, text, send):
        mark = self.errors.mark()
        send()
        found = wait_for(lambda: [m.data for m in self.errors.since(mark) if text in m.data],
                         5.0, f"error containing {text!r}")
        return found[0]

    # -- cases --------------------------------------------------------------------------------
    def test_01_joint_states_at_50_hz_with_all_joints(self):
        mark = self.joints.mark()
        msgs = wait_for(lambda: len(self.joints.since(mark)) >= 101 and self.joints.since(mark),
                        20.0, "101 joint states")[:101]
        self.assertEqual(set(msgs[-1].name), set(self.model.movable_joints))
        self.assertEqual(len(msgs[-1].position), len(msgs[-1].name))
        span = (msgs[-1].header.stamp - msgs[0].header.stamp).to_sec()
        rate = 100 / span
        self.assertGreater(rate, 40.0)
        self.assertLess(rate, 60.0)
        for name in ("head_1_joint", "arm_left_2_joint", "wheel_left_joint"):
            joint = self.model.joint(name)
            self.assertTrue(joint.within(msgs[-1].position[msgs[-1].name.index(name)]))

    def test_02_maps(self):
        world_map = wait_for(self.map.latest, 10.0, "/map (latched)")
        self.assertEqual(world_map.header.frame_id, "map")
        self.assertEqual((world_map.info.width, world_map.info.height), (200, 160))
        self.assertAlmostEqual(world_map.info.origin.position.x, -5.0)
        res = world_map.info.resolution

        def cell(x, y):
            col = int((x - world_map.info.origin.position.x) / res)
            row = int((y - world_map.info.origin.position.y) / res)
            return world_map.data[row * world_map.info.width + col]
        self.assertEqual(cell(3.0, 0.0), 100)   # the box
        self.assertEqual(cell(1.0, 0.0), 0)
        local = wait_for(self.grid.latest, 10.0, "/slam/grid_map")
        self.assertEqual(local.header.frame_id, "base_footprint")
        n = local.info.width
        centre = n // 2
        ahead = [local.data[centre * n + c] for c in range(centre, n)]
        self.assertGreaterEqual(max(ahead), 50, "the box is seen ahead")
        self.assertIn(-1, local.data, "behind the box is unknown")
        self.assertLess(local.data[centre * n + centre], 50, "the robot's cell is free")

    def test_03_driving_moves_odom_and_tf_as_integrated(self):
        start_odom = self.odom.latest().pose.pose.position.x
        start_map = self.base_in_map()
        wheel0 = self.joint("wheel_left_joint")
        mark = self.odom.mark()
        self.drive(0.5, 0.0, 1.2)
        self.wait_stopped()
        msgs = self.odom.since(mark)
        integral = sum(m.twist.twist.linear.x * (m.header.stamp - p.header.stamp).to_sec()
                       for p, m in zip(msgs, msgs[1:], strict=False))
        moved = msgs[-1].pose.pose.position.x - start_odom
        self.assertGreater(moved, 0.3)
        self.assertAlmostEqual(moved, integral, delta=0.02)
        self.assertLessEqual(max(m.twist.twist.linear.x for m in msgs), 0.5 + 1e-6)
        end_map = wait_for(lambda: (lambda p: p if abs(p[0] - start_map[0] - moved) < 0.01
                                    else None)(self.base_in_map()), 5.0, "TF caught up")
        self.assertAlmostEqual(end_map[1], start_map[1], delta=1e-3)
        wheel = (self.joint("wheel_left_joint") - wheel0) * self.model.wheel_radius_m
        self.assertAlmostEqual(wheel, moved, delta=0.01)

    def test_04_over_limit_command_is_clamped_and_timeout_stops(self):
        mark = self.odom.mark()
        start = self.base_in_map()[0]
        self.drive(-3.0, 0.0, 0.6)      # backward: min_velocity -0.2 m/s
        sent = rospy.Time.now()
        self.wait_stopped()
        msgs = self.odom.since(mark)
        speeds = [m.twist.twist.linear.x for m in msgs]
        self.assertAlmostEqual(min(speeds), self.limits.min_linear_mps, delta=1e-6)
        # the base stopped by itself after the last command: within the timeout plus braking
        moving_after = [m for m in msgs if m.header.stamp > sent and m.twist.twist.linear.x != 0]
        if moving_after:
            coast = (moving_after[-1].header.stamp - sent).to_sec()
            # timeout + braking from 0.2 m/s at 1 m/s^2, with slack for message delivery
            self.assertLess(coast, self.limits.cmd_timeout_s + 0.2 + 0.5)
        self.assertLess(self.base_in_map()[0], start - 0.05)

    def test_05_collision_is_refused_and_reported(self):
        mark = self.collisions.mark()
        deadline = time.monotonic() + 20.0
        while not self.collisions.since(mark) and time.monotonic() < deadline:
            self.drive(0.6, 0.0, 0.2)
        reports = self.collisions.since(mark)
        self.assertTrue(reports, "driving into the box must be reported on ~collision")
        self.assertIn("wall or furniture", reports[0].data)
        self.drive(0.6, 0.0, 1.0)       # keep pushing: the base does not move on
        x = self.base_in_map()[0]
        self.assertLessEqual(x + self.model.base_radius_m, BOX_FACE_X + 1e-3)
        self.assertGreater(x + self.model.base_radius_m, BOX_FACE_X - 0.06)
        self.wait_stopped()

    def test_06_turn_is_clamped(self):
        mark = self.odom.mark()
        self.drive(0.0, 10.0, 1.5)      # turning in place stays allowed next to the box
        self.wait_stopped()
        rates = [m.twist.twist.angular.z for m in self.odom.since(mark)]
        self.assertAlmostEqual(max(rates), self.limits.max_angular_radps, delta=1e-6)

    def test_07_head_trajectory_beyond_limits_is_clamped_and_executed(self):
        pan = self.model.joint("head_1_joint")
        mark = self.joints.mark()
        self.trajectory(self.head, ["head_1_joint", "head_2_joint"], [(1.0, [2.5, 0.1])])
        wait_for(lambda: abs(self.joint("head_1_joint") - pan.upper) < 1e-3, 10.0,
                 "head pan at its upper limit")
        self.assertAlmostEqual(self.joint("head_2_joint"), 0.1, delta=1e-3)
        msgs = self.joints.since(mark)
        i = msgs[0].name.index("head_1_joint")
        values = [m.position[i] for m in msgs]
        self.assertLessEqual(max(values), pan.upper + 1e-9)
        for a, b in zip(msgs, msgs[1:], strict=False):
            dt = (b.header.stamp - a.header.stamp).to_sec()
            if dt > 0:
                self.assertLessEqual(abs(b.position[i] - a.position[i]) / dt,
                                     pan.max_velocity * 1.05)
        self.trajectory(self.head, ["head_1_joint"], [(0.5, [0.0])])
        wait_for(lambda: abs(self.joint("head_1_joint")) < 1e-3, 10.0, "head back at 0")

    def test_08_malformed_commands_are_refused_and_the_node_keeps_running(self):
        nan = float("nan")
        text = self.expect_error("non-finite Twist", lambda: self.cmd.publish(
            Twist(linear=_vec(nan), angular=_vec())))
        self.assertIn("nav_vel", text)
        self.expect_error("no points", lambda: self.trajectory(self.head, ["head_1_joint"], []))
        text = self.expect_error("unknown joint 'neck_joint'", lambda: self.trajectory(
            self.head, ["neck_joint"], [(1.0, [0.0])]))
        self.assertIn("head_1_joint", text)   # lists the controller's joints
        self.expect_error("time_from_start", lambda: self.trajectory(
            self.arm, ["arm_left_1_joint"], [(1.0, [0.3]), (0.5, [0.2])]))
        self.expect_error("non-finite point", lambda: self.look.publish(
            PointStamped(point=_point(nan, 0.0, 1.0))))
        # still alive: a valid goal is executed afterwards
        self.trajectory(self.arm, ["arm_left_1_joint"], [(0.5, [0.3])])
        wait_for(lambda: abs(self.joint("arm_left_1_joint") - 0.3) < 1e-3, 10.0,
                 "arm goal executed after the bad ones")

    def test_09_eyes_follow_look_at(self):
        eyes = self.tf.lookup_transform("map", "sellion_link", rospy.Time(0), rospy.Duration(5))
        e = eyes.transform.translation
        yaw = self.base_in_map()[2]
        target = (e.x + 2.0 * math.cos(yaw + 0.2), e.y + 2.0 * math.sin(yaw + 0.2), e.z - 0.2)
        msg = PointStamped(point=_point(*target))
        msg.header.frame_id = "map"
        self.look.publish(msg)

        def close():
            g = self.tf.lookup_transform("map", "current_gaze_target", rospy.Time(0)).transform
            t = g.translation
            return math.dist((t.x, t.y, t.z), target) < 0.02
        wait_for(close, 10.0, "current_gaze_target on the look-at point")

    def test_10_malformed_world_file_gives_a_clear_error(self):
        pkg = rospkg.RosPack().get_path("ari_fake_robot")
        bad = os.path.join(pkg, "test", "ros", "bad_world.yaml")
        proc = subprocess.run(
            ["rosrun", "ari_fake_robot", "fake_ari.py", "__name:=fake_ari_bad",
             f"_world_file:={bad}"], capture_output=True, text=True, timeout=60)
        self.assertNotEqual(proc.returncode, 0)
        self.assertIn("bad_world.yaml:9: people[0].posture: 'lying' is not one of standing, "
                      "sitting", proc.stdout + proc.stderr)
        # the running fake ARI is unaffected
        mark = self.joints.mark()
        wait_for(lambda: len(self.joints.since(mark)) > 5, 5.0, "joint states still flowing")


def _vec(x=0.0, y=0.0, z=0.0):
    return Vector3(x, y, z)


def _point(x, y, z):
    return Point(x, y, z)


if __name__ == "__main__":
    rostest.rosrun("ari_fake_robot", "fake_ari", FakeAriTest)
