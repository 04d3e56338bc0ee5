"""PeoplePublisher: the perceived people published per ROS4HRI (REP-155, hri_msgs 0.9.0).

Every `publish(stamp, observations, groups, utterances)` call (one perception cycle) sends:
- `/humans/{persons,bodies,faces,voices}/tracked` (hri_msgs/IdsList) with the ids of the tracks;
- TF `person_<id>` (on the floor), `body_<body_id>` (mid-hips), `face_<face_id>` (head height),
  all with x forward and z up, in `reference_frame` (`/humans/reference_frame`, default `map`),
  for the tracks detected in this cycle (a coasting track keeps its last, ageing transform);
- per person: latched `body_id`, `face_id`, `voice_id` (std_msgs/String), `anonymous`
  (std_msgs/Bool), `location_confidence` (std_msgs/Float32, every cycle);
- per body: latched `/humans/bodies/<id>/posture` (hri_msgs/BodyPosture, on change);
- per voice: latched `/humans/voices/<id>/is_speaking` (std_msgs/Bool, on change) and
  `/humans/voices/<id>/speech` (hri_msgs/LiveSpeech with `final`) for each utterance of a
  tracked person (utterances of untracked people are not heard; a speaker within the
  perception's `hearing_range_m` is tracked). An utterance on a voice topic that nobody listens
  to yet (a track opened in this cycle, as when a speaker is first heard) waits up to
  `speech_wait_s` for a subscriber: sent at once, it was lost before the dialogue connected;
- `/humans/interactions/groups` (hri_msgs/Group): one message per group with at least two
  tracked members, listing only the tracked members.
Publishers of an id are created when it first appears and unregistered when it is lost.
`engagement_status` is not published here (the interaction manager estimates it).

Example (in the fake ARI's timer):
    publisher = PeoplePublisher(cfg.publisher, reference_frame="map")
    publisher.publish(rospy.Time.now(), perception.observe(...), sim.groups(), sim.pop_speech())
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped
from spring_common.people import Posture
from std_msgs.msg import Bool, Float32, Header, String

from ari_fake_robot.people_params import PublisherParams
from ari_fake_robot.people_sim import Utterance
from ari_fake_robot.perception import Observation
from hri_msgs.msg import BodyPosture, Group, IdsList, LiveSpeech


class _Track:
    """Publishers of one person id (and of its body and voice)."""

    def __init__(self, ns: str, o: Observation) -> None:
        self.person_id = o.person_id
        base = f"{ns}/persons/{o.person_id}"
        pub = rospy.Publisher
        self.body_id_pub = pub(f"{base}/body_id", String, queue_size=1, latch=True)
        self.face_id_pub = pub(f"{base}/face_id", String, queue_size=1, latch=True)
        self.voice_id_pub = pub(f"{base}/voice_id", String, queue_size=1, latch=True)
        self.anonymous_pub = pub(f"{base}/anonymous", Bool, queue_size=1, latch=True)
        self.confidence_pub = pub(f"{base}/location_confidence", Float32, queue_size=1,
                                  latch=True)
        self.anonymous_pub.publish(Bool(data=False))  # persons are recognised by the fake ARI
        self.ns = ns
        self.ids: tuple[str, str, str] = ("", "", "")
        self.posture: Posture | None = None
        self.speaking: bool | None = None
        self._body_pubs: list[rospy.Publisher] = []
        self._voice_pubs: list[rospy.Publisher] = []
        self.posture_pub: rospy.Publisher | None = None
        self.speaking_pub: rospy.Publisher | None = None
        self.speech_pub: rospy.Publisher | None = None
        self._unsent: list[tuple[float, LiveSpeech]] = []  # (deadline, utterance)

    def say(self, now_s: float, speech: LiveSpeech, wait_s: float) -> None:
        """Sends ``speech`` on the voice's topic, or keeps it until a listener connects or
        ``wait_s`` passes (`send_waiting`)."""
        self._unsent.append((now_s + wait_s, speech))
        self.send_waiting(now_s)

    def send_waiting(self, now_s: float) -> None:
        if not self._unsent:  # the common case, every cycle for every track
            return
        if self.speech_pub is not None and self.speech_pub.get_num_connections() > 0:
            for _, speech in self._unsent:
                self.speech_pub.publish(speech)
            self._unsent = []
        for _, speech in (u for u in self._unsent if u[0] < now_s):
            rospy.logdebug(f"PeoplePublisher: nobody listened to {self.person_id}: "
                           f"unheard: {speech.final!r}")
        self._unsent = [u for u in self._unsent if u[0] >= now_s]

    def update(self, stamp: rospy.Time, o: Observation) -> None:
        ids = (o.body_id, o.face_id, o.voice_id)
        if ids != self.ids:  # a new track of the person: new body/face/voice topics
            self._close_parts()
            self.ids = ids
            self.posture_pub = rospy.Publisher(f"{self.ns}/bodies/{o.body_id}/posture",
                                               BodyPosture, queue_size=1, latch=True)
            vbase = f"{self.ns}/voices/{o.voice_id}"
            self.speaking_pub = rospy.Publisher(f"{vbase}/is_speaking", Bool, queue_size=1,
                                                latch=True)
            self.speech_pub = rospy.Publisher(f"{vbase}/speech", LiveSpeech, queue_size=10)
            self._body_pubs = [self.posture_pub]
            self._voice_pubs = [self.speaking_pub, self.speech_pub]
            self.posture = self.speaking = None
            self.body_id_pub.publish(String(data=o.body_id))
            self.face_id_pub.publish(String(data=o.face_id))
            self.voice_id_pub.publish(String(data=o.voice_id))
        if o.posture != self.posture:
            self.posture = o.posture
            self.posture_pub.publish(BodyPosture(header=Header(stamp=stamp),
                                                 posture=int(o.posture)))
        if o.speaking != self.speaking:
            self.speaking = o.speaking
            self.speaking_pub.publish(Bool(data=bool(o.speaking)))
        self.confidence_pub.publish(Float32(data=float(o.confidence)))
        self.send_waiting(stamp.to_sec())

    def _close_parts(self) -> None:
        for p in self._body_pubs + self._voice_pubs:
            p.unregister()
        self._body_pubs, self._voice_pubs = [], []

    def close(self) -> None:
        self._close_parts()
        for p in (self.body_id_pub, self.face_id_pub, self.voice_id_pub, self.anonymous_pub,
                  self.confidence_pub):
            p.unregister()


class PeoplePublisher:
    """Publishes observations per REP-155; see the module docstring.

    Args:
        params: PublisherParams (frame heights, speech language).
        reference_frame: parent frame of the person/body/face frames, default "map".
        ns: ROS4HRI namespace, default "/humans".
    """

    def __init__(self, params: PublisherParams | None = None, reference_frame: str = "map",
                 ns: str = "/humans") -> None:
        if not reference_frame:
            raise ValueError("PeoplePublisher: reference_frame must not be empty")
        self.params = params or PublisherParams()
        self.reference_frame = reference_frame
        self.ns = ns.rstrip("/")
        self._tf = tf2_ros.TransformBroadcaster()
        self._tracked_pubs = {
            kind: rospy.Publisher(f"{self.ns}/{kind}/tracked", IdsList, queue_size=1)
            for kind in ("persons", "bodies", "faces", "voices")}
        self._groups_pub = rospy.Publisher(f"{self.ns}/interactions/groups", Group,
                                           queue_size=20)
        self._tracks: dict[str, _Track] = {}

    def publish(self, stamp: rospy.Time, observations: Sequence[Observation],
                groups: Mapping[str, Sequence[str]] | None = None,
                utterances: Iterable[Utterance] = ()) -> None:
        """Publishes one cycle. Non-finite observations are dropped (logged), never sent."""
        obs = []
        for o in observations:
            if all(math.isfinite(v) for v in (o.x, o.y, o.yaw)):
                obs.append(o)
            else:
                rospy.logwarn_throttle(5.0, f"PeoplePublisher: dropped {o.person_id}: "
                                            f"non-finite pose ({o.x}, {o.y}, {o.yaw})")
        current = {o.person_id: o for o in obs}
        for pid in [p for p in self._tracks if p not in current]:
            self._tracks.pop(pid).close()
        for o in obs:
            track = self._tracks.get(o.person_id)
            if track is None:
                track = self._tracks[o.person_id] = _Track(self.ns, o)
            track.update(stamp, o)
        self._send_tf(stamp, [o for o in obs if o.measured])
        header = Header(stamp=stamp, frame_id=self.reference_frame)
        for kind, ids in (("persons", [o.person_id for o in obs]),
                          ("bodies", [o.body_id for o in obs]),
                          ("faces", [o.face_id for o in obs]),
                          ("voices", [o.voice_id for o in obs])):
            self._tracked_pubs[kind].publish(IdsList(header=header, ids=ids))
        for gid, members in (groups or {}).items():
            seen = [m for m in members if m in current]
            if len(seen) >= 2:
                self._groups_pub.publish(Group(header=header, group_id=gid, members=seen))
        for u in utterances:
            track = self._tracks.get(u.person_id)
            if track is None:
                rospy.logdebug(f"PeoplePublisher: {u.person_id} is not tracked; "
                               f"unheard: {u.text!r}")
                continue
            track.say(stamp.to_sec(), LiveSpeech(header=header, final=u.text, confidence=1.0,
                                                 language=self.params.speech_language),
                      self.params.speech_wait_s)

    def _send_tf(self, stamp: rospy.Time, obs: Sequence[Observation]) -> None:
        p = self.params
        tfs = []
        for o in obs:
            sitting = o.posture == Posture.SITTING
            body_z = p.body_height_sitting_m if sitting else p.body_height_standing_m
            face_z = p.face_height_sitting_m if sitting else p.face_height_standing_m
            for frame, z in ((f"person_{o.person_id}", 0.0), (f"body_{o.body_id}", body_z),
                             (f"face_{o.face_id}", face_z)):
                t = TransformStamped()
                t.header.stamp = stamp
                t.header.frame_id = self.reference_frame
                t.child_frame_id = frame
                t.transform.translation.x, t.transform.translation.y = o.x, o.y
                t.transform.translation.z = z
                t.transform.rotation.z = math.sin(o.yaw / 2.0)
                t.transform.rotation.w = math.cos(o.yaw / 2.0)
                tfs.append(t)
        if tfs:
            self._tf.sendTransform(tfs)

    def tracked_ids(self) -> list[str]:
        return sorted(self._tracks)

    def close(self) -> None:
        """Unregisters every publisher (an empty tracked list is sent first)."""
        header = Header(stamp=rospy.Time.now(), frame_id=self.reference_frame)
        for pub in self._tracked_pubs.values():
            pub.publish(IdsList(header=header, ids=[]))
            pub.unregister()
        for t in self._tracks.values():
            t.close()
        self._tracks.clear()
        self._groups_pub.unregister()
