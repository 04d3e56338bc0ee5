#!/usr/bin/env python3
"""rostest client: busy_policy reject and the idle-motion rule (gesture_reject.test).

An alive_* motion playing is interrupted at once by a requested gesture (wave), its client told
why; a goal while a requested gesture plays is CONTROLLER_BUSY, an idle one included.
"""

import unittest

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from gesture_generation.ros_testing import ClaimsRecorder, LogRecorder, Recorder, rosrun
from spring_common.ros_node import init_node
from spring_common.testing import ConditionTimeout, wait_for

from spring_nvb_msgs.msg import GestureAction, GestureGoal, GestureResult

INTERRUPTED = (
    "interrupted: 'wave' was requested; idle motions (alive_*) give way to requested gestures"
)


class RejectTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        init_node("gesture_reject_rostest")
        cls.rec = Recorder()
        cls.claims = ClaimsRecorder()
        cls.log = LogRecorder(("/fake_ari", "/gesture_server"))  # quoted by a failure
        cls.idle = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
        cls.asked = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
        for client in (cls.idle, cls.asked):
            assert client.wait_for_server(rospy.Duration(60.0)), "no /behaviour/gesture"
        wait_for(lambda: cls.rec.position("arm_right_1_joint") is not None, 20.0, "joint_states")

    def wait_under_way(self, client: actionlib.SimpleActionClient, since: float, name: str
                       ) -> None:
        """Waits for the goal's first command; a failure says where the goal got to."""
        try:
            wait_for(lambda: self.rec.commands_since(since), 10.0, f"{name} under way")
        except ConditionTimeout as err:
            result = client.get_result()
            said = "\n".join(self.log.since(since))
            self.fail(f"{err}; the goal's state: {client.get_state()} "
                      f"({client.get_goal_status_text()!r}), result: "
                      f"{None if result is None else (result.error_code, result.message)}; "
                      f"the nodes said meanwhile:\n{said}")

    def test_an_idle_motion_gives_way_to_a_requested_gesture(self) -> None:
        since = self.rec.mark()
        self.idle.send_goal(GestureGoal(name="alive_1"))
        self.wait_under_way(self.idle, since, "alive_1")
        self.assertEqual(self.idle.get_state(), GoalStatus.ACTIVE)
        held = {p for _, m in self.claims.of("gesture", since) for p in m.parts}
        self.assertFalse({"head", "eyes"} & held, f"alive_1 claimed {held}")
        self.asked.send_goal(GestureGoal(name="wave"))
        self.assertTrue(self.idle.wait_for_result(rospy.Duration(5.0)))
        self.assertEqual(self.idle.get_state(), GoalStatus.PREEMPTED)
        result = self.idle.get_result()
        self.assertEqual(result.error_code, GestureResult.OTHER_ERROR)
        self.assertEqual(result.message, INTERRUPTED)
        self.assertTrue(self.asked.wait_for_result(rospy.Duration(30.0)))
        result = self.asked.get_result()
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)

    def test_a_goal_while_a_requested_gesture_plays_is_controller_busy(self) -> None:
        since = self.rec.mark()
        self.asked.send_goal(GestureGoal(name="wave"))
        self.wait_under_way(self.asked, since, "wave")
        for name in ("alive_2", "nod"):
            self.idle.send_goal(GestureGoal(name=name))
            self.assertTrue(self.idle.wait_for_result(rospy.Duration(5.0)))
            self.assertEqual(self.idle.get_state(), GoalStatus.ABORTED)
            result = self.idle.get_result()
            self.assertEqual(result.error_code, GestureResult.CONTROLLER_BUSY, result.message)
            self.assertIn("busy playing 'wave'", result.message)
        self.assertTrue(self.asked.wait_for_result(rospy.Duration(30.0)))
        result = self.asked.get_result()
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)


if __name__ == "__main__":
    rosrun("gesture_generation", "gesture_reject", RejectTest)
