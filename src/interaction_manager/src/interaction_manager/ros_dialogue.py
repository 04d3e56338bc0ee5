"""The scripted conversational stand-in node: speech in, DialogueState out.

Hears the people's final speech (``/humans/voices/<id>/speech`` through
``spring_common.ros_people.PeopleListener``: the speaker is the person id) and the robot's own
(``speech_topic``, RobotSpeech), recognises intents with :class:`ScriptedConversation`, and
publishes every conversation on ``~dialogue_state`` (DialogueState; /dialogue/state in the launch
file) on each utterance and every ``period_s``.
"""

from __future__ import annotations

import threading

import rospy
import tf2_ros
from spring_common.ros_people import PeopleListener

from interaction_manager.dialogue import ROBOT, ScriptedConversation
from spring_nvb_msgs.msg import Conversation, DialogueState, RobotSpeech, Utterance


class DialogueStandinNode:
    def __init__(self, bot: ScriptedConversation, speech_topic: str, period_s: float) -> None:
        if not period_s > 0:
            raise ValueError(f"dialogue_standin.period_s: {period_s!r} must be > 0")
        self.bot = bot
        self._lock = threading.Lock()
        self._tf = tf2_ros.Buffer()
        self._tf_listener = tf2_ros.TransformListener(self._tf)
        self.people = PeopleListener(self._tf)
        self.pub = rospy.Publisher("~dialogue_state", DialogueState, queue_size=10, latch=True)
        self.people.on_speech(self._on_person_speech)
        self._robot_sub = rospy.Subscriber(
            speech_topic, RobotSpeech, self._on_robot_speech, queue_size=10
        )
        self._timer = rospy.Timer(rospy.Duration(period_s), lambda _e: self.publish())

    def _on_person_speech(self, person_id: str, text: str) -> None:
        with self._lock:
            u = self.bot.hear(rospy.get_time(), person_id, text)
        rospy.loginfo("dialogue: %s said %r -> intent %r %s", person_id, text, u.intent, u.entities)
        self.publish()

    def _on_robot_speech(self, msg: RobotSpeech) -> None:
        if msg.text:
            with self._lock:
                self.bot.hear(rospy.get_time(), ROBOT, msg.text)
            self.publish()

    def publish(self) -> None:
        with self._lock:
            self.bot.tick(rospy.get_time())
            msg = DialogueState()
            msg.header.stamp = rospy.Time.now()
            for c in self.bot.conversations.values():
                msg.conversations.append(
                    Conversation(
                        id=c.id,
                        active=c.active,
                        participants=list(c.participants),
                        utterances=[
                            Utterance(
                                stamp=rospy.Time.from_sec(u.t),
                                speaker=u.speaker,
                                text=u.text,
                                intent=u.intent,
                                entity_names=list(u.entities),
                                entity_values=list(u.entities.values()),
                                confidence=u.confidence,
                            )
                            for u in c.utterances
                        ],
                    )
                )
        self.pub.publish(msg)
