#!/usr/bin/env python3
"""rostest client of people.test: REP-155 topics and frames of the fake ARI's people, and
spring_common.ros_people.PeopleListener reading them (see people_test_world.yaml)."""

import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from spring_common.people import Engagement, Posture
from spring_common.ros_node import init_node
from spring_common.ros_people import PeopleListener
from spring_common.testing import wait_for
from std_msgs.msg import Bool, Float32, String

from hri_msgs.msg import (
    BodyPosture,
    EngagementLevel,
    Gaze,
    Group,
    IdsList,
    IdsMatch,
    LiveSpeech,
    NormalizedPointOfInterest2D,
    NormalizedRegionOfInterest2D,
    Skeleton2D,
)

# upstream hri_msgs 0.9.0 (see src/hri_msgs/README.md)
MD5 = {IdsList: "84a63f55b5676f78b625e8a8bb809fe5", Group: "76be953e6ddf78f60b879c220d0a3c32",
       EngagementLevel: "98693df082bea7da40fa598b187373d9",
       BodyPosture: "52f95070a71954a985e0ab92dd4d4eb9",
       LiveSpeech: "691fad051ce92a736be494854c99c2d5", Gaze: "1408dc110169ebd2a0cd704f3af52beb",
       IdsMatch: "47ee5557c84afd004bec4ac7f5fa56f7",
       NormalizedPointOfInterest2D: "eb224da30b2d872f41cf40e039cdb0d6",
       NormalizedRegionOfInterest2D: "33eb96af02d4b1dd1457132b5c2149c2",
       Skeleton2D: "efedc2dc59671380a1d9b497f0740be4"}
IN_VIEW = {"p_static", "p_sit", "p_g1", "p_g2"}
T = 15.0  # timeout of every wait (s)


class Recorder:
    """Keeps every message of a topic (thread-safe)."""

    def __init__(self, topic, cls):
        self.msgs = []
        self._lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, msg):
        with self._lock:
            self.msgs.append(msg)

    def all(self):
        with self._lock:
            return list(self.msgs)

    def last(self):
        with self._lock:
            return self.msgs[-1] if self.msgs else None


def last_ids(rec):
    m = rec.last()
    return set(m.ids) if m is not None else set()


def latched(topic, cls):
    return rospy.wait_for_message(topic, cls, timeout=T)


def publishers_of(topic):
    state = rospy.get_master().getSystemState()[2]
    return next((nodes for name, nodes in state[0] if name == topic), [])


def subscribers_of(topic):
    state = rospy.get_master().getSystemState()[2]
    return next((nodes for name, nodes in state[1] if name == topic), [])


