"""The learned estimators as the interaction manager loads them (``module:Class``): ROS adapters.

Configured in the social state node's parameters (``config/social_state_learned.yaml``)::

    intent_estimator: social_perception.ros_estimators:LearnedIntentEstimator
    engagement_estimator: social_perception.ros_estimators:LearnedEngagementEstimator

and in the dialogue stand-in's (``addressee_estimator:
social_perception.ros_estimators:LearnedAddresseeEstimator``). Each is built as ``Class(params)``
by the manager (``params``: the analyzer's or the tracking parameters, unused here but for the
addressee's robot names and distance), reads its own settings from the parameter server under
``PARAM_NS`` (``config/estimators.yaml``, loaded by perception.launch; defaults without it),
subscribes per person to the perception nodes' outputs (topic names ``TOPICS`` from the same
parameters, which the nodes publish on: ``read_topics``) and decides with the ROS-free
`estimators` classes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import rospy
from std_msgs.msg import Float32

from hri_msgs.msg import EngagementLevel, IdsList
from social_perception.engagement_level import LEVEL_NAMES
from social_perception.estimators import (
    TOPICS,
    AddresseeOutput,
    EngagementOutput,
    LatestOutputs,
    LearnedAddressee,
    LearnedConfig,
    LearnedEngagement,
    LearnedIntent,
    WillingnessOutput,
    check_topics,
    person_topic,
)
from spring_nvb_msgs.msg import Addressee, Willingness

PARAM_NS = "/social_perception/learned_estimators"


def read_settings() -> tuple[LearnedConfig, dict[str, str]]:
    """(the estimators' config, the topic names) from ``PARAM_NS``."""
    params = dict(rospy.get_param(PARAM_NS, {}) or {})
    topics = check_topics({k: params.pop(k) for k in TOPICS if k in params})
    return LearnedConfig.from_dict(params), topics


def read_topics(checked: bool = False) -> dict[str, str]:
    """The nodes' output topics as the estimators read them (``TOPICS``' keys, from
    ``PARAM_NS`` or the defaults), without checking the estimators' other settings: the
    perception nodes publish on them (``checked``: a bad name is a ValueError naming it, as
    for the estimators) and the interaction manager's monitor reads them with this."""
    params = dict(rospy.get_param(PARAM_NS, {}) or {})
    if checked:
        return check_topics({k: params[k] for k in TOPICS if k in params})
    return {k: str(params.get(k, v)) for k, v in TOPICS.items()}


def stamp_time(header: Any) -> float:
    """The message's time, never later than now (a future stamp would never go stale)."""
    now = rospy.get_time()
    t = header.stamp.to_sec()
    return min(t, now) if t > 0 else now


class PersonTopics:
    """One subscription set per person id, made on demand and closed on ``drop``."""

    def __init__(self, make: Callable[[str], list[rospy.Subscriber]]) -> None:
        self.make = make
        self.subs: dict[str, list[rospy.Subscriber]] = {}

    def ensure(self, pid: str) -> None:
        if pid and pid not in self.subs:
            self.subs[pid] = self.make(pid)

    def drop(self, pid: str) -> None:
        for s in self.subs.pop(pid, []):
            s.unregister()


class LearnedIntentEstimator(LearnedIntent):
    """`LearnedIntent` on ``/humans/persons/<id>/willingness``."""

    def __init__(self, _params: Any) -> None:
        config, topics = read_settings()
        super().__init__(config, LatestOutputs(config.max_people))

        def make(pid: str) -> list[rospy.Subscriber]:
            def cb(msg: Willingness) -> None:
                self.outputs.put(pid, stamp_time(msg.header), WillingnessOutput(
                    msg.action, tuple(msg.probabilities)))
            return [rospy.Subscriber(person_topic(topics, pid, "willingness_topic"),
                                     Willingness, cb, queue_size=1)]
        self.topics = PersonTopics(make)

    def update(self, t: float, facts: Any) -> tuple[bool, str]:
        self.topics.ensure(facts.id)
        return super().update(t, facts)

    def forget(self, pid: str) -> None:
        self.topics.drop(pid)
        super().forget(pid)


class LearnedEngagementEstimator(LearnedEngagement):
    """`LearnedEngagement` on ``engagement_value`` and the learned ``engagement_status``."""

    def __init__(self, _params: Any) -> None:
        config, topics = read_settings()
        super().__init__(config, LatestOutputs(config.max_people))
        self._levels: dict[str, str] = {}
        self._values: dict[str, float] = {}

        def make(pid: str) -> list[rospy.Subscriber]:
            def both() -> None:  # an output once the value and the level have come
                if pid in self._levels and pid in self._values:
                    self.outputs.put(pid, rospy.get_time(), EngagementOutput(
                        self._values[pid], self._levels[pid]))

            def level(msg: EngagementLevel) -> None:
                self._levels[pid] = (LEVEL_NAMES[msg.level] if msg.level < len(LEVEL_NAMES)
                                     else "unknown")
                both()

            def value(msg: Float32) -> None:
                self._values[pid] = float(msg.data)
                both()
            return [rospy.Subscriber(person_topic(topics, pid, "engagement_level_topic"),
                                     EngagementLevel, level, queue_size=1),
                    rospy.Subscriber(person_topic(topics, pid, "engagement_value_topic"),
                                     Float32, value, queue_size=1)]
        self.topics = PersonTopics(make)

    def update(self, t: float, facts: Any) -> tuple[str, float]:
        self.topics.ensure(facts.id)
        return super().update(t, facts)

    def forget(self, pid: str) -> None:
        self.topics.drop(pid)
        self._levels.pop(pid, None)
        self._values.pop(pid, None)
        super().forget(pid)


class LearnedAddresseeEstimator(LearnedAddressee):
    """`LearnedAddressee` on ``/humans/persons/<id>/addressee`` of every tracked person (a
    speaker's output must be there before their utterance comes)."""

    def __init__(self, tracking: Any) -> None:
        from interaction_manager.tracking import estimate_addressee, names_robot

        config, topics = read_settings()
        super().__init__(config, LatestOutputs(config.max_people), tracking,
                         estimate_addressee, names_robot, rospy.get_time)
        base = topics["hri_ns"].rstrip("/")

        def make(pid: str) -> list[rospy.Subscriber]:
            def cb(msg: Addressee) -> None:
                self.outputs.put(pid, stamp_time(msg.header), AddresseeOutput(
                    msg.addressee, tuple(msg.probabilities)))
            return [rospy.Subscriber(person_topic(topics, pid, "addressee_topic"),
                                     Addressee, cb, queue_size=1)]
        self.topics = PersonTopics(make)
        self._tracked = rospy.Subscriber(f"{base}/persons/tracked", IdsList, self._on_tracked,
                                         queue_size=1)

    def _on_tracked(self, msg: IdsList) -> None:
        for pid in [p for p in self.topics.subs if p not in msg.ids]:
            self.topics.drop(pid)
            self.outputs.forget(pid)
        for pid in msg.ids:
            self.topics.ensure(pid)

    def estimate(self, speaker: str, text: str, scene: Any) -> str:
        who = super().estimate(speaker, text, scene)
        rospy.logdebug(f"addressee of {speaker}: {who!r} ({self.last_reason})")
        return who
