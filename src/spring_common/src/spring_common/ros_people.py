"""PeopleListener: the people of ROS4HRI (REP-155) as a few read-only views and callbacks.

In the style of ros4hri/pyhri, one object hides the topic plumbing. It subscribes to
`/humans/persons/tracked` (hri_msgs/IdsList) and `/humans/interactions/groups` (hri_msgs/Group),
and, for each tracked person id, to `/humans/persons/<id>/{engagement_status, body_id, face_id,
voice_id, anonymous, location_confidence}`, then to the person's `/humans/bodies/<body_id>/posture`
and `/humans/voices/<voice_id>/{is_speaking, speech}`. Positions come from the TF frames
`person_<id>` looked up in `reference_frame` (REP-155's `/humans/reference_frame`, default `map`)
at a fixed rate; velocities are estimated from those poses (`ConstantVelocityEstimator`).

Freshness: a person is returned only while its id is in the tracked list, its last TF lookup
succeeded and the transform's stamp is at most `stale_after_s` old. A failed lookup (no frame,
non-finite values) marks the person stale until a lookup succeeds again: no pose is invented.
A group is returned while a message for it arrived within `stale_after_s` (the publisher repeats
every group each cycle) and it has members.

API (other packages rely on these names):
    listener = PeopleListener(tf_buffer, reference_frame="map", stale_after_s=1.0)
    listener.persons()          -> dict[str, TrackedPerson]   (fresh people only, copies)
    listener.person("p1")       -> TrackedPerson | None        (None: unknown or stale)
    listener.tracked_ids()      -> list[str]                   (the ids of the last tracked list)
    listener.groups()           -> dict[str, list[str]]        (group id -> member person ids)
    listener.group_center("g1") -> tuple[float, float] | None  (mean of the fresh members' x, y)
    listener.on_person_appeared(cb)  cb(person_id: str), when an id enters the tracked list
    listener.on_person_lost(cb)      cb(person_id: str), when an id leaves it
    listener.on_speech(cb)           cb(person_id: str, text: str), on a LiveSpeech with `final`
    listener.close()            unregisters every subscriber and the timer

Example:
    tf_buffer = tf2_ros.Buffer(); tf2_ros.TransformListener(tf_buffer)
    people = PeopleListener(tf_buffer)
    people.on_person_appeared(lambda pid: rospy.loginfo("hello %s", pid))
    for pid, p in people.persons().items():
        print(pid, p.x, p.y, p.vx, p.vy, p.posture.name, p.engagement.name)

Callbacks run in rospy's subscriber threads, outside the listener's lock; an exception in one is
logged and does not stop the listener.
"""

from __future__ import annotations

import math
import re
import threading
from collections.abc import Callable
from dataclasses import replace

import rospy
import tf2_ros
from std_msgs.msg import Bool, Float32, String

from hri_msgs.msg import BodyPosture, EngagementLevel, Group, IdsList, LiveSpeech
from spring_common.people import ConstantVelocityEstimator, Engagement, Posture, TrackedPerson
from spring_common.ros_tf import TF_ERRORS, yaw_of

_ID_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def _safe_call(cb: Callable, *args) -> None:
    try:
        cb(*args)
    except Exception as e:  # a user callback must not kill the listener
        rospy.logerr("PeopleListener: callback %s failed: %r", getattr(cb, "__name__", cb), e)