class TestPeople(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)
        cls.persons = Recorder("/humans/persons/tracked", IdsList)
        cls.bodies = Recorder("/humans/bodies/tracked", IdsList)
        cls.faces = Recorder("/humans/faces/tracked", IdsList)
        cls.voices = Recorder("/humans/voices/tracked", IdsList)
        cls.groups = Recorder("/humans/interactions/groups", Group)
        cls.people = PeopleListener(cls.tf)
        cls.appeared, cls.lost, cls.said = [], [], []
        cls.people.on_person_appeared(cls.appeared.append)
        cls.people.on_person_lost(cls.lost.append)
        cls.people.on_speech(lambda pid, text: cls.said.append((pid, text)))

    def lookup(self, frame):
        return wait_for(lambda: self.tf.lookup_transform("map", frame, rospy.Time(0)), T,
                        f"TF map -> {frame}").transform

    def test_01_hri_msgs_md5sums_match_upstream(self):
        for cls, md5 in MD5.items():
            self.assertEqual(cls._md5sum, md5, f"{cls._type} is not wire-compatible")
            self.assertTrue(cls._type.startswith("hri_msgs/"))

    def test_02_people_in_view_are_tracked_with_frames(self):
        wait_for(lambda: IN_VIEW <= last_ids(self.persons), T, f"{IN_VIEW} tracked")
        tf = self.lookup("person_p_static")
        self.assertAlmostEqual(tf.translation.x, 3.0, places=3)
        self.assertAlmostEqual(tf.translation.y, 0.0, places=3)
        self.assertAlmostEqual(tf.translation.z, 0.0, places=3)
        yaw = 2 * math.atan2(tf.rotation.z, tf.rotation.w)
        self.assertAlmostEqual(abs(yaw), math.pi, delta=0.01)
        base = "/humans/persons/p_static"
        body = latched(f"{base}/body_id", String).data
        face = latched(f"{base}/face_id", String).data
        voice = latched(f"{base}/voice_id", String).data
        self.assertEqual((body, face, voice), ("b_p_static_1", "f_p_static_1", "v_p_static_1"))
        self.assertFalse(latched(f"{base}/anonymous", Bool).data)
        self.assertEqual(latched(f"{base}/location_confidence", Float32).data, 1.0)
        self.assertAlmostEqual(self.lookup(f"body_{body}").translation.z, 0.95, places=3)
        self.assertAlmostEqual(self.lookup(f"face_{face}").translation.z, 1.60, places=3)
        wait_for(lambda: body in last_ids(self.bodies) and face in last_ids(self.faces)
                 and voice in last_ids(self.voices), T, "body, face, voice ids tracked")
        sit_body = latched("/humans/persons/p_sit/body_id", String).data
        posture = latched(f"/humans/bodies/{sit_body}/posture", BodyPosture)
        self.assertEqual(posture.posture, BodyPosture.SITTING)
        self.assertAlmostEqual(self.lookup(f"body_{sit_body}").translation.z, 0.55, places=3)
        self.assertEqual(self.persons.last().header.frame_id, "map")

    def test_03_nobody_out_of_view_is_tracked_and_ids_stay_stable(self):
        start = len(self.persons.all())
        wait_for(lambda: len(self.persons.all()) >= start + 20, T, "20 more tracked lists")
        msgs = self.persons.all()
        self.assertTrue(all("p_hidden" not in m.ids for m in msgs), "p_hidden is behind")
        later = [m for m in msgs[start:]]
        self.assertTrue(all(IN_VIEW <= set(m.ids) for m in later), "in-view people dropped")
        self.assertTrue(all("b_p_static_1" in m.ids for m in self.bodies.all()[5:]))
        self.assertEqual(latched("/humans/persons/p_static/body_id", String).data,
                         "b_p_static_1")

    def test_04_walker_leaves_when_out_of_range_and_comes_back_with_its_id(self):
        wait_for(lambda: "p_walker" in last_ids(self.persons), T, "p_walker tracked")
        body = latched("/humans/persons/p_walker/body_id", String).data
        wait_for(lambda: "p_walker" not in last_ids(self.persons), T, "p_walker lost")
        self.assertGreater(self.lookup("person_p_walker").translation.x, 4.0,
                           "last seen near the edge of the 5 m range")
        wait_for(lambda: not publishers_of("/humans/persons/p_walker/body_id"), T,
                 "p_walker's publishers unregistered")
        wait_for(lambda: "p_walker" in last_ids(self.persons), T, "p_walker back in view")
        k = int(body.rsplit("_", 1)[1])
        self.assertEqual(latched("/humans/persons/p_walker/body_id", String).data,
                         f"b_p_walker_{k + 1}", "a new track of the same person")

    def test_05_groups_are_published(self):
        g = wait_for(lambda: next((m for m in self.groups.all() if m.group_id == "g1"), None),
                     T, "group g1")
        self.assertEqual(sorted(g.members), ["p_g1", "p_g2"])
        self.assertEqual(g.header.frame_id, "map")

    def test_06_speech_and_is_speaking(self):
        speech = latched("/humans/voices/v_p_static_1/speech", LiveSpeech)
        self.assertEqual(speech.final, "Hello robot!")
        self.assertEqual(speech.language, "en-GB")
        speaking = Recorder("/humans/voices/v_p_static_1/is_speaking", Bool)
        wait_for(lambda: any(m.data for m in speaking.all()), T, "is_speaking true")
        wait_for(lambda: any(not m.data for m in speaking.all()), T, "is_speaking false")
        speaking.sub.unregister()

    def test_07_listener_sees_people_groups_and_velocities(self):
        ps = wait_for(lambda: (p := self.people.persons()) and IN_VIEW <= set(p) and p, T,
                      "listener persons")
        self.assertNotIn("p_hidden", ps)
        self.assertIsNone(self.people.person("p_hidden"))
        st = ps["p_static"]
        self.assertAlmostEqual(st.x, 3.0, places=3)
        self.assertAlmostEqual(st.y, 0.0, places=3)
        self.assertLess(st.speed_mps, 0.05)
        sit = wait_for(lambda: (p := self.people.person("p_sit")) and p.body_id and
                       p.posture == Posture.SITTING and p, T, "p_sit sitting")
        self.assertEqual(sit.body_id, "b_p_sit_1")
        wait_for(lambda: self.people.groups().get("g1"), T, "listener group g1")
        self.assertEqual(sorted(self.people.groups()["g1"]), ["p_g1", "p_g2"])
        cx, cy = wait_for(lambda: self.people.group_center("g1"), T, "g1 centre")
        self.assertAlmostEqual(cx, 3.3, delta=0.1)
        self.assertAlmostEqual(cy, -2.4, delta=0.1)
        self.assertEqual(self.people.person("p_g1").group_id, "g1")
        # the walker cruises at 1.5 m/s along x: the estimate must get there
        wait_for(lambda: (p := self.people.person("p_walker")) and
                 abs(abs(p.vx) - 1.5) < 0.2 and abs(p.vy) < 0.2, T, "p_walker at 1.5 m/s")

    def test_07b_listener_reads_engagement_and_keeps_it_on_a_bad_level(self):
        wait_for(lambda: self.people.person("p_static"), T, "p_static fresh")
        pub = rospy.Publisher("/humans/persons/p_static/engagement_status", EngagementLevel,
                              queue_size=2, latch=True)
        pub.publish(EngagementLevel(level=EngagementLevel.ENGAGED))
        wait_for(lambda: self.people.person("p_static").engagement == Engagement.ENGAGED, T,
                 "p_static engaged")
        pub.publish(EngagementLevel(level=42))  # not a level: ignored, the subscription lives on
        pub.publish(EngagementLevel(level=EngagementLevel.DISENGAGING))
        wait_for(lambda: self.people.person("p_static").engagement == Engagement.DISENGAGING, T,
                 "p_static disengaging")
        pub.unregister()

    def test_08_listener_callbacks(self):
        wait_for(lambda: IN_VIEW | {"p_walker"} <= set(self.appeared), T, "appeared callbacks")
        wait_for(lambda: "p_walker" in self.lost, 2 * T, "lost callback for p_walker")
        wait_for(lambda: ("p_static", "Hello robot!") in self.said, T, "speech callback")
        self.assertNotIn("p_hidden", self.appeared)

    def test_08b_a_speaker_out_of_view_is_heard(self):
        # p_caller, behind the camera, is tracked only while speaking: each utterance opens a
        # new voice topic, and is sent once the listener has connected to it
        wait_for(lambda: ("p_caller", "Excuse me!") in self.said, 2 * T, "p_caller heard")
        self.assertIn("p_caller", self.appeared)

    def test_09_listener_failed_lookup_marks_stale_never_invents(self):
        other = PeopleListener(self.tf, reference_frame="no_such_frame")
        try:
            wait_for(lambda: IN_VIEW <= set(other.tracked_ids()), T, "tracked ids")
            wait_for(lambda: self.people.person("p_static"), T, "p_static fresh in map")
            self.assertEqual(other.persons(), {}, "no transform: nobody, not a made-up pose")
            self.assertIsNone(other.person("p_static"))
        finally:
            other.close()

    def test_10_listener_ignores_malformed_input_and_closes(self):
        ns = "/bad_humans"
        listener = PeopleListener(self.tf, ns=ns)
        lost = []
        listener.on_person_lost(lost.append)
        listener.on_person_appeared(lambda pid: 1 / 0)  # a failing callback must not matter
        ids_pub = rospy.Publisher(f"{ns}/persons/tracked", IdsList, queue_size=1, latch=True)
        grp_pub = rospy.Publisher(f"{ns}/interactions/groups", Group, queue_size=5)
        wait_for(lambda: grp_pub.get_num_connections() > 0, T, "group subscriber")
        ids_pub.publish(IdsList(ids=["ok_id", "bad id!", "", "ok_id"]))
        wait_for(lambda: listener.tracked_ids() == ["ok_id"], T, "only the well-formed id")
        self.assertEqual(listener.persons(), {}, "no person_ok_id frame: not returned")
        grp_pub.publish(Group(group_id="", members=["ok_id"]))
        grp_pub.publish(Group(group_id="gx", members=["ok_id"]))
        wait_for(lambda: listener.groups() == {"gx": ["ok_id"]}, T, "group gx only")
        self.assertIsNone(listener.group_center("gx"), "no fresh member: no centre")
        ids_pub.publish(IdsList(ids=[]))
        wait_for(lambda: lost == ["ok_id"], T, "ok_id lost")
        listener.close()
        me = rospy.get_name()
        wait_for(lambda: me not in subscribers_of(f"{ns}/persons/tracked"), T,
                 "listener unsubscribed")
        self.assertEqual(listener.tracked_ids(), [])
        self.assertEqual(listener.groups(), {})
        ids_pub.unregister()
        grp_pub.unregister()


if __name__ == "__main__":
    init_node("people_rostest")
    rostest.rosrun("ari_fake_robot", "people_ros4hri", TestPeople)
