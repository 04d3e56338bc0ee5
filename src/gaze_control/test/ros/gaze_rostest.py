#!/usr/bin/env python3
"""rostest client of gaze.test: /behaviour/look_at and the gaze manager on the fake ARI.

Checks go through what the robot does, not what the server says: /joint_states and the TF of
the head links (robot_state_publisher) for where the head points, TF ``current_gaze_target``
for the eyes, and every /head_controller/command for the limits of the robot description.
Part ownership: the test stands in for the gesture server (role ``gesture``) with its own claim
on /robot/claims, renewed as PartClaims does, and checks by their caller id that the gaze nodes
send nothing to the head (or eyes) while it holds it.
"""

import math
import subprocess
import threading
import unittest

import actionlib
import numpy as np
import rospy
import rostest
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from gaze_control.geometry import HeadKinematics
from geometry_msgs.msg import PointStamped, Twist
from sensor_msgs.msg import JointState
from spring_common.robot_model import RobotModel
from spring_common.ros_node import init_node
from spring_common.ros_tf import apply_transform
from spring_common.testing import wait_for
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from spring_nvb_msgs.msg import LookAtAction, LookAtGoal, LookAtResult, PartClaim

T = 20.0  # timeout of every wait (s)
DEG = math.pi / 180.0
GAZE_NODES = ("/gaze_manager", "/look_at_server")
# a command the node published just before its yielded claim may arrive after it (two topics,
# two connections): commands received this long after the claim count as sent while held (s)
REORDER_S = 0.1


def caller(msg):
    return msg._connection_header["callerid"]


class Recorder:
    """Keeps the messages of a topic (thread-safe)."""

    def __init__(self, topic, cls, keep_all=False):
        self.msgs, self.keep_all = [], keep_all
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, msg):
        with self._lock:
            if self.keep_all:
                self.msgs.append((rospy.get_time(), msg))
            else:
                self.msgs = [(rospy.get_time(), msg)]

    def all(self):
        with self._lock:
            return list(self.msgs)

    def last(self):
        with self._lock:
            return self.msgs[-1][1] if self.msgs else None


