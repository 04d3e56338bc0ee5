"""The perception nodes' ROS side: camera and ROS4HRI topics in, per-person outputs out.

Subscribes to the camera image (``image_topic``), ``<hri_ns>/persons/tracked`` and each person's
latched ``body_id``, ``face_id``, ``voice_id``, ``<hri_ns>/bodies/tracked`` and each body's
``roi`` and ``skeleton2d``, ``<hri_ns>/faces/tracked`` and each face's ``roi``, and (addressee)
each voice's ``is_speaking``. Callbacks only store; a timer at ``tick_hz`` takes the settled
frames (`online.FrameAssembler`) and runs the node's network (`inference`) on them, then
publishes per person under ``<hri_ns>/persons/<id>/``:

- willingness: ``willingness_topic`` (spring_nvb_msgs/Willingness, default ``willingness``);
- engagement: ``engagement_value_topic`` (std_msgs/Float32, default ``engagement_value``) and
  ``engagement_level_topic`` (hri_msgs/EngagementLevel, default ``learned/engagement_status``:
  the social state node owns ``engagement_status``);
- addressee: ``addressee_topic`` (spring_nvb_msgs/Addressee, default ``addressee``), for a
  person whose voice speaks.

``hri_ns`` and the ``*_topic`` names are the learned estimators' (``ros_estimators.read_topics``:
``/social_perception/learned_estimators``, ``config/estimators.yaml``, the defaults of
``estimators.TOPICS``), so that the nodes publish where the estimators and the monitor read.

A missing checkpoint is said once at start and every ``retry_checkpoint_s`` while it is tried
again; the node publishes nothing meanwhile. Bad input (NaN ROI, an empty or odd image, an id
no person has) is skipped with a throttled warning.
"""

from __future__ import annotations

import threading
from typing import Any

import numpy as np
import rospy
import torch
from sensor_msgs.msg import Image
from std_msgs.msg import Bool, Float32, Header, String

from hri_msgs.msg import EngagementLevel, IdsList, NormalizedRegionOfInterest2D, Skeleton2D
from social_perception.dataset_config import load_dataset_config
from social_perception.estimators import check_topics, person_topic
from social_perception.inference import (
    AddresseeRunner,
    CheckpointError,
    EngagementRunner,
    WillingnessRunner,
    load_network,
)
from social_perception.node_config import OUTPUTS, NodeConfig
from social_perception.online import FrameAssembler, IdMap, person_views
from social_perception.ros_estimators import read_topics
from spring_nvb_msgs.msg import Addressee, Willingness


def image_array(msg: Image) -> np.ndarray | None:
    """(H, W, 3) uint8 RGB of an rgb8 or bgr8 image; None when malformed or empty."""
    if msg.encoding not in ("rgb8", "bgr8") or msg.height < 2 or msg.width < 2:
        return None
    if msg.step < 3 * msg.width or len(msg.data) < msg.step * msg.height:
        return None
    rows = np.frombuffer(msg.data, np.uint8, count=msg.step * msg.height).reshape(msg.height,
                                                                               msg.step)
    image = rows[:, :3 * msg.width].reshape(msg.height, msg.width, 3)
    return np.ascontiguousarray(image[..., ::-1] if msg.encoding == "bgr8" else image)


def box_of(msg: NormalizedRegionOfInterest2D) -> tuple[float, float, float, float]:
    return (msg.xmin, msg.ymin, msg.xmax, msg.ymax)


class _Topics:
    """Subscribers keyed by id, made when the id appears on a tracked list, closed when it goes."""

    def __init__(self, make: Any) -> None:
        self.make = make
        self.subs: dict[str, list[rospy.Subscriber]] = {}

    def keep(self, ids: list[str]) -> None:
        for i in [i for i in self.subs if i not in ids]:
            for s in self.subs.pop(i):
                s.unregister()
        for i in ids:
            if i and i not in self.subs:
                self.subs[i] = self.make(i)


