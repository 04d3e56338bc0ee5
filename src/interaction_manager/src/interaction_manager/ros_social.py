"""The social state node: ROS4HRI people in, SocialState and engagement levels out.

Reads the tracked people with ``spring_common.ros_people.PeopleListener`` and the robot's pose
from TF (``map_frame`` -> ``base_frame``), runs the :class:`SocialStateAnalyzer` at ``rate_hz``,
and publishes ``~social_state`` (SocialState; remapped to /interaction_manager/social_state by
the launch file) and, per person, ``/humans/persons/<id>/engagement_status``
(hri_msgs/EngagementLevel), as ROS4HRI's engagement estimation does. Without a robot pose
nobody is reported (no facts relative to an unknown robot).
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from typing import Any

import rospy
import tf2_ros
from spring_common.ros_people import PeopleListener
from spring_common.ros_tf import lookup_pose2d

from hri_msgs.msg import EngagementLevel
from interaction_manager.social import (
    ENGAGEMENT_NAMES,
    Observation,
    SocialParams,
    SocialStateAnalyzer,
    load_estimator,
)
from spring_nvb_msgs.msg import PersonState, SocialGroup, SocialState


@dataclass(frozen=True)
class SocialNodeConfig:
    """ROS side of the social state node (config/social_state.yaml)."""

    rate_hz: float = 10.0
    map_frame: str = "map"
    base_frame: str = "base_footprint"
    stale_after_s: float = 1.0
    publish_engagement: bool = True
    intent_estimator: str = ""  # "module:Class" of a learned one; "" = the geometric one
    engagement_estimator: str = ""  # the same for engagement

    def __post_init__(self) -> None:
        for name in ("rate_hz", "stale_after_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"social_state.{name}: {v!r} must be a finite number > 0")


class SocialStateNode:
    def __init__(self, config: SocialNodeConfig, params: SocialParams) -> None:
        self.config = config
        self.analyzer = SocialStateAnalyzer(
            params,
            intent=load_estimator(config.intent_estimator, params, "intent_estimator")
            if config.intent_estimator
            else None,
            engagement=load_estimator(config.engagement_estimator, params, "engagement_estimator")
            if config.engagement_estimator
            else None,
        )
        self._tf = tf2_ros.Buffer()
        self._tf_listener = tf2_ros.TransformListener(self._tf)
        self.people = PeopleListener(self._tf, reference_frame=config.map_frame,
                                     stale_after_s=config.stale_after_s)  # fmt: skip
        self.pub = rospy.Publisher("~social_state", SocialState, queue_size=5)
        self._engagement_pubs: dict[str, rospy.Publisher] = {}
        self._lock = threading.Lock()
        self._timer = rospy.Timer(rospy.Duration(1.0 / config.rate_hz), self._on_timer)

    def _robot(self) -> tuple[float, float, float]:
        pose = lookup_pose2d(self._tf, self.config.map_frame, self.config.base_frame)
        if pose is None:
            rospy.logwarn_throttle(
                10.0,
                "social_state: no robot pose %s -> %s yet",
                self.config.map_frame,
                self.config.base_frame,
            )
            return (math.nan, math.nan, math.nan)
        return pose

    def _on_timer(self, _event: Any) -> None:
        try:
            with self._lock:
                self.step()
        except Exception as err:  # noqa: BLE001 - keep running, say why
            if not rospy.is_shutdown():  # publishers close while a last step runs
                rospy.logerr_throttle(5.0, f"social_state: step failed: {err!r}")

    def step(self) -> None:
        now = rospy.get_time()
        persons = self.people.persons()
        observations = [
            Observation(
                p.id,
                p.x,
                p.y,
                p.yaw,
                p.vx,
                p.vy,
                int(p.posture),
                bool(p.speaking),
                p.group_id or "",
            )
            for p in persons.values()
        ]
        state = self.analyzer.update(now, self._robot(), observations, self.people.groups())
        msg = SocialState()
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = self.config.map_frame
        for f in state.people.values():
            msg.persons.append(
                PersonState(
                    id=f.id,
                    x=f.x,
                    y=f.y,
                    distance=f.distance,
                    gaze_angle=f.gaze_angle,
                    bearing=f.bearing,
                    speed=f.speed,
                    posture=f.posture,
                    group_id=f.group,
                    speaking=f.speaking,
                    facing=f.facing,
                    wants_to_interact=f.wants_to_interact,
                    reason=f.reason,
                    engagement=ENGAGEMENT_NAMES.index(f.engagement),
                    engagement_score=f.engagement_score,
                    first_seen=rospy.Time.from_sec(f.first_seen),
                )
            )
        msg.groups = [SocialGroup(id=g, members=m) for g, m in state.groups.items()]
        self.pub.publish(msg)
        if self.config.publish_engagement:
            self._publish_engagement(state)

    def _publish_engagement(self, state: Any) -> None:
        for pid in [p for p in self._engagement_pubs if p not in state.people]:
            self._engagement_pubs.pop(pid).unregister()
        for pid, f in state.people.items():
            pub = self._engagement_pubs.get(pid)
            if pub is None:
                pub = rospy.Publisher(
                    f"/humans/persons/{pid}/engagement_status", EngagementLevel, queue_size=1
                )
                self._engagement_pubs[pid] = pub
            msg = EngagementLevel(level=ENGAGEMENT_NAMES.index(f.engagement))
            msg.header.stamp = rospy.Time.now()
            pub.publish(msg)