class GazeOnFakeAri(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        init_node("gaze_rostest")
        cls.model = RobotModel.from_urdf(rospy.get_param("/robot_description"))
        cls.kin = HeadKinematics(cls.model)
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)
        cls.commands = Recorder("/head_controller/command", JointTrajectory, keep_all=True)
        cls.joints = Recorder("/joint_states", JointState)
        cls.manager_state = Recorder("/gaze_manager/state", String, keep_all=True)
        cls.claims = Recorder("/robot/claims", PartClaim, keep_all=True)
        cls.eyes = Recorder("/robot_face/look_at", PointStamped, keep_all=True)
        cls.claims_pub = rospy.Publisher("/robot/claims", PartClaim, queue_size=10, latch=True)
        cls.head_pub = rospy.Publisher("/head_controller/command", JointTrajectory, queue_size=1)
        cls.gesture = PartClaim(role="gesture", node=rospy.get_name())
        cls.renew = rospy.Timer(rospy.Duration(0.5), cls.renew_gesture_claim)
        cls.look_at_pub = rospy.Publisher("/look_at", PointStamped, queue_size=1)
        cls.nav_vel = rospy.Publisher("/nav_vel", Twist, queue_size=1)
        cls.client = actionlib.SimpleActionClient("/behaviour/look_at", LookAtAction)
        assert cls.client.wait_for_server(rospy.Duration(T)), "no /behaviour/look_at server"
        wait_for(lambda: cls.head() is not None, T, "head joint states")
        wait_for(lambda: cls.manager_state.last() is not None, T, "the gaze manager's state")

    # helpers -----------------------------------------------------------------------------
    @classmethod
    def renew_gesture_claim(cls, _event=None):
        if cls.gesture.parts:  # renewed like PartClaims does (or it expires after 3 s)
            cls.gesture.header.stamp = rospy.Time.now()
            cls.claims_pub.publish(cls.gesture)

    def gesture_holds(self, parts):
        """Stand in for the gesture server: claim ``parts`` ([] releases); the receive time of
        the claim on /robot/claims."""
        n = len(self.claims.all())
        self.gesture = PartClaim(role="gesture", node=rospy.get_name(), parts=parts,
                                 activity="gesture 'nod' (stand-in)")
        type(self).gesture = self.gesture
        self.gesture.header.stamp = rospy.Time.now()
        self.claims_pub.publish(self.gesture)
        return wait_for(lambda: next((t for t, m in self.claims.all()[n:]
                                      if m.role == "gesture" and list(m.parts) == parts), None),
                        T, f"the stand-in gesture claim {parts} on /robot/claims")

    def claim_of(self, role, since=0.0):
        """(receive time, latest claim) of ``role`` received after ``since``, or None."""
        return next(((t, m) for t, m in reversed(self.claims.all())
                     if m.role == role and t >= since), None)

    def wait_claim(self, role, what, test):
        """Wait until the latest claim of ``role`` passes ``test``; (receive time, claim)."""
        def ok():
            found = self.claim_of(role)
            return found if found is not None and test(found[1]) else None
        return wait_for(ok, T, f"{role}: {what}")

    def renewals(self, role, since):
        return sum(1 for t, m in self.claims.all() if m.role == role and t > since)

    def from_gaze_nodes(self, recorder, since):
        return [(t, caller(m)) for t, m in recorder.all() if t > since and caller(m) in GAZE_NODES]

    @classmethod
    def head(cls):
        msg = cls.joints.last()
        if msg is None or "head_1_joint" not in msg.name:
            return None
        return (msg.position[msg.name.index("head_1_joint")],
                msg.position[msg.name.index("head_2_joint")])

    def lookup(self, target, source):
        return wait_for(lambda: self.tf.lookup_transform(target, source, rospy.Time(0)), T,
                        f"TF {source} -> {target}")

    def point_in_base(self, frame, xyz=(0.0, 0.0, 0.0)):
        return apply_transform(self.lookup("base_footprint", frame), xyz)

    def tracked_ahead(self, pid, min_x):
        """``pid`` is seen now (the fake ARI publishes person_<id> only while its camera tracks
        them; an old frame stays in TF) and farther ahead than ``min_x``."""
        tf = self.lookup("base_footprint", f"person_{pid}")
        fresh = (rospy.Time.now() - tf.header.stamp).to_sec() < 0.3
        return fresh and apply_transform(tf, (0.0, 0.0, 0.0))[0] > min_x

    def gaze_misalignment(self, point_base):
        """Angle between the eyes' x axis (TF of sellion_link) and the direction to a point."""
        eyes = self.point_in_base("sellion_link")
        ahead = self.point_in_base("sellion_link", (1.0, 0.0, 0.0)) - eyes
        d = np.asarray(point_base) - eyes
        return math.acos(np.clip(ahead @ d / np.linalg.norm(d), -1.0, 1.0))

    def send(self, target_type, target_id="", point=None, frame="base_footprint", timeout=5.0,
             track=False, feedback=None):
        goal = LookAtGoal(target_type=target_type, target_id=target_id, timeout=timeout,
                          track=track)
        if point is not None:
            goal.point.header.frame_id = frame
            goal.point.point.x, goal.point.point.y, goal.point.point.z = point
        self.client.send_goal(goal, feedback_cb=feedback)

    def result(self, timeout=T):
        self.assertTrue(self.client.wait_for_result(rospy.Duration(timeout)), "no result in time")
        return self.client.get_result()

    def look_ahead(self):
        eye_z = self.kin.gaze_pose(0.0, 0.0)[2, 3]
        self.send(LookAtGoal.TARGET_POINT, point=(3.0, 0.0, eye_z))
        self.assertEqual(self.result().status, LookAtResult.SUCCEEDED)

    def setUp(self):
        self.look_ahead()

    def tearDown(self):
        if self.gesture.parts:  # a failed hold test must not leave the head held
            self.gesture_holds([])

    # tests -------------------------------------------------------------------------------
    def test_01_point_to_the_left_within_2_degrees(self):
        point = (1.0, 1.2, 1.2)
        self.send(LookAtGoal.TARGET_POINT, point=point, timeout=5.0)
        res = self.result()
        self.assertEqual(res.status, LookAtResult.SUCCEEDED, res.message)
        self.assertLess(max(abs(res.pan_error), abs(res.tilt_error)), 2 * DEG)
        self.assertLess(res.duration, 5.0)
        # the head really points there (TF of the links from /joint_states)
        self.assertLess(self.gaze_misalignment(point), 2 * DEG)

    def test_02_target_behind_ends_at_the_joint_limit(self):
        self.send(LookAtGoal.TARGET_POINT, point=(-2.0, 0.4, 1.3), timeout=5.0)
        res = self.result()
        self.assertEqual(res.status, LookAtResult.OUT_OF_RANGE, res.message)
        self.assertIn("beyond the pan limit 75.0 deg", res.message)
        pan_limit = self.model.joint("head_1_joint").upper
        self.assertAlmostEqual(self.head()[0], pan_limit, delta=1.5 * DEG)
        self.assertGreater(res.pan_error, 60 * DEG)

    def test_03_person_walking_past_is_tracked(self):
        wait_for(lambda: self.point_in_base("person_w1") is not None, T, "walker w1")
        errors = []
        self.send(LookAtGoal.TARGET_PERSON, "w1", timeout=5.0, track=True,
                  feedback=lambda fb: errors.append((rospy.get_time(), fb.pan_error)))
        start = rospy.get_time()
        res = self.result()
        self.assertEqual(res.status, LookAtResult.SUCCEEDED, res.message)
        self.assertAlmostEqual(res.duration, 5.0, delta=0.3)
        settled = [abs(e) for t, e in errors if t > start + 1.0]
        self.assertGreater(len(settled), 40)
        # bounds with room for a loaded machine (a stalled tick); not tracking gives 30+ deg
        self.assertLess(max(settled), 8 * DEG, f"tracking error up to {max(settled) / DEG:.1f} deg")
        self.assertLess(float(np.median(settled)), 2 * DEG)
        # the walker moved across the view while the head followed it
        pans = [abs(m.points[0].positions[0]) for _, m in self.commands.all()[-60:]]
        self.assertGreater(max(pans) - min(pans), 5 * DEG)

    def test_04_group_centre(self):
        wait_for(lambda: self.point_in_base("person_a1") is not None, T, "group member a1")
        self.send(LookAtGoal.TARGET_GROUP, "g1", timeout=5.0)
        res = self.result()
        self.assertEqual(res.status, LookAtResult.SUCCEEDED, res.message)
        centre = (self.point_in_base("person_a1") + self.point_in_base("person_a2")) / 2
        centre[2] = 1.6  # standing face height
        self.assertLess(self.gaze_misalignment(centre), 3 * DEG)

    def test_04b_person_walking_out_of_sight_is_lost(self):
        # w2 walks on the robot's left to behind it: the head follows to its pan limit, the
        # camera loses w2, the goal ends TARGET_LOST (within one loop of its walk)
        wait_for(lambda: self.tracked_ahead("w2", 0.5), 2 * T, "walker w2 ahead, tracked")
        self.send(LookAtGoal.TARGET_PERSON, "w2", timeout=0.0, track=True)
        res = self.result(timeout=2 * T)
        self.assertEqual(res.status, LookAtResult.TARGET_LOST, res.message)
        self.assertIn("lost person 'w2'", res.message)
        self.assertAlmostEqual(self.head()[0], self.model.joint("head_1_joint").upper,
                               delta=2 * DEG)
        # asked again at once: w2 is not tracked, but was seen within person_memory_s (3 s): the
        # goal is accepted and looks where w2 was (no INVALID_GOAL 'not tracked')
        self.send(LookAtGoal.TARGET_PERSON, "w2", timeout=3.0, track=True)
        again = self.result()
        self.assertNotEqual(again.status, LookAtResult.INVALID_GOAL, again.message)
        self.assertIn("person 'w2'", again.message)

    def test_05_bad_goals_are_invalid_and_the_server_lives_on(self):
        cases = [
            (dict(target_type=LookAtGoal.TARGET_PERSON, target_id="nobody"),
             "unknown person id 'nobody'"),
            (dict(target_type=LookAtGoal.TARGET_GROUP, target_id="g42"), "unknown group id 'g42'"),
            (dict(target_type=LookAtGoal.TARGET_POINT, point=(1.0, 0.0, 1.0), frame="nowhere"),
             "target frame 'nowhere'"),
            (dict(target_type=LookAtGoal.TARGET_POINT, point=(math.nan, 0.0, 1.0)), "not finite"),
            (dict(target_type=9), "target_type 9"),
            (dict(target_type=LookAtGoal.TARGET_PERSON, target_id=""), "target_id is empty"),
        ]
        for kwargs, text in cases:
            self.send(**kwargs)
            res = self.result()
            self.assertEqual(res.status, LookAtResult.INVALID_GOAL, res.message)
            self.assertIn(text, res.message)
            self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        self.look_ahead()  # still serving

    def test_06_preemption(self):
        got_feedback = threading.Event()
        self.send(LookAtGoal.TARGET_PERSON, "s1", timeout=0.0, track=True,
                  feedback=lambda fb: got_feedback.set())
        self.assertTrue(got_feedback.wait(T), "no feedback")
        # while the goal runs it owns the head and eyes: the gaze manager yields them
        self.wait_claim("look_at", "claims head and eyes for the goal",
                        lambda c: set(c.parts) == {"head", "eyes"} and "s1" in c.activity)
        self.wait_claim("gaze_manager", "yields head and eyes to the goal",
                        lambda c: set(c.yielded) == {"head", "eyes"} and not c.parts)
        wait_for(lambda: self.manager_state.last().data.startswith("yielded: head held by "
                                                                   "look_at"),
                 T, "manager state yielded, with the reason")
        self.client.cancel_goal()
        res = self.result()
        self.assertEqual(res.status, LookAtResult.PREEMPTED, res.message)
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.wait_claim("look_at", "released", lambda c: not c.parts and not c.yielded)
        self.wait_claim("gaze_manager", "takes head and eyes back",
                        lambda c: set(c.parts) == {"head", "eyes"})
        # a new goal preempts a running one too
        self.send(LookAtGoal.TARGET_PERSON, "s1", timeout=0.0, track=True)
        wait_for(lambda: self.client.get_state() == GoalStatus.ACTIVE, T, "second goal active")
        first = self.client
        second = actionlib.SimpleActionClient("/behaviour/look_at", LookAtAction)
        self.assertTrue(second.wait_for_server(rospy.Duration(T)))
        eye_z = self.kin.gaze_pose(0.0, 0.0)[2, 3]
        goal = LookAtGoal(target_type=LookAtGoal.TARGET_POINT, timeout=5.0)
        goal.point.header.frame_id = "base_footprint"
        goal.point.point.x, goal.point.point.z = 3.0, eye_z
        second.send_goal(goal)
        self.assertTrue(second.wait_for_result(rospy.Duration(T)))
        self.assertEqual(second.get_result().status, LookAtResult.SUCCEEDED)
        self.assertTrue(first.wait_for_result(rospy.Duration(T)))
        self.assertEqual(first.get_result().status, LookAtResult.PREEMPTED)

    def test_07_gaze_manager_moves_the_eyes_first_then_the_head(self):
        wait_for(lambda: self.manager_state.last().data == "idle", T, "manager idle after setUp")
        head0 = self.head()
        eye_z = self.kin.gaze_pose(0.0, 0.0)[2, 3]
        yaw = 13 * DEG  # past the follow threshold (8 deg), within the eye range (17 deg)
        target = np.array([2.5 * math.cos(yaw), 2.5 * math.sin(yaw), eye_z])
        n_states = len(self.manager_state.all())
        self.eyes_on(target)
        # the eyes got there while the head had not moved
        self.assertAlmostEqual(self.head()[0], head0[0], delta=0.5 * DEG)
        wait_for(lambda: self.head()[0] > head0[0] + 5 * DEG, T, "head following the eyes")
        wait_for(lambda: self.manager_state.last().data == "idle"
                 and self.head()[0] > head0[0] + 10 * DEG, T, "head recentred the eyes")
        states = [m.data for _, m in self.manager_state.all()[n_states:]]
        self.assertEqual(states[:3], ["waiting", "following", "idle"], states)
        self.assertLess(self.gaze_misalignment(target), 3 * DEG)

    def test_08_the_robot_turning_under_a_map_point_is_compensated(self):
        errors, pans = [], []
        self.send(LookAtGoal.TARGET_POINT, point=(3.0, 0.5, 1.4), frame="map", timeout=4.0,
                  track=True, feedback=lambda fb: errors.append((rospy.get_time(), fb.pan_error)))
        start = rospy.get_time()
        rate = rospy.Rate(20)
        while rospy.get_time() < start + 3.0:  # turn left, then back right
            turn = Twist()
            turn.angular.z = 0.3 if rospy.get_time() < start + 1.5 else -0.3
            self.nav_vel.publish(turn)
            pans.append(self.head()[0])
            rate.sleep()
        self.nav_vel.publish(Twist())
        res = self.result()
        self.assertEqual(res.status, LookAtResult.SUCCEEDED, res.message)
        settled = [abs(e) for t, e in errors if t > start + 0.7]
        trace = " ".join(f"{t - start:.2f}:{e / DEG:.1f}" for t, e in errors)
        # without compensation the error would grow to 26 deg (0.3 rad/s for 1.5 s)
        self.assertLess(max(settled), 10 * DEG,
                        f"error up to {max(settled) / DEG:.1f} deg: {trace}")
        self.assertLess(float(np.median(settled)), 3 * DEG, trace)
        self.assertGreater(max(pans) - min(pans), 15 * DEG)  # the head counter-turned

    def test_09_command_line(self):
        def cli(*args):
            return subprocess.run(["rosrun", "gaze_control", "look_at.py", *args], timeout=60,
                                  capture_output=True, text=True)

        ok = cli("--point", "2.0", "0.5", "1.4", "--timeout", "5")
        self.assertEqual(ok.returncode, 0, ok.stdout + ok.stderr)
        self.assertIn("result: SUCCEEDED: looking at point (2.00, 0.50, 1.40)", ok.stdout)
        self.assertIn("feedback: pan error", ok.stdout)
        bad = cli("--person", "nobody")
        self.assertEqual(bad.returncode, 1, bad.stdout + bad.stderr)
        self.assertIn("result: INVALID_GOAL: unknown person id 'nobody'", bad.stdout)
        usage = cli("--point", "1", "2")
        self.assertEqual(usage.returncode, 2)
        self.assertIn("--point: expected 3 arguments", usage.stderr)

    def eyes_on(self, target):
        msg = PointStamped()
        msg.header.frame_id = "base_footprint"
        msg.point.x, msg.point.y, msg.point.z = target

        def on_target():
            self.look_at_pub.publish(msg)
            gaze = self.point_in_base("current_gaze_target")
            eyes = self.point_in_base("sellion_link")
            a, b = gaze - eyes, target - eyes
            cos = a @ b / np.linalg.norm(a) / np.linalg.norm(b)
            return math.acos(np.clip(cos, -1, 1)) < 2 * DEG

        wait_for(on_target, T, "eyes on the /look_at target")

    def test_10_gaze_manager_yields_the_head_to_a_gesture(self):
        self.wait_claim("gaze_manager", "claims head and eyes",
                        lambda c: set(c.parts) == {"head", "eyes"})
        self.gesture_holds(["head"])
        since, claim = self.wait_claim("gaze_manager", "yields the head",
                                       lambda c: "head" in c.yielded and "head" not in c.parts)
        self.assertEqual(list(claim.parts), ["eyes"], claim)  # the eyes are still its own
        wait_for(lambda: self.manager_state.last().data.startswith(
            f"yielded: head held by gesture ({rospy.get_name()}: gesture 'nod'"), T,
            "manager state yielded, naming the gesture")
        # eyes 19 deg left, past eye_range_rad (17 deg), within the fake eyes' 20 deg: with the
        # head its own the manager turns it at once
        eye_z = self.kin.gaze_pose(0.0, 0.0)[2, 3]
        yaw = 19 * DEG
        self.eyes_on(np.array([2.5 * math.cos(yaw), 2.5 * math.sin(yaw), eye_z]))
        looked = rospy.get_time()
        # two renewals of its claim (1 s apart) with the eyes off-centre: still nothing sent
        wait_for(lambda: self.renewals("gaze_manager", looked) >= 2, T, "two claim renewals")
        self.assertEqual(self.from_gaze_nodes(self.commands, since + REORDER_S), [])
        self.assertTrue(self.manager_state.last().data.startswith("yielded"))
        self.assertLess(abs(self.head()[0]), 5 * DEG)
        released = self.gesture_holds([])
        self.wait_claim("gaze_manager", "takes the head back",
                        lambda c: set(c.parts) == {"head", "eyes"} and not c.yielded)
        wait_for(lambda: [n for _, n in self.from_gaze_nodes(self.commands, released)
                          if n == "/gaze_manager"], T, "the gaze manager commanding the head")
        wait_for(lambda: self.head()[0] > 10 * DEG, T, "the head following the eyes")

    def test_11_a_look_at_goal_is_held_by_a_gesture_and_resumes(self):
        point = (1.0, 1.2, 1.2)
        fbs = []
        self.send(LookAtGoal.TARGET_POINT, point=point, timeout=15.0, track=True,
                  feedback=lambda fb: fbs.append((rospy.get_time(), fb)))
        start = rospy.get_time()

        def aligned_after(t0):
            return any(t > t0 and not fb.held and abs(fb.pan_error) < 2 * DEG for t, fb in fbs)

        wait_for(lambda: aligned_after(start), T, "the head on the point")
        self.wait_claim("look_at", "claims head and eyes", lambda c: set(c.parts) == {"head",
                                                                                    "eyes"})
        held_at = self.gesture_holds(["head"])
        since, claim = self.wait_claim("look_at", "yields the head",
                                       lambda c: list(c.yielded) == ["head"])
        self.assertEqual(list(claim.parts), ["eyes"], claim)  # the gaze manager stays off them
        first_held = wait_for(lambda: next((fb for t, fb in fbs if t > held_at and fb.held),
                                           None), T, "feedback held")
        self.assertIn(f"head held by gesture ({rospy.get_name()}: gesture 'nod'",
                      first_held.held_by)
        # the stand-in gesture turns the head away, as a motion would
        wait_for(lambda: self.head_pub.get_num_connections() > 0, T, "head controller")
        away = JointTrajectory(joint_names=["head_1_joint", "head_2_joint"])
        away.points = [JointTrajectoryPoint(positions=[0.0, 0.0], velocities=[0.0, 0.0],
                                            time_from_start=rospy.Duration(0.3))]
        self.head_pub.publish(away)
        wait_for(lambda: abs(self.head()[0]) < 2 * DEG, T, "the head turned away by the gesture")
        moved = rospy.get_time()
        wait_for(lambda: self.renewals("look_at", moved) >= 2, T, "two claim renewals")
        self.assertEqual(self.from_gaze_nodes(self.commands, since + REORDER_S), [])
        self.assertEqual(self.from_gaze_nodes(self.eyes, since + REORDER_S), [])
        self.assertLess(abs(self.head()[0]), 2 * DEG)  # nobody took the head back
        held = [fb for t, fb in fbs if t > moved]
        self.assertTrue(held and all(fb.held for fb in held), [fb.held for fb in held])
        self.assertGreater(held[-1].pan_error, 30 * DEG)  # the error, measured while held
        released = self.gesture_holds([])
        self.wait_claim("look_at", "takes the head back", lambda c: set(c.parts) == {"head",
                                                                                    "eyes"})
        wait_for(lambda: aligned_after(released), T, "the goal back on the point")
        res = self.result()
        self.assertEqual(res.status, LookAtResult.SUCCEEDED, res.message)
        self.assertAlmostEqual(res.duration, 15.0, delta=0.3)
        self.assertLess(self.gaze_misalignment(point), 2 * DEG)

    def test_99_head_commands_never_exceed_the_limits(self):
        commands = self.commands.all()
        self.assertGreater(len(commands), 100)
        pan, tilt = self.model.joint("head_1_joint"), self.model.joint("head_2_joint")
        for _, msg in commands:
            self.assertEqual(list(msg.joint_names), ["head_1_joint", "head_2_joint"])
            for point in msg.points:
                for joint, position, velocity in zip((pan, tilt), point.positions,
                                                     point.velocities, strict=True):
                    self.assertTrue(joint.within(position), f"{joint.name} at {position}")
                    self.assertLessEqual(abs(velocity), joint.max_velocity + 1e-6)
                self.assertGreater(point.time_from_start.to_sec(), 0.0)


if __name__ == "__main__":
    rostest.rosrun("gaze_control", "gaze_on_fake_ari", GazeOnFakeAri)
