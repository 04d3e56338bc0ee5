"""One source for the learned outputs' topic names: with estimators.yaml's names changed (the
parameters under /social_perception/learned_estimators), the perception nodes publish where the
learned estimators subscribe. rospy's Publisher, Subscriber, Timer and get_param are stand-ins
here: no master, no network, no checkpoint."""

from __future__ import annotations

import re
from types import SimpleNamespace

import pytest
import rospy
from interaction_manager.tracking import TrackingParams
from social_perception.estimators import TOPICS, check_topics, person_topic
from social_perception.node_config import MOVED, OUTPUTS, NodeConfig
from social_perception.ros_perception import PerceptionNode

from social_perception import ros_estimators

RENAMED = {"hri_ns": "/robot1/humans", "willingness_topic": "net/willingness",
           "engagement_value_topic": "net/engagement_value",
           "engagement_level_topic": "net/engagement_status", "addressee_topic": "net/addressee"}


class _Endpoint:
    """A Publisher or Subscriber that only records its topic (and what is published)."""

    def __init__(self, made: list, name: str, cls: type, *_args, **_kwargs) -> None:
        self.name, self.cls, self.sent = name, cls, []
        made.append(self)

    def publish(self, msg) -> None:
        self.sent.append(msg)

    def unregister(self) -> None:
        pass


@pytest.fixture
def ros(monkeypatch):
    """rospy without a master: the learned estimators' parameters are ``ros.params``."""
    fake = SimpleNamespace(params={}, pubs=[], subs=[])
    monkeypatch.setattr(rospy, "get_param", lambda name, default=None: (
        fake.params if name == ros_estimators.PARAM_NS else default))
    monkeypatch.setattr(rospy, "Publisher", lambda *a, **k: _Endpoint(fake.pubs, *a, **k))
    monkeypatch.setattr(rospy, "Subscriber", lambda *a, **k: _Endpoint(fake.subs, *a, **k))
    monkeypatch.setattr(rospy, "Timer", lambda *a, **k: None)
    monkeypatch.setattr(rospy, "get_time", lambda: 10.0)
    monkeypatch.setattr(PerceptionNode, "_load", lambda self: None)
    return fake


class _Runner:
    """Says one output for p1 whatever the frame."""

    def __init__(self, model: str) -> None:
        self.model = model

    def step(self, *_args):
        return {"p1": {"willingness": SimpleNamespace(action="greet",
                                                      probabilities=(0.1, 0.1, 0.8)),
                       "engagement": SimpleNamespace(value=0.7, level=2),
                       "addressee": SimpleNamespace(addressee="robot",
                                                    probabilities=(0.8, 0.1, 0.1))}[self.model]}


def _published(ros, model: str) -> list[str]:
    """The topics ``model``'s node publishes p1's output on, as it runs."""
    before = len(ros.pubs)
    node = PerceptionNode(NodeConfig(model=model))
    node.runner = _Runner(model)
    node._step(SimpleNamespace(stamp=10.0), {}, {"p1"})
    return [p.name for p in ros.pubs[before:] if p.sent]


def _subscribed(ros) -> list[str]:
    """The topics the three learned estimators read p1's outputs from."""
    for est in (ros_estimators.LearnedIntentEstimator(None),
                ros_estimators.LearnedEngagementEstimator(None),
                ros_estimators.LearnedAddresseeEstimator(TrackingParams())):
        est.topics.ensure("p1")
    return [s.name for s in ros.subs if "/persons/p1/" in s.name]


@pytest.mark.parametrize("params", [{}, RENAMED], ids=["defaults", "renamed"])
def test_the_nodes_publish_where_the_estimators_read(ros, params):
    ros.params = dict(params)
    names = {**TOPICS, **params}
    published = [t for model in OUTPUTS for t in _published(ros, model)]
    assert published == [person_topic(names, "p1", key)
                         for model in OUTPUTS for key in OUTPUTS[model]]
    assert sorted(published) == sorted(_subscribed(ros))
    assert sorted(ros_estimators.read_topics().items()) == sorted(names.items())
    if params:
        assert "/robot1/humans/persons/p1/net/engagement_status" in published
        # the node reads ROS4HRI there too
        assert "/robot1/humans/persons/tracked" in [s.name for s in ros.subs]
    else:
        assert published == ["/humans/persons/p1/willingness",
                             "/humans/persons/p1/engagement_value",
                             "/humans/persons/p1/learned/engagement_status",
                             "/humans/persons/p1/addressee"]


@pytest.mark.parametrize(("key", "value", "message"), [
    ("hri_ns", "humans", "'humans' must be an absolute namespace"),
    ("willingness_topic", "/willingness", "'/willingness' must be a name relative to "
                                          "/humans/persons/<id>/"),
    ("addressee_topic", "", "'' must be a name relative"),
    ("engagement_value_topic", 3, "3 must be a name relative"),
])
def test_bad_topic_names_stop_nodes_and_estimators_naming_the_key(ros, key, value, message):
    message = re.escape(f"learned_estimators.{key}: {message}")
    with pytest.raises(ValueError, match=message):
        check_topics({key: value})
    ros.params = {key: value}
    with pytest.raises(ValueError, match=message):
        PerceptionNode(NodeConfig(model="willingness"))
    with pytest.raises(ValueError, match=message):
        ros_estimators.LearnedIntentEstimator(None)


@pytest.mark.parametrize("key", MOVED)
def test_the_nodes_own_topic_keys_moved_to_estimators_yaml(key):
    with pytest.raises(ValueError, match=f"perception.{key}: set it in config/estimators.yaml"):
        NodeConfig.from_params({key: TOPICS[key]})
