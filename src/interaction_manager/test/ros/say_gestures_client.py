#!/usr/bin/env python3
"""rostest client (say_gestures.test): `say` of a sentence moves the arms while the speech plays
and ends when it ends; `gestures: false` says it with the arms still."""

import unittest

import actionlib
import rospy
from gesture_generation.ros_testing import ARM_JOINTS, Recorder, rosrun
from gesture_generation.ros_testing import CO_SPEECH_SENTENCE as SENTENCE
from interaction_manager.ros_testing import ManagerClient
from spring_common.ros_node import init_node
from spring_common.testing import wait_for

from spring_nvb_msgs.msg import CoSpeechAction, InteractionState


class SayGesturesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        init_node("say_gestures_client")
        cls.rec = Recorder()
        cls.summaries: list[str] = []
        rospy.Subscriber(
            "/interaction_manager/interaction_state",
            InteractionState,
            lambda m: cls.summaries.append(m.summary),
        )
        co_speech = actionlib.SimpleActionClient("/behaviour/co_speech", CoSpeechAction)
        assert co_speech.wait_for_server(rospy.Duration(90.0)), "no /behaviour/co_speech"
        cls.manager = ManagerClient()
        wait_for(lambda: cls.rec.position("arm_right_1_joint") is not None, 20.0, "joint_states")

    def say(self, text: str, gestures: bool):
        """The RobotSpeech message, its receive time, the plan's end time and status."""
        self.manager.start("say_it", text=text, gestures=str(gestures).lower())
        said = wait_for(lambda: self.manager.said(text), 30.0, f"{text!r} on robot_speech")[0]
        heard = rospy.get_time()
        status = self.manager.wait_ended("say_it", 40.0)
        return said, heard, rospy.get_time(), status

    def test_1_say_moves_the_arms_while_the_speech_plays(self) -> None:
        said, heard, ended, status = self.say(SENTENCE, True)
        self.assertEqual(status.state, "succeeded", status.explanation)
        self.assertGreater(said.duration, 2.0)
        # ends together: the speech's end, plus the motion's short tail and the polling
        lag = ended - (heard + said.duration)
        self.assertGreater(lag, -0.3, "ended before the speech did")
        self.assertLess(lag, 3.0, f"ended {lag:.2f} s after the speech")
        moved = self.rec.joint_range(ARM_JOINTS, heard, heard + said.duration)
        self.assertGreater(moved, 0.05, f"the arms moved {moved:.3f} rad while speaking")
        # the co-speech server's Gesture goal is the manager's own: no hold of other clients
        held = [s for s in self.summaries if s.startswith("held")]
        self.assertFalse(held, held[:1])

    def test_2_without_gestures_the_arms_stay(self) -> None:
        said, heard, ended, status = self.say("Thank you, goodbye.", False)
        self.assertEqual(status.state, "succeeded", status.explanation)
        self.assertLess(abs(ended - (heard + said.duration)), 1.5)
        self.assertLess(self.rec.joint_range(ARM_JOINTS, heard, ended), 0.02)


if __name__ == "__main__":
    rosrun("interaction_manager", "say_gestures", SayGesturesTest)
