#!/usr/bin/env python3
"""rostest client: PAL's ARI v2 motions file, as it is, on the fake ARI (gesture_pal_motions.test).

The file loads under /play_motion/motions and its motions play through the /play_motion alias
(the way ARI's own tools call them) with /joint_states following the trajectory; a goal while one
plays is CONTROLLER_BUSY (busy_policy: reject) and leaves the playing one alone.
The file is read from $SPRING_EXTERNAL_DATA/pal_ari/ (default: shared/data beside the checkout);
where it is absent every test is skipped, naming the path.
"""

import os
import unittest
from pathlib import Path

import actionlib
import rospkg
import rospy
import yaml
from actionlib_msgs.msg import GoalStatus
from gesture_generation.ros_testing import LogRecorder, Recorder, rosrun
from spring_common.ros_node import init_node
from spring_common.testing import wait_for

from spring_nvb_msgs.msg import (
    GestureAction,
    GestureGoal,
    GestureResult,
    PlayMotionAction,
    PlayMotionGoal,
    PlayMotionResult,
)

TRACKING_TOLERANCE_RAD = 0.1
# A sample that covers the file's shapes: 12 joints (start_ari, bow), a reversed joint order
# (shake_left lists the right arm first), head joints listed tilt first (head_up_down), a single
# point at time 0 (alive_2), a first point after time 0 (alive_7).
SAMPLE = ("start_ari", "nod", "head_up_down", "alive_2", "alive_7", "shake_left", "bow")
# whose /rosout lines a failure quotes: CI has shown only the failures' messages
WITNESSES = ("/fake_ari", "/gesture_server")


def pal_motions_path() -> Path:
    """$SPRING_EXTERNAL_DATA/pal_ari/ari_v2_motions.yaml; default data: shared/data beside the
    checkout (the workspace root is two folders above the package)."""
    workspace = Path(rospkg.RosPack().get_path("gesture_generation")).resolve().parents[1]
    data = os.environ.get("SPRING_EXTERNAL_DATA") or workspace.parent / "shared" / "data"
    return Path(data) / "pal_ari" / "ari_v2_motions.yaml"


PAL_MOTIONS = pal_motions_path()


class PalMotionsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        init_node("gesture_pal_rostest")
        if not PAL_MOTIONS.is_file():
            return  # each test skips (setUp), naming the path
        doc = yaml.safe_load(PAL_MOTIONS.read_text())
        rospy.delete_param("/play_motion/motions")  # the package's library, loaded by the launch
        rospy.set_param("/play_motion/motions", doc["play_motion"]["motions"])
        cls.rec = Recorder()
        cls.log = LogRecorder(WITNESSES)
        cls.alias = actionlib.SimpleActionClient("/play_motion", PlayMotionAction)
        assert cls.alias.wait_for_server(rospy.Duration(60.0)), "no /play_motion"
        cls.gesture = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
        assert cls.gesture.wait_for_server(rospy.Duration(10.0)), "no /behaviour/gesture"
        wait_for(lambda: cls.rec.position("head_1_joint") is not None, 20.0, "joint_states")

    def setUp(self) -> None:
        if not PAL_MOTIONS.is_file():
            self.skipTest(f"PAL's ARI v2 motions not found: {PAL_MOTIONS} (SPRING_EXTERNAL_DATA)")

    def test_the_whole_file_is_on_the_parameter_server(self) -> None:
        motions = rospy.get_param("/play_motion/motions")
        self.assertEqual(len(motions), 24)
        self.assertEqual(motions["shake_left"]["joints"][0], "arm_right_1_joint")

    def test_pal_motions_play_through_the_play_motion_alias(self) -> None:
        # failures are gathered and reported together (rosunit's XML loses subTest messages)
        motions = rospy.get_param("/play_motion/motions")
        failures = []
        for name in SAMPLE:
            before = len(failures)
            since = self.rec.mark()
            self.alias.send_goal(PlayMotionGoal(motion_name=name, skip_planning=False))
            if not self.alias.wait_for_result(rospy.Duration(40.0)):
                failures.append(f"{name}: no result")
                continue
            result = self.alias.get_result()
            if (self.alias.get_state(), result.error_code) != (
                GoalStatus.SUCCEEDED,
                PlayMotionResult.SUCCEEDED,
            ):
                failures.append(f"{name}: {result.error_code} {result.error_string}")
            error, where = self.rec.worst_tracking_error(since, self.rec.mark())
            if error >= TRACKING_TOLERANCE_RAD:
                failures.append(f"{name}: joint_states {error:.3f} rad off at {where}")
            goal = dict(
                zip(motions[name]["joints"], motions[name]["points"][-1]["positions"], strict=True)
            )
            try:  # the server saw the goal reached; this node's latest sample may be older
                wait_for(
                    lambda g=goal: all(abs(self.rec.position(j) - q) <= 0.05 for j, q in g.items()),
                    2.0,
                    f"{name} at its goal",
                )
            except AssertionError as err:
                failures.append(str(err))
            if len(failures) > before:  # what was sent, and what the nodes said, meanwhile
                sent = [f"{c.msg.joint_names[0]}.. at {c.received_s - since:.2f} s"
                        for c in self.rec.commands_since(since)]
                failures.append(f"{name}: commands seen: {sent}")
                said = self.log.since(0.0 if name == SAMPLE[0] else since)  # start-up too
                failures += [f"{name}: {text}" for text in said]
        if failures:  # whole, one a line: CI's summary quotes the first lines of a failure
            self.fail("\n".join(failures))

    def test_second_goal_is_controller_busy(self) -> None:
        self.alias.send_goal(PlayMotionGoal(motion_name="look_around"))
        wait_for(lambda: self.alias.get_state() == GoalStatus.ACTIVE, 5.0, "look_around active")
        self.gesture.send_goal(GestureGoal(name="nod"))
        self.assertTrue(self.gesture.wait_for_result(rospy.Duration(5.0)))
        result = self.gesture.get_result()
        self.assertEqual(self.gesture.get_state(), GoalStatus.ABORTED)
        self.assertEqual(result.error_code, GestureResult.CONTROLLER_BUSY)
        self.assertIn("busy playing 'look_around'", result.message)
        self.assertTrue(self.alias.wait_for_result(rospy.Duration(30.0)))
        self.assertEqual(self.alias.get_result().error_code, PlayMotionResult.SUCCEEDED)


if __name__ == "__main__":
    rosrun("gesture_generation", "gesture_pal_motions", PalMotionsTest)
