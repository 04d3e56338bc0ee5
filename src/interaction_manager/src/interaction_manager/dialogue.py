"""The dialogue state interface and a scripted conversational stand-in (ROS-free).

The conversational system (in SPRING, a separate component) reports *conversations*: who takes
part and the utterances, each with its speaker, text, intent and entities. :class:`DialogueTracker`
keeps the plans' knowledge base in sync with that (the ``dialogue`` key) and turns each new
utterance into events (``speech`` for every one, ``intent`` when it has an intent).

:class:`ScriptedConversation` is the small stand-in used in the demo and the tests: it recognises
intents with regular expressions (named groups become entities; a ``place`` entity is written
as a place name, ``reception desk`` -> ``reception_desk``), opens a conversation when someone
speaks, adds the robot's own utterances, and closes a conversation ``idle_timeout_s`` after its
last utterance.

Example:
    >>> bot = ScriptedConversation(DEFAULT_INTENTS)
    >>> u = bot.hear(1.0, "p2", "Excuse me, robot! Could you come over here?")
    >>> (u.intent, u.entities)
    ('call_robot', {})
    >>> bot.hear(2.0, "p7", "Where is the reception desk?").entities
    {'place': 'reception_desk'}
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from interaction_manager.executor import Event

ROBOT = "robot"  # speaker id of the robot's own utterances


@dataclass(frozen=True)
class Utterance:
    t: float  # s
    speaker: str  # ROS4HRI person id, or "robot"
    text: str
    intent: str = ""  # "" when none was recognised
    entities: dict[str, str] = field(default_factory=dict)
    confidence: float = 1.0


@dataclass
class Conversation:
    id: str
    active: bool = True
    participants: list[str] = field(default_factory=list)
    utterances: list[Utterance] = field(default_factory=list)


@dataclass(frozen=True)
class IntentRule:
    intent: str
    patterns: tuple[re.Pattern[str], ...]

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], where: str = "intents") -> IntentRule:
        if (
            not isinstance(d, Mapping)
            or not isinstance(d.get("intent"), str)
            or not d.get("patterns")
        ):
            raise ValueError(
                f"{where}: expected {{intent: NAME, patterns: [REGEX, ...]}}, got {d!r}"
            )
        compiled = []
        for i, p in enumerate(d["patterns"]):
            try:
                compiled.append(re.compile(p, re.IGNORECASE))
            except (re.error, TypeError) as err:
                raise ValueError(
                    f"{where}.patterns[{i}]: {p!r} is not a regular expression: {err}"
                ) from None
        return cls(d["intent"], tuple(compiled))


#: The stand-in's default intents (also in config/dialogue_standin.yaml).
DEFAULT_INTENTS: tuple[IntentRule, ...] = tuple(
    IntentRule.from_dict(d)
    for d in (
        {
            "intent": "guide_request",
            "patterns": [
                r"(where is|where's|take me to|show me the way to|guide me to|looking for|"
                r"how do i get to) the (?P<place>[a-z ]+?)\s*[?.!]*$"
            ],
        },
        {"intent": "call_robot", "patterns": [r"\bcome (over )?(here|to us)\b", r"\bjoin us\b"]},
        {
            "intent": "greeting",
            "patterns": [r"^\s*(hello|hi|hey|good (morning|afternoon|evening))\b"],
        },
        {"intent": "goodbye", "patterns": [r"\b(bye|goodbye|see you)\b"]},
        {"intent": "thanks", "patterns": [r"\b(thanks|thank you)\b"]},
    )
)


class ScriptedConversation:
    """Recognises intents by pattern and keeps the conversations (see the module docstring)."""

    def __init__(
        self, rules: Sequence[IntentRule] = DEFAULT_INTENTS, idle_timeout_s: float = 30.0
    ) -> None:
        if not idle_timeout_s > 0:
            raise ValueError(f"dialogue.idle_timeout_s: {idle_timeout_s!r} must be > 0")
        self.rules = tuple(rules)
        self.idle_timeout_s = idle_timeout_s
        self.conversations: dict[str, Conversation] = {}
        self._count = 0

    def recognise(self, text: str) -> tuple[str, dict[str, str]]:
        """(intent, entities) of a text; ("", {}) when no rule matches."""
        for rule in self.rules:
            for pattern in rule.patterns:
                m = pattern.search(text.strip())
                if m:
                    entities = {k: v.strip() for k, v in m.groupdict().items() if v}
                    if "place" in entities:
                        entities["place"] = re.sub(r"\s+", "_", entities["place"].lower())
                    return rule.intent, entities
        return "", {}

    def hear(self, t: float, speaker: str, text: str) -> Utterance:
        """Someone (a person id, or ROBOT) said ``text`` at ``t``: add it to their conversation."""
        intent, entities = self.recognise(text) if speaker != ROBOT else ("", {})
        utterance = Utterance(t, speaker, text, intent, entities)
        conv = self._conversation_of(speaker, t)
        if speaker not in conv.participants:
            conv.participants.append(speaker)
        conv.utterances.append(utterance)
        return utterance

    def tick(self, t: float) -> None:
        """Close conversations idle for idle_timeout_s (they stay listed as inactive)."""
        for conv in self.conversations.values():
            if conv.active and conv.utterances and t - conv.utterances[-1].t >= self.idle_timeout_s:
                conv.active = False

    def _conversation_of(self, speaker: str, t: float) -> Conversation:
        self.tick(t)
        active = [c for c in self.conversations.values() if c.active]
        for conv in active:
            if speaker in conv.participants:
                return conv
        if speaker == ROBOT and active:
            return active[-1]  # the robot answers in the latest conversation
        self._count += 1
        conv = Conversation(f"c{self._count}")
        self.conversations[conv.id] = conv
        return conv


class DialogueTracker:
    """The knowledge-base view of the conversations, and the events of new utterances."""

    def __init__(self) -> None:
        self._seen: dict[str, int] = {}  # conversation id -> utterances already turned into events
        self.facts: dict[str, Any] = {"active": False, "conversations": {}}

    def update(self, conversations: Sequence[Conversation]) -> list[Event]:
        """New conversation state; returns the events of utterances not seen before."""
        events: list[Event] = []
        last: Utterance | None = None
        for conv in conversations:
            new = conv.utterances[self._seen.get(conv.id, 0) :]
            self._seen[conv.id] = len(conv.utterances)
            for u in new:
                if u.speaker == ROBOT:
                    continue
                data = {"speaker": u.speaker, "text": u.text, "conversation": conv.id}
                events.append(Event("speech", data))
                if u.intent:
                    events.append(Event("intent", {**data, "intent": u.intent, **u.entities}))
                last = u
        self.facts = {
            **self.facts,
            "active": any(c.active for c in conversations),
            "conversations": {
                c.id: {"active": c.active, "participants": list(c.participants)}
                for c in conversations
            },
        }
        if last is not None:
            self.facts.update(
                last_speaker=last.speaker, last_text=last.text, last_intent=last.intent,
                entities=dict(last.entities),
            )  # fmt: skip
        return events
