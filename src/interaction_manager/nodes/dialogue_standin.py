#!/usr/bin/env python3
"""The scripted conversational stand-in: speech -> intents -> DialogueState (see README.md)."""

import rospy
from interaction_manager.dialogue import DEFAULT_INTENTS, IntentRule, ScriptedConversation
from interaction_manager.ros_dialogue import DialogueStandinNode
from spring_common.ros_node import init_node

if __name__ == "__main__":
    init_node("dialogue_standin")
    p = rospy.get_param("~")
    rules = [IntentRule.from_dict(d, f"intents[{i}]") for i, d in enumerate(p.get("intents", []))]
    bot = ScriptedConversation(rules or DEFAULT_INTENTS, float(p.get("idle_timeout_s", 30.0)))
    DialogueStandinNode(
        bot,
        p.get("speech_topic", "/interaction_manager/robot_speech"),
        float(p.get("period_s", 1.0)),
    )
    rospy.spin()
