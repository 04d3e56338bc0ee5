#!/usr/bin/env python3
"""rostest client: a trajectory lost on its way to a controller (gesture_takeup.test).

This node stands in for the trajectory controllers: it publishes ``/joint_states`` and plays each
``/<controller>/command`` by linear interpolation from the state at its arrival. Told to ignore a
controller's next commands (a message lost on a fire-and-forget topic), it shows that the gesture
server sends the motion again once, from where the joints are, and plays it through; and that a
controller that never follows ends the goal GOAL_NOT_REACHED after that one resend.
"""

import threading
import unittest

import actionlib
import numpy as np
import rospy
from gesture_generation.ros_testing import rosrun
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState
from spring_common.ros_node import init_node
from spring_common.ros_robot import load_controllers, load_robot_model
from spring_common.testing import wait_for
from trajectory_msgs.msg import JointTrajectory

from spring_nvb_msgs.msg import GestureAction, GestureGoal, GestureResult

RATE_HZ = 50.0
RESENT = "had not started to move"


class StandInControllers:
    """The robot's trajectory controllers and ``/joint_states``, with commands it can ignore."""

    def __init__(self) -> None:
        model = load_robot_model()
        self.joints = list(model.movable_joints)
        self.lock = threading.Lock()
        self.positions = {j: model.joint(j).clamp(0.1) for j in self.joints}
        self.playing: dict[str, tuple[float, list[str], np.ndarray, np.ndarray]] = {}
        self.ignore: dict[str, int] = {}  # controller -> commands still to ignore (-1: all)
        self.received: dict[str, list[JointTrajectory]] = {}
        self.pub = rospy.Publisher("/joint_states", JointState, queue_size=5)
        self.subs = [
            rospy.Subscriber(f"/{c}/command", JointTrajectory, self._on_command, c, queue_size=5)
            for c in load_controllers()
        ]
        self.timer = rospy.Timer(rospy.Duration(1.0 / RATE_HZ), self._tick)

    def _on_command(self, msg: JointTrajectory, controller: str) -> None:
        now = rospy.get_time()
        with self.lock:
            self.received.setdefault(controller, []).append(msg)
            left = self.ignore.get(controller, 0)
            if left:
                self.ignore[controller] = left - 1 if left > 0 else left
                return
            names = list(msg.joint_names)
            times = np.array([0.0] + [p.time_from_start.to_sec() for p in msg.points])
            rows = [[self.positions[j] for j in names]] + [list(p.positions) for p in msg.points]
            self.playing[controller] = (now, names, times, np.array(rows))

    def _tick(self, _event: object) -> None:
        now = rospy.get_time()
        with self.lock:
            for start, names, times, rows in self.playing.values():
                for k, joint in enumerate(names):
                    self.positions[joint] = float(np.interp(now - start, times, rows[:, k]))
            positions = [self.positions[j] for j in self.joints]
        msg = JointState(name=list(self.joints), position=positions)
        msg.header.stamp = rospy.Time.now()
        self.pub.publish(msg)

    def motions_sent(self, controller: str) -> int:
        """Commands of more than one point (a motion; a hold is one point)."""
        with self.lock:
            return sum(len(m.points) > 1 for m in self.received.get(controller, []))

    def reset(self, ignore: dict[str, int]) -> None:
        with self.lock:
            self.ignore = dict(ignore)
            self.received = {}


class TakeUpTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        init_node("gesture_takeup_rostest")
        cls.robot = StandInControllers()
        cls.warnings: list[str] = []
        cls.log_sub = rospy.Subscriber("/rosout", Log, cls._on_log, queue_size=50)
        cls.client = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
        assert cls.client.wait_for_server(rospy.Duration(60.0)), "no /behaviour/gesture"

    @classmethod
    def _on_log(cls, msg: Log) -> None:
        if msg.name == "/gesture_server" and msg.level >= Log.WARN:
            cls.warnings.append(msg.msg)

    def play(self, name: str, ignore: dict[str, int]) -> GestureResult:
        self.robot.reset(ignore)
        del self.warnings[:]
        self.client.send_goal(GestureGoal(name=name))
        self.assertTrue(self.client.wait_for_result(rospy.Duration(30.0)), f"{name}: no result")
        return self.client.get_result()

    def test_a_lost_trajectory_is_sent_again_and_the_motion_plays(self) -> None:
        result = self.play("bow", {"arm_right_controller": 1})
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)
        for controller in ("arm_right_controller", "arm_left_controller", "head_controller"):
            self.assertEqual(self.robot.motions_sent(controller), 2, controller)
        wait_for(lambda: any(RESENT in w for w in self.warnings), 5.0,
                 f"the resend's warning (seen: {self.warnings})")
        warning = next(w for w in self.warnings if RESENT in w)
        self.assertIn("'bow': the joints of arm_right_controller had not started", warning)
        self.assertIn("(subscribers connected: /arm_right_controller/command: 1)", warning)

    def test_a_controller_that_never_follows_ends_the_goal_after_one_resend(self) -> None:
        result = self.play("bow", {"arm_right_controller": -1})
        self.assertEqual(result.error_code, GestureResult.GOAL_NOT_REACHED, result.message)
        self.assertRegex(result.message, r"joint 'arm_right_\d_joint' ")
        self.assertEqual(self.robot.motions_sent("arm_right_controller"), 2)
        # the server carries on: the next motion plays
        result = self.play("bow", {})
        self.assertEqual(result.error_code, GestureResult.SUCCEEDED, result.message)


if __name__ == "__main__":
    rosrun("gesture_generation", "gesture_takeup", TakeUpTest)