class _PersonHandle:
    """Subscribers and state of one tracked person id (guarded by the listener's lock)."""

    def __init__(self, listener: PeopleListener, pid: str) -> None:
        self.pid = pid
        self.listener = listener
        self.person = TrackedPerson(id=pid, x=math.nan, y=math.nan, yaw=math.nan)
        self.estimator = ConstantVelocityEstimator(window_s=listener.velocity_window_s)
        self.tf_ok = False
        self._body_subs: list[rospy.Subscriber] = []
        self._voice_subs: list[rospy.Subscriber] = []
        base = f"{listener.ns}/persons/{pid}"
        sub = rospy.Subscriber
        self._subs = [
            sub(f"{base}/engagement_status", EngagementLevel, self._on_engagement, queue_size=1),
            sub(f"{base}/body_id", String, self._on_body_id, queue_size=1),
            sub(f"{base}/face_id", String, self._on_face_id, queue_size=1),
            sub(f"{base}/voice_id", String, self._on_voice_id, queue_size=1),
            sub(f"{base}/anonymous", Bool, self._on_anonymous, queue_size=1),
            sub(f"{base}/location_confidence", Float32, self._on_confidence, queue_size=1),
        ]

    # per-person topics -------------------------------------------------------------------
    def _on_engagement(self, msg: EngagementLevel) -> None:
        with self.listener._lock:
            try:
                self.person.engagement = Engagement(msg.level)
            except ValueError:
                rospy.logwarn_throttle(5.0, f"PeopleListener: {self.pid}: unknown engagement level "
                                            f"{msg.level}, kept {self.person.engagement.name}")

    def _on_face_id(self, msg: String) -> None:
        with self.listener._lock:
            self.person.face_id = msg.data

    def _on_anonymous(self, msg: Bool) -> None:
        with self.listener._lock:
            self.person.anonymous = bool(msg.data)

    def _on_confidence(self, msg: Float32) -> None:
        with self.listener._lock:
            if math.isfinite(msg.data):
                self.person.location_confidence = float(msg.data)

    def _on_body_id(self, msg: String) -> None:
        with self.listener._lock:
            if msg.data == self.person.body_id:
                return
            self._unregister(self._body_subs)
            self.person.body_id = msg.data
            if _ID_RE.match(msg.data):
                self._body_subs = [rospy.Subscriber(
                    f"{self.listener.ns}/bodies/{msg.data}/posture", BodyPosture,
                    self._on_posture, queue_size=1)]

    def _on_voice_id(self, msg: String) -> None:
        with self.listener._lock:
            if msg.data == self.person.voice_id:
                return
            self._unregister(self._voice_subs)
            self.person.voice_id = msg.data
            self.person.speaking = False
            if _ID_RE.match(msg.data):
                base = f"{self.listener.ns}/voices/{msg.data}"
                self._voice_subs = [
                    rospy.Subscriber(f"{base}/is_speaking", Bool, self._on_speaking, queue_size=1),
                    rospy.Subscriber(f"{base}/speech", LiveSpeech, self._on_speech, queue_size=10),
                ]

    def _on_posture(self, msg: BodyPosture) -> None:
        with self.listener._lock:
            try:
                self.person.posture = Posture(msg.posture)
            except ValueError:
                self.person.posture = Posture.OTHER

    def _on_speaking(self, msg: Bool) -> None:
        with self.listener._lock:
            self.person.speaking = bool(msg.data)

    def _on_speech(self, msg: LiveSpeech) -> None:
        if msg.final:
            with self.listener._lock:
                callbacks = list(self.listener._speech_cbs)
            for cb in callbacks:
                _safe_call(cb, self.pid, msg.final)

    # TF -------------------------------------------------------------------------------------
    def refresh(self, tf_buffer: tf2_ros.Buffer, frame: str) -> None:
        """Looks up person_<id>; on failure marks the person stale (keeps the old pose)."""
        try:
            tf = tf_buffer.lookup_transform(frame, f"person_{self.pid}", rospy.Time(0))
        except TF_ERRORS:
            self.tf_ok = False
            return
        t, q = tf.transform.translation, tf.transform.rotation
        stamp = tf.header.stamp.to_sec()
        yaw = yaw_of(q)
        if not all(math.isfinite(v) for v in (t.x, t.y, yaw, stamp)):
            rospy.logwarn_throttle(5.0, f"PeopleListener: person_{self.pid} has a non-finite "
                                        "transform; the person is treated as stale")
            self.tf_ok = False
            return
        self.tf_ok = True
        if self.estimator.add(stamp, t.x, t.y, yaw) or math.isnan(self.person.x):
            p = self.person
            p.x, p.y, p.yaw, p.last_seen_s = t.x, t.y, yaw, stamp
            p.vx, p.vy, p.omega = self.estimator.velocity()

    @staticmethod
    def _unregister(subs: list[rospy.Subscriber]) -> None:
        for s in subs:
            s.unregister()
        subs.clear()

    def close(self) -> None:
        self._unregister(self._subs)
        self._unregister(self._body_subs)
        self._unregister(self._voice_subs)