class PerceptionNode:
    """One of the three nodes (``config.model``); see the module docstring. ``topics``: the
    ROS4HRI namespace and output names (``estimators.TOPICS``' keys; default: ``read_topics``,
    the learned estimators' parameters, checked)."""

    def __init__(self, config: NodeConfig, topics: dict[str, str] | None = None) -> None:
        self.c = config
        self.topics = read_topics(checked=True) if topics is None else check_topics(topics)
        self.hri_ns = self.topics["hri_ns"].rstrip("/")
        torch.set_num_threads(config.torch_threads)
        self.min_body_px = load_dataset_config().sampling.min_body_px
        self.frames = FrameAssembler(config.online)
        self.ids = IdMap()
        self.speaking: dict[str, bool] = {}  # voice id -> speaking
        self.runner: Any = None
        self._next_try = 0.0
        self._gone: set[str] = set()  # people lost since the last tick (forgotten by the timer)
        self._lock = threading.Lock()
        self._pubs: dict[str, list[rospy.Publisher]] = {}
        self._load()
        ns = self.hri_ns
        self._persons = _Topics(self._person_subs)
        self._bodies = _Topics(self._body_subs)
        self._faces = _Topics(self._face_subs)
        self._voices = _Topics(self._voice_subs)
        self._subs = [
            rospy.Subscriber(config.image_topic, Image, self._on_image, queue_size=2,
                             buff_size=2 ** 22),
            rospy.Subscriber(f"{ns}/persons/tracked", IdsList, self._on_persons, queue_size=2),
            rospy.Subscriber(f"{ns}/bodies/tracked", IdsList,
                             lambda m: self._tracked(self._bodies, m), queue_size=2),
        ]
        if config.model == "addressee":
            self._subs += [
                rospy.Subscriber(f"{ns}/faces/tracked", IdsList,
                                 lambda m: self._tracked(self._faces, m), queue_size=2),
                rospy.Subscriber(f"{ns}/voices/tracked", IdsList,
                                 lambda m: self._tracked(self._voices, m), queue_size=2),
            ]
        self._timer = rospy.Timer(rospy.Duration(1.0 / config.tick_hz), self._on_timer)

    # -- the network ---------------------------------------------------------------------------
    def _load(self) -> None:
        try:
            model, card = load_network(self.c.checkpoint_path, self.c.model)
        except CheckpointError as err:
            self.runner = None
            rospy.logerr_throttle(self.c.retry_checkpoint_s,
                                  f"{self.c.model}: {err}; publishing nothing, trying again "
                                  f"every {self.c.retry_checkpoint_s:g} s")
            self._next_try = rospy.get_time() + self.c.retry_checkpoint_s
            return
        online = self.c.online
        self.runner = {"willingness": lambda: WillingnessRunner(model),
                       "engagement": lambda: EngagementRunner(model, online),
                       "addressee": lambda: AddresseeRunner(model, online)}[self.c.model]()
        rospy.loginfo(f"{self.c.model}: loaded {self.c.checkpoint_path} "
                      f"(steps {card.get('steps', '?')}, data {card.get('data', '?')})")

    # -- callbacks: store only -----------------------------------------------------------------
    def _on_image(self, msg: Image) -> None:
        image = image_array(msg)
        if image is None:
            rospy.logwarn_throttle(self.c.warn_every_s, f"{self.c.model}: skipping an image "
                                   f"{msg.width}x{msg.height} {msg.encoding!r} (rgb8 or bgr8)")
            return
        with self._lock:
            self.frames.add_image(msg.header.stamp.to_sec(), image, rospy.get_time())

    def _on_persons(self, msg: IdsList) -> None:
        with self._lock:
            gone = self.ids.keep(msg.ids)
            self._persons.keep(list(msg.ids))
            self._gone.update(gone)

    def _tracked(self, topics: _Topics, msg: IdsList) -> None:
        with self._lock:
            topics.keep(list(msg.ids))
            if topics is self._voices:
                self.speaking = {v: s for v, s in self.speaking.items() if v in topics.subs}

    def _person_subs(self, pid: str) -> list[rospy.Subscriber]:
        base = f"{self.hri_ns}/persons/{pid}"

        def setter(kind: str):
            def cb(msg: String) -> None:
                with self._lock:
                    self.ids.set(pid, kind, msg.data)
            return cb
        return [rospy.Subscriber(f"{base}/{k}_id", String, setter(k), queue_size=1)
                for k in ("body", "face", "voice")]

    def _body_subs(self, bid: str) -> list[rospy.Subscriber]:
        base = f"{self.hri_ns}/bodies/{bid}"

        def roi(msg: NormalizedRegionOfInterest2D) -> None:
            with self._lock:
                self.frames.add_body(bid, msg.header.stamp.to_sec(), box_of(msg))

        def skeleton(msg: Skeleton2D) -> None:
            kp = np.array([(p.x, p.y, p.c) for p in msg.skeleton], np.float32)
            with self._lock:
                self.frames.add_skeleton(bid, msg.header.stamp.to_sec(), kp)
        subs = [rospy.Subscriber(f"{base}/roi", NormalizedRegionOfInterest2D, roi, queue_size=4)]
        if self.c.model == "addressee":
            subs.append(rospy.Subscriber(f"{base}/skeleton2d", Skeleton2D, skeleton,
                                         queue_size=4))
        return subs

    def _face_subs(self, fid: str) -> list[rospy.Subscriber]:
        def roi(msg: NormalizedRegionOfInterest2D) -> None:
            with self._lock:
                self.frames.add_face(fid, msg.header.stamp.to_sec(), box_of(msg))
        return [rospy.Subscriber(f"{self.hri_ns}/faces/{fid}/roi",
                                 NormalizedRegionOfInterest2D, roi, queue_size=4)]

    def _voice_subs(self, vid: str) -> list[rospy.Subscriber]:
        def speaking(msg: Bool) -> None:
            with self._lock:
                self.speaking[vid] = bool(msg.data)
        return [rospy.Subscriber(f"{self.hri_ns}/voices/{vid}/is_speaking", Bool,
                                 speaking, queue_size=1)]

    # -- the timer: inference and publishing ------------------------------------------------------
    def _on_timer(self, _event: Any) -> None:
        try:
            self.tick()
        except Exception as err:  # noqa: BLE001 - keep running, say why
            if not rospy.is_shutdown():
                rospy.logerr_throttle(self.c.warn_every_s, f"{self.c.model}: step failed: {err!r}")

    def tick(self) -> None:
        now = rospy.get_time()
        with self._lock:
            if self.runner is None:
                if now >= self._next_try:
                    self._load()
                return
            frames = self.frames.ready(now)
            work = []
            for frame in frames:
                views, problems = person_views(frame, self.ids, self.min_body_px)
                work.append((frame, views))
                self._warn(problems)
            speaking = {p for p in self.ids.persons()
                        if self.speaking.get(self.ids.id_of(p, "voice"), False)}
            gone, self._gone = self._gone, set()
        for pid in gone:
            self._drop_person(pid)
        for frame, views in work:
            self._step(frame, views, speaking)

    def _warn(self, problems: Any) -> None:
        if problems.unknown_bodies:
            rospy.logwarn_throttle(self.c.warn_every_s, f"{self.c.model}: bodies "
                                   f"{problems.unknown_bodies} belong to no tracked person yet")
        if problems.bad:
            rospy.logwarn_throttle(self.c.warn_every_s,
                                   f"{self.c.model}: skipped bad input: {problems.bad[:3]}")

    def _step(self, frame: Any, views: dict, speaking: set[str]) -> None:
        header = Header(stamp=rospy.Time.from_sec(frame.stamp))
        model = self.c.model
        if model == "willingness":
            for pid, w in self.runner.step(frame, views).items():
                self._pub(pid, "willingness_topic", Willingness).publish(Willingness(
                    header=header, person_id=pid, action=w.action, probabilities=w.probabilities))
        elif model == "engagement":
            for pid, e in self.runner.step(frame.stamp, frame, views).items():
                value_pub, level_pub = self._pubs_of(pid, (
                    ("engagement_value_topic", Float32), ("engagement_level_topic",
                                                          EngagementLevel)))
                value_pub.publish(Float32(data=e.value))
                level_pub.publish(EngagementLevel(header=header, level=e.level))
        else:
            for pid, a in self.runner.step(frame.stamp, frame, views, speaking).items():
                self._pub(pid, "addressee_topic", Addressee).publish(Addressee(
                    header=header, person_id=pid, addressee=a.addressee,
                    probabilities=a.probabilities))

    def _pub(self, pid: str, key: str, cls: type) -> rospy.Publisher:
        return self._pubs_of(pid, ((key, cls),))[0]

    def _pubs_of(self, pid: str, topics: tuple) -> list[rospy.Publisher]:
        """The person's publishers, made on first use: ``topics`` pairs a key of
        ``estimators.TOPICS`` (one of the node's ``OUTPUTS``) with the message class."""
        pubs = self._pubs.get(pid)
        if pubs is None:
            assert all(key in OUTPUTS[self.c.model] for key, _ in topics), topics
            pubs = self._pubs[pid] = [
                rospy.Publisher(person_topic(self.topics, pid, key), cls, queue_size=2)
                for key, cls in topics]
        return pubs

    def _drop_person(self, pid: str) -> None:
        for pub in self._pubs.pop(pid, []):
            pub.unregister()
        forget = getattr(self.runner, "forget", None)
        if forget is not None:
            forget(pid)
