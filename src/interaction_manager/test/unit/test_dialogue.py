"""The scripted conversational stand-in and the dialogue state tracker."""

from __future__ import annotations

import pytest
from interaction_manager.dialogue import ROBOT, DialogueTracker, IntentRule, ScriptedConversation


@pytest.mark.parametrize(
    "text, intent, entities",
    [
        ("Excuse me, robot! Could you come over here?", "call_robot", {}),
        ("Where is the reception desk?", "guide_request", {"place": "reception_desk"}),
        ("Could you take me to the waiting area, please", "", {}),
        ("Can you show me the way to the entrance?", "guide_request", {"place": "entrance"}),
        ("Hello there", "greeting", {}),
        ("The weather is nice", "", {}),
    ],
)
def test_intents_and_entities(text, intent, entities):
    assert ScriptedConversation().recognise(text) == (intent, entities)


def test_conversations_group_utterances_and_time_out():
    bot = ScriptedConversation(idle_timeout_s=10.0)
    bot.hear(0.0, "p2", "Hello")
    bot.hear(1.0, ROBOT, "Hello! How can I help?")
    bot.hear(2.0, "p2", "Come over here")
    (conv,) = bot.conversations.values()
    assert conv.participants == ["p2", ROBOT] and len(conv.utterances) == 3
    bot.hear(20.0, "p2", "Bye")  # the first conversation timed out
    assert [c.active for c in bot.conversations.values()] == [False, True]


def test_tracker_turns_new_utterances_into_events_once():
    bot, tracker = ScriptedConversation(), DialogueTracker()
    bot.hear(0.0, "p7", "Where is the reception desk?")
    events = tracker.update(list(bot.conversations.values()))
    assert [(e.name, e.data.get("intent")) for e in events] == [
        ("speech", None),
        ("intent", "guide_request"),
    ]
    assert events[1].data["place"] == "reception_desk" and events[1].data["speaker"] == "p7"
    assert tracker.facts["last_intent"] == "guide_request" and tracker.facts["active"]
    assert tracker.update(list(bot.conversations.values())) == []  # nothing new
    bot.hear(1.0, ROBOT, "Please follow me")
    assert tracker.update(list(bot.conversations.values())) == []  # the robot's own words


def test_bad_rule_is_rejected():
    with pytest.raises(
        ValueError, match=r"intents.patterns\[0\]: '\(' is not a regular expression"
    ):
        IntentRule.from_dict({"intent": "x", "patterns": ["("]})
    with pytest.raises(ValueError, match="expected {intent: NAME"):
        IntentRule.from_dict({"patterns": ["x"]})