class PeopleListener:
    """Tracked persons and groups of ROS4HRI; see the module docstring for the API.

    Args:
        tf_buffer: a tf2_ros.Buffer fed by a TransformListener (owned by the caller).
        reference_frame: frame of the returned poses, default "map".
        stale_after_s: a person (group) older than this is not returned (s), default 1.0.
        velocity_window_s: window of the velocity estimate (s), default 0.5.
        update_rate_hz: rate of the TF lookups feeding the velocity estimate, default 20.
        ns: ROS4HRI namespace, default "/humans".
    """

    def __init__(self, tf_buffer: tf2_ros.Buffer, reference_frame: str = "map",
                 stale_after_s: float = 1.0, velocity_window_s: float = 0.5,
                 update_rate_hz: float = 20.0, ns: str = "/humans") -> None:
        for name, v in (("stale_after_s", stale_after_s), ("velocity_window_s", velocity_window_s),
                        ("update_rate_hz", update_rate_hz)):
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ValueError(f"PeopleListener: {name}={v!r} must be a finite number > 0")
        if not reference_frame:
            raise ValueError("PeopleListener: reference_frame must not be empty")
        self.tf_buffer = tf_buffer
        self.reference_frame = reference_frame
        self.stale_after_s = float(stale_after_s)
        self.velocity_window_s = float(velocity_window_s)
        self.ns = ns.rstrip("/")
        self._lock = threading.RLock()
        self._handles: dict[str, _PersonHandle] = {}
        self._tracked: list[str] = []
        self._groups: dict[str, tuple[list[str], float]] = {}
        self._appeared_cbs: list[Callable[[str], None]] = []
        self._lost_cbs: list[Callable[[str], None]] = []
        self._speech_cbs: list[Callable[[str, str], None]] = []
        self._closed = False
        self._subs = [
            rospy.Subscriber(f"{self.ns}/persons/tracked", IdsList, self._on_tracked, queue_size=1),
            rospy.Subscriber(f"{self.ns}/interactions/groups", Group, self._on_group,
                             queue_size=50),
        ]
        self._timer = rospy.Timer(rospy.Duration(1.0 / update_rate_hz), self._on_timer)

    # callbacks registration ---------------------------------------------------------------
    def on_person_appeared(self, cb: Callable[[str], None]) -> None:
        """Calls cb(person_id) whenever an id enters /humans/persons/tracked."""
        with self._lock:
            self._appeared_cbs.append(cb)

    def on_person_lost(self, cb: Callable[[str], None]) -> None:
        """Calls cb(person_id) whenever an id leaves /humans/persons/tracked."""
        with self._lock:
            self._lost_cbs.append(cb)

    def on_speech(self, cb: Callable[[str, str], None]) -> None:
        """Calls cb(person_id, text) for every final LiveSpeech of a tracked person's voice."""
        with self._lock:
            self._speech_cbs.append(cb)

    # views ------------------------------------------------------------------------------------
    def persons(self) -> dict[str, TrackedPerson]:
        """Fresh tracked persons (copies), id -> TrackedPerson, poses in reference_frame."""
        with self._lock:
            self._refresh()
            now = rospy.get_time()
            membership = {m: gid for gid, members in self._fresh_groups(now).items()
                          for m in members}
            return {pid: replace(h.person, group_id=membership.get(pid))
                    for pid, h in self._handles.items() if self._is_fresh(h, now)}

    def person(self, person_id: str) -> TrackedPerson | None:
        """The fresh person with this id, else None (unknown, lost or stale)."""
        return self.persons().get(person_id)

    def tracked_ids(self) -> list[str]:
        """Ids of the last /humans/persons/tracked message (fresh or not)."""
        with self._lock:
            return list(self._tracked)

    def groups(self) -> dict[str, list[str]]:
        """Fresh groups: group id -> member person ids (as published)."""
        with self._lock:
            return {g: list(m) for g, m in self._fresh_groups(rospy.get_time()).items()}

    def group_center(self, group_id: str) -> tuple[float, float] | None:
        """Mean (x, y) of the group's fresh members; None if the group or all members are gone."""
        members = self.groups().get(group_id)
        if not members:
            return None
        persons = self.persons()
        pts = [persons[m].xy for m in members if m in persons]
        if not pts:
            return None
        return (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))

    def close(self) -> None:
        """Unregisters every subscriber and stops the timer; the views then return nothing."""
        with self._lock:
            self._closed = True
            self._timer.shutdown()
            for s in self._subs:
                s.unregister()
            for h in self._handles.values():
                h.close()
            self._handles.clear()
            self._tracked = []
            self._groups.clear()

    # internals --------------------------------------------------------------------------------
    def _is_fresh(self, h: _PersonHandle, now: float) -> bool:
        return h.tf_ok and now - h.person.last_seen_s <= self.stale_after_s

    def _fresh_groups(self, now: float) -> dict[str, list[str]]:
        return {g: m for g, (m, t) in self._groups.items()
                if m and now - t <= self.stale_after_s}

    def _refresh(self) -> None:
        for h in self._handles.values():
            h.refresh(self.tf_buffer, self.reference_frame)

    def _on_timer(self, _event) -> None:
        with self._lock:
            if not self._closed:
                self._refresh()

    def _on_tracked(self, msg: IdsList) -> None:
        ids = []
        for pid in msg.ids:
            if _ID_RE.match(pid):
                if pid not in ids:
                    ids.append(pid)
            else:
                rospy.logwarn_throttle(5.0, f"PeopleListener: ignored malformed person id {pid!r}"
                                            " (expected [A-Za-z][A-Za-z0-9_]*)")
        with self._lock:
            if self._closed:
                return
            appeared = [p for p in ids if p not in self._handles]
            lost = [p for p in self._handles if p not in ids]
            for pid in lost:
                self._handles.pop(pid).close()
            for pid in appeared:
                self._handles[pid] = _PersonHandle(self, pid)
            self._tracked = ids
            appeared_cbs, lost_cbs = list(self._appeared_cbs), list(self._lost_cbs)
        for pid in lost:
            for cb in lost_cbs:
                _safe_call(cb, pid)
        for pid in appeared:
            for cb in appeared_cbs:
                _safe_call(cb, pid)

    def _on_group(self, msg: Group) -> None:
        if not msg.group_id:
            rospy.logwarn_throttle(5.0, "PeopleListener: ignored a Group with an empty group_id")
            return
        with self._lock:
            if self._closed:
                return
            if msg.members:
                self._groups[msg.group_id] = (list(msg.members), rospy.get_time())
            else:
                self._groups.pop(msg.group_id, None)
