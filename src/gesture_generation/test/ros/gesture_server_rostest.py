#!/usr/bin/env python3
"""rostest client: the gesture server on the fake ARI (gesture_server.test).

Every gesture of the library plays and /joint_states follows its trajectory; bad goals get a
readable result and the server keeps going; preemption, cancel (back to rest), timeout,
pointing at a person, goals not reached, motions added at run time, the /play_motion alias;
the parts a gesture claims on /robot/claims, and its wait for a lower role (a stand-in gaze
manager) to yield the head; malformed goals are INVALID_GOAL.
"""

import math
import unittest

import actionlib
import rospy
import tf2_ros
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PointStamped
from gesture_generation.ros_testing import ClaimsRecorder, Recorder, StandIn, rosrun
from rosgraph_msgs.msg import Log
from spring_common.robot_model import RobotModel
from spring_common.ros_node import init_node
from spring_common.testing import wait_for
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from spring_nvb_msgs.msg import (
    GestureAction,
    GestureGoal,
    GestureResult,
    PlayMotionAction,
    PlayMotionGoal,
    PlayMotionResult,
)

TRACKING_TOLERANCE_RAD = 0.1  # joint_states vs the commanded trajectory (50 Hz sampling jitter)
PERSON = "p1"  # gesture_room.yaml: ahead-left, about 38 deg
CLAIM_SKEW_S = 0.5  # how much earlier than its claim a command may reach this test


class GestureServerTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        init_node("gesture_server_rostest")
        cls.rec = Recorder()
        cls.client = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), "no /behaviour/gesture"
        cls.alias = actionlib.SimpleActionClient("/play_motion", PlayMotionAction)
        assert cls.alias.wait_for_server(rospy.Duration(10.0)), "no /play_motion"
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)
        cls.looks = []
        cls.claims = ClaimsRecorder()
        cls.warnings = []
        cls.rosout = rospy.Subscriber("/rosout", Log, cls._on_log)
        cls.look_sub = rospy.Subscriber("/robot_face/look_at", PointStamped, cls.looks.append)
        wait_for(lambda: cls.rec.position("head_1_joint") is not None, 20.0, "joint_states")

    @classmethod
    def _on_log(cls, msg: Log) -> None:
        if msg.level >= Log.WARN and msg.name == "/gesture_server":
            cls.warnings.append((rospy.get_time(), msg.msg))

    def play(self, name: str, timeout_s: float = 60.0, **fields) -> tuple[int, GestureResult]:
        self.client.send_goal(GestureGoal(name=name, **fields))
        self.assertTrue(
            self.client.wait_for_result(rospy.Duration(timeout_s)), f"{name}: no result"
        )
        return self.client.get_state(), self.client.get_result()

    def rest_pose(self) -> dict:
        rest = rospy.get_param("/play_motion/motions/rest")
        return dict(zip(rest["joints"], rest["points"][-1]["positions"], strict=True))

    def at_pose(self, pose: dict, tolerance: float = 0.05) -> bool:
        state = self.rec.latest()
        return all(abs(state.get(j, math.inf) - q) <= tolerance for j, q in pose.items())

    # --- the library ---------------------------------------------------------------------

    def test_every_gesture_plays_and_joint_states_follow(self) -> None:
        # failures are gathered and reported together (rosunit's XML loses subTest messages)
        motions = rospy.get_param("/play_motion/motions")
        failures = []
        for name in ["rest"] + sorted(n for n in motions if n != "rest"):
            since = self.rec.mark()
            state, result = self.play(name)
            if (state, result.error_code) != (GoalStatus.SUCCEEDED, GestureResult.SUCCEEDED):
                failures.append(f"{name}: {result.error_code} {result.message}")
                continue
            goal = dict(
                zip(motions[name]["joints"], motions[name]["points"][-1]["positions"], strict=True)
            )
            if not self.at_pose(goal):
                failures.append(f"{name}: joints not at the last point: {self.rec.latest()}")
            error, where = self.rec.worst_tracking_error(since, self.rec.mark())
            if error >= TRACKING_TOLERANCE_RAD:
                failures.append(f"{name}: joint_states {error:.3f} rad off at {where}")
            commanded = {j for c in self.rec.commands_since(since) for j in c.msg.joint_names}
            if commanded != set(motions[name]["joints"]):
                failures.append(f"{name}: commanded {sorted(commanded)}")
        self.assertEqual(failures, [])

    # --- bad goals -----------------------------------------------------------------------

    def test_unknown_name_is_motion_not_found(self) -> None:
        for name in ("no_such_gesture", "", "../wave"):
            state, result = self.play(name)
            self.assertEqual(state, GoalStatus.ABORTED)
            self.assertEqual(result.error_code, GestureResult.MOTION_NOT_FOUND, result.message)
        self.assertIn("unknown motion 'no_such_gesture'", self.play("no_such_gesture")[1].message)

    def test_bad_targets_abort_and_the_server_keeps_going(self) -> None:
        _, result = self.play(
            "point_left", target_type=GestureGoal.TARGET_PERSON, target_id="nobody"
        )
        self.assertEqual(result.error_code, GestureResult.INVALID_GOAL, result.message)
        self.assertIn(
            "unknown person id 'nobody': not tracked; tracked persons: ['p1']", result.message
        )
        nan = PointStamped()
        nan.header.frame_id = "base_footprint"
        nan.point.x = float("nan")
        _, result = self.play("point_right", target_type=GestureGoal.TARGET_POINT, point=nan)
        self.assertEqual(result.error_code, GestureResult.INVALID_GOAL, result.message)
        self.assertIn("not finite", result.message)
        _, result = self.play("point_right", target_type=7)
        self.assertEqual(result.error_code, GestureResult.INVALID_GOAL, result.message)
        self.assertIn("target_type 7 is not one of", result.message)
        _, result = self.play("point_right", target_type=GestureGoal.TARGET_PERSON, target_id="a/b")
        self.assertEqual(result.error_code, GestureResult.INVALID_GOAL, result.message)
        self.assertIn("invalid person id 'a/b'", result.message)
        state, result = self.play("nod")
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)

    def test_invalid_motion_added_at_run_time_names_joint_and_point(self) -> None:
        rospy.set_param(
            "/play_motion/motions/too_fast",
            {
                "joints": ["head_1_joint"],
                "points": [
                    {"time_from_start": 0.0, "positions": [0.0]},
                    {"time_from_start": 0.1, "positions": [1.0]},
                ],
            },
        )
        state, result = self.play("too_fast")
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(result.error_code, GestureResult.TRAJECTORY_ERROR)
        self.assertIn("motion 'too_fast', joint 'head_1_joint', point 2", result.message)

    def test_motion_added_at_run_time_plays(self) -> None:
        rospy.set_param(
            "/play_motion/motions/test_tilt",
            {
                "joints": ["head_2_joint"],
                "points": [
                    {"time_from_start": 0.0, "positions": [0.2]},
                    {"time_from_start": 0.5, "positions": [0.0]},
                ],
                "meta": {"name": "Tilt", "usage": "Test", "description": "added by the test"},
            },
        )
        state, result = self.play("test_tilt")
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)

    def test_nan_or_negative_timeout_is_invalid_goal(self) -> None:
        for timeout in (float("nan"), -1.0):
            since = self.rec.mark()
            state, result = self.play("nod", timeout=timeout)
            self.assertEqual(state, GoalStatus.ABORTED)
            self.assertEqual(result.error_code, GestureResult.INVALID_GOAL, result.message)
            self.assertIn("must be a finite number >= 0 (0 = no timeout)", result.message)
            self.assertEqual(self.rec.commands_since(since), [], "nothing may move")

    # --- part ownership -----------------------------------------------------------------------

    def test_a_head_gesture_claims_the_head_while_it_plays_and_releases_it(self) -> None:
        since = self.rec.mark()
        self.client.send_goal(GestureGoal(name="nod"))
        claimed_s, claim = wait_for(
            lambda: self.claims.first_holding("gesture", "head", since), 10.0, "claim of head"
        )
        self.assertEqual(claim.activity, "gesture 'nod'")
        self.assertEqual(list(claim.parts), ["head"])
        self.assertEqual(self.client.get_state(), GoalStatus.ACTIVE, "claimed during the motion")
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20.0)))
        self.assertEqual(self.client.get_result().error_code, GestureResult.SUCCEEDED)
        wait_for(lambda: list(self.claims.latest("gesture").parts) == [], 5.0, "claim released")
        head = [c for c in self.rec.commands_since(since) if "head_1_joint" in c.msg.joint_names]
        # claim and command come on two topics, in no fixed order here: allow a short skew
        self.assertTrue(head and head[0].received_s >= claimed_s - CLAIM_SKEW_S,
                        "head moved before the claim")
        # an arms-only gesture claims only its arm and leaves the gaze alone
        since = self.rec.mark()
        state, result = self.play("wave")
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)
        held = {p for _, m in self.claims.of("gesture", since) for p in m.parts}
        self.assertEqual(held, {"arm_right"})

    def _stand_in_gaze_manager(self) -> StandIn:
        gaze = StandIn("gaze_manager")
        self.addCleanup(gaze.close)
        # the gesture server and this test's recorder subscribe to /robot/claims
        wait_for(lambda: gaze.connections() >= 2, 10.0, "/robot/claims subscribers")
        since = gaze.claim(["head", "eyes"])
        wait_for(lambda: self.claims.first_holding("gaze_manager", "head", since), 5.0, "stand-in")
        return gaze

    def test_the_gesture_waits_for_the_gaze_manager_to_yield_the_head(self) -> None:
        gaze = self._stand_in_gaze_manager()
        yielded = []

        def on_claim(msg) -> None:  # the stand-in yields 0.4 s after the gesture claims the head
            if msg.role == "gesture" and "head" in msg.parts and not yielded:
                yielded.append(None)
                rospy.Timer(
                    rospy.Duration(0.4),
                    lambda _: yielded.append(gaze.claim([], ["head", "eyes"])),
                    oneshot=True,
                )

        self.claims.callbacks.append(on_claim)
        self.addCleanup(self.claims.callbacks.remove, on_claim)
        since = self.rec.mark()
        state, result = self.play("nod")
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)
        self.assertEqual(len(yielded), 2, "the stand-in yielded")
        head = [c for c in self.rec.commands_since(since) if "head_1_joint" in c.msg.joint_names]
        self.assertGreaterEqual(head[0].received_s, yielded[1], "the head moved before the yield")
        late = [m for t, m in self.warnings if t >= since and "did not yield" in m]
        self.assertEqual(late, [], "the yield came in time")
        gaze.claim(["head", "eyes"])  # takes the head back once the gesture has released it

    def test_a_gaze_manager_that_does_not_yield_is_named_and_the_gesture_plays(self) -> None:
        self._stand_in_gaze_manager()
        since = self.rec.mark()
        state, result = self.play("nod")
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)
        warning = wait_for(
            lambda: [m for t, m in self.warnings if t >= since and "did not yield" in m],
            5.0,
            "a warning naming the role",
        )
        self.assertIn("'nod': gaze_manager did not yield head", warning[0])

    # --- preemption, cancel, timeout, goal not reached -------------------------------------

    def test_second_goal_preempts(self) -> None:
        self.client.send_goal(GestureGoal(name="wave"))
        other = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
        self.assertTrue(other.wait_for_server(rospy.Duration(5.0)))
        wait_for(lambda: self.client.get_state() == GoalStatus.ACTIVE, 5.0, "wave active")
        wait_for(lambda: self.rec.position("arm_right_2_joint") > 0.5, 10.0, "wave under way")
        other.send_goal(GestureGoal(name="nod"))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertIn("preempted by 'nod'", self.client.get_result().message)
        self.assertTrue(other.wait_for_result(rospy.Duration(20.0)))
        self.assertEqual(
            other.get_result().error_code, GestureResult.SUCCEEDED, other.get_result().message
        )

    def test_cancel_returns_the_arms_to_rest(self) -> None:
        self.client.send_goal(GestureGoal(name="handshake_right"))
        wait_for(lambda: self.rec.position("arm_right_1_joint") > 0.3, 10.0, "handshake under way")
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(self.client.get_state(), GoalStatus.PREEMPTED)
        self.assertIn("rest pose", self.client.get_result().message)
        rest = self.rest_pose()
        wait_for(lambda: self.at_pose(rest), 10.0, "arms back at the rest pose")

    def test_timeout_stops_the_motion(self) -> None:
        state, result = self.play("look_around", timeout=1.0)
        self.assertEqual(state, GoalStatus.ABORTED)
        self.assertEqual(result.error_code, GestureResult.GOAL_NOT_REACHED)
        self.assertIn("timed out after 1.00 s", result.message)
        self.assertLess(result.duration, 3.0)
        # the head holds where it was stopped, far from look_around's turning points
        stopped = self.rec.position("head_1_joint")
        wait_for(lambda: len(self.rec.commands_since(self.rec.mark() - 0.5)) == 0, 5.0, "quiet")
        self.assertAlmostEqual(self.rec.position("head_1_joint"), stopped, delta=0.1)
        self.assertGreater(stopped, -0.8)  # stopped before look_around's first turn (-0.9 rad)

    def test_goal_not_reached_when_the_joints_do_not_follow(self) -> None:
        """Another node holds the head while nod plays: the server notices and aborts."""
        hold = rospy.Publisher("/head_controller/command", JointTrajectory, queue_size=1)
        wait_for(lambda: hold.get_num_connections() > 0, 5.0, "head controller subscribed")
        here = [self.rec.position("head_1_joint"), 0.3]  # nod ends at tilt 0: held away from it
        self.client.send_goal(GestureGoal(name="nod"))
        timer = rospy.Timer(
            rospy.Duration(0.05),
            lambda _: hold.publish(
                JointTrajectory(
                    joint_names=["head_1_joint", "head_2_joint"],
                    points=[
                        JointTrajectoryPoint(positions=here, time_from_start=rospy.Duration(0.2))
                    ],
                )
            ),
        )
        try:
            self.assertTrue(self.client.wait_for_result(rospy.Duration(15.0)))
        finally:
            timer.shutdown()
        self.assertEqual(self.client.get_state(), GoalStatus.ABORTED)
        result = self.client.get_result()
        self.assertEqual(result.error_code, GestureResult.GOAL_NOT_REACHED, result.message)
        self.assertIn("joint 'head_2_joint' ended 0.3", result.message)

    # --- pointing --------------------------------------------------------------------------

    def test_pointing_at_a_person_turns_the_head_toward_them(self) -> None:
        tf = wait_for(
            lambda: self.tf.lookup_transform("base_footprint", f"person_{PERSON}", rospy.Time(0)),
            10.0,
            "person frame",
        )
        x, y = tf.transform.translation.x, tf.transform.translation.y
        pan = RobotModel.from_urdf(rospy.get_param("/robot_description")).joint("head_1_joint")
        expected = pan.clamp(math.atan2(y, x))
        self.assertGreater(expected, 0.5)
        del self.looks[:]
        # point_right looks to the right (-0.52 rad) by itself: with a target on the left, the
        # head must turn left instead
        self.client.send_goal(
            GestureGoal(name="point_right", target_type=GestureGoal.TARGET_PERSON, target_id=PERSON)
        )
        wait_for(
            lambda: abs(self.rec.position("head_1_joint") - expected) < 0.06,
            10.0,
            f"head pan near {expected:.2f} rad",
        )
        self.assertTrue(self.client.wait_for_result(rospy.Duration(20.0)))
        self.assertEqual(self.client.get_result().error_code, GestureResult.SUCCEEDED)
        look = wait_for(lambda: self.looks[-1] if self.looks else None, 2.0, "/robot_face/look_at")
        self.assertEqual(look.header.frame_id, "base_footprint")
        self.assertAlmostEqual(look.point.x, x, delta=0.05)
        self.assertAlmostEqual(look.point.y, y, delta=0.05)

    def test_pointing_at_a_point_moves_the_arm_toward_it(self) -> None:
        target = PointStamped()
        target.header.frame_id = "base_footprint"
        target.point.x, target.point.y, target.point.z = 2.0, -1.0, 1.2
        state, result = self.play("point_right", target_type=GestureGoal.TARGET_POINT, point=target)
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)
        # the aimed pose (second command point) turned the head to the right
        cmd = [c for c in self.rec.commands if "head_1_joint" in c.msg.joint_names][-1].msg
        pan = cmd.points[0].positions[cmd.joint_names.index("head_1_joint")]
        self.assertAlmostEqual(pan, math.atan2(-1.0, 2.0), delta=0.1)

    # --- the play_motion alias --------------------------------------------------------------

    def test_play_motion_alias(self) -> None:
        self.alias.send_goal(PlayMotionGoal(motion_name="nod", skip_planning=True, priority=0))
        self.assertTrue(self.alias.wait_for_result(rospy.Duration(20.0)))
        self.assertEqual(
            self.alias.get_result().error_code,
            PlayMotionResult.SUCCEEDED,
            self.alias.get_result().error_string,
        )
        self.alias.send_goal(PlayMotionGoal(motion_name="unknown_motion"))
        self.assertTrue(self.alias.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(self.alias.get_result().error_code, PlayMotionResult.MOTION_NOT_FOUND)
        self.assertIn("unknown motion", self.alias.get_result().error_string)


if __name__ == "__main__":
    rosrun("gesture_generation", "gesture_server", GestureServerTest)
