#!/usr/bin/env python3
"""rostest client of perception_greet.test: with the learned estimators, a person walking up and
waving in the waiting room (p7, the world's own arrival; the wave sent here) starts
approach_and_greet through warmup, as the geometric stand-in does today; and why shows it was the
learned willingness."""

import json
import unittest

import rospy
import rostest
from interaction_manager.ros_testing import ManagerClient
from spring_common.ros_node import init_node
from spring_common.testing import ConditionTimeout, wait_for
from std_msgs.msg import Empty, String

T = 120.0  # the stack starts (MiniLM, MPC, three networks) on a 2-core machine
PERSON = "p7"  # waiting_room.yaml: arrives at 6 s of the timeline, walks up, looks at it


class TestLearnedGreet(unittest.TestCase):
    def test_a_person_walking_up_and_waving_starts_approach_and_greet(self):
        manager = ManagerClient(timeout_s=T)
        events = rospy.Publisher("/fake_ari/people_event", String, queue_size=5, latch=True)
        timeline = rospy.Publisher("/fake_ari/start_timeline", Empty, queue_size=1, latch=True)
        wait_for(lambda: not manager.missing("approach_and_greet"), T,
                 "approach_and_greet's behaviour servers up")
        timeline.publish(Empty())  # the world held its timeline (hold_timeline:=true) until now
        wait_for(lambda: manager.person(PERSON), T, f"{PERSON} in the social state")
        events.publish(String(data=json.dumps(
            {"type": "wave", "person": PERSON, "duration_s": 30.0})))
        try:
            p = wait_for(lambda: (q := manager.person(PERSON)) and q.wants_to_interact and q,
                         60.0, f"{PERSON} wanting to interact by the learned willingness")
        except ConditionTimeout as err:
            q = manager.person(PERSON)
            raise AssertionError(f"{err}; {PERSON}'s reason now: "
                                 f"{q.reason if q else 'not in the social state'!r}") from None
        self.assertRegex(p.reason, r"^learned willingness: greet \(p=[01]\.\d\d\)")
        # for p7: the learned willingness may have said greet for someone already there while
        # navigation was starting (a run that failed at once, leaving the plan "failed")
        target = f"target={json.dumps(PERSON)}"
        plan = wait_for(lambda: (s := manager.plan("approach_and_greet")).state != "idle"
                        and target in s.arguments and s,
                        30.0, f"approach_and_greet started by warmup for {PERSON}")
        warmup = manager.plan("warmup")
        self.assertIn(PERSON, warmup.explanation,
                      f"warmup: {warmup.explanation}; approach_and_greet: {plan.explanation}")


if __name__ == "__main__":
    init_node("perception_greet_check")
    rostest.rosrun("social_perception", "perception_greet_check", TestLearnedGreet)
