#!/usr/bin/env python3
"""rostest client of perception.test: with the fake ARI's camera, the three nodes publish for the
people in view (p1 waving ahead, p2 beside them speaking), survive bad input, the social
state node's learned estimators say what the willingness network said, and the monitor's page
(headless Chromium) shows p1's learned willingness in its "Perception (learned)" panel."""

import json
import math
import tempfile
import unittest
import urllib.request

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import Image
from spring_common.ros_node import init_node
from spring_common.testing import wait_for
from std_msgs.msg import Float32, String

from hri_msgs.msg import EngagementLevel, NormalizedRegionOfInterest2D
from spring_nvb_msgs.msg import Addressee, SocialState, Willingness

T = 40.0  # timeout of every wait (s): three nodes import torch on a busy 2-core machine
IMAGE_TOPIC = rospy.get_param("/willingness_net/image_topic")
TOKEN = "perception-test-token"  # perception.test's monitor


def monitor_get(path: str):
    url = rospy.get_param("/monitor/url")
    req = urllib.request.Request(url.rstrip("/") + path, headers={"X-Monitor-Token": TOKEN})
    with urllib.request.urlopen(req, timeout=5) as r:
        return json.loads(r.read())


def monitor_person(pid: str):
    section = monitor_get("/api/perception")
    return next((p for p in section["people"] if p["id"] == pid), None), section


class TestPerception(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.got: dict[str, list] = {}

        def sub(topic, cls_):
            out = cls.got.setdefault(topic, [])
            return rospy.Subscriber(topic, cls_, out.append, queue_size=20)
        cls.subs = [sub("/humans/persons/p1/willingness", Willingness),
                    sub("/humans/persons/p1/engagement_value", Float32),
                    sub("/humans/persons/p1/learned/engagement_status", EngagementLevel),
                    sub("/humans/persons/p2/addressee", Addressee),
                    sub("/interaction_manager/social_state", SocialState)]

    def latest(self, topic):
        return self.got[topic] and self.got[topic][-1]

    def test_0_willingness_for_the_person_in_view(self):
        w = wait_for(lambda: self.latest("/humans/persons/p1/willingness"), T,
                     "p1's willingness")
        self.assertEqual(w.person_id, "p1")
        self.assertIn(w.action, ("wait", "look", "greet"))
        self.assertAlmostEqual(sum(w.probabilities), 1.0, places=4)
        self.assertGreater(w.header.stamp.to_sec(), 0.0, "stamped with the camera frame")

    def test_1_engagement_value_and_learned_level(self):
        v = wait_for(lambda: self.latest("/humans/persons/p1/engagement_value"), T,
                     "p1's engagement_value")
        self.assertTrue(0.0 <= v.data <= 1.0, v.data)
        level = wait_for(lambda: self.latest("/humans/persons/p1/learned/engagement_status"), T,
                         "p1's learned/engagement_status")
        self.assertIn(level.level, (1, 2, 3, 4))

    def test_2_addressee_while_p2_speaks(self):
        a = wait_for(lambda: self.latest("/humans/persons/p2/addressee"), T, "p2's addressee")
        self.assertEqual(a.person_id, "p2")
        self.assertIn(a.addressee, ("robot", "left", "right"))
        self.assertAlmostEqual(sum(a.probabilities), 1.0, places=4)

    def test_3_the_social_state_says_what_the_learned_model_said(self):
        def reason():
            state = self.latest("/interaction_manager/social_state")
            p1 = state and next((p for p in state.persons if p.id == "p1"), None)
            # with the learned engagement estimator, the level is the engagement node's own
            return p1 and p1.reason.startswith("learned willingness:") and p1.engagement and p1
        p1 = wait_for(reason, T, "p1's reason from the learned willingness and a learned "
                      "engagement level in the social state")
        self.assertRegex(p1.reason, r"^learned willingness: (wait|look|greet) \(p=[01]\.\d\d\)")

    def test_4_bad_input_does_not_stop_the_nodes(self):
        body = wait_for(lambda: rospy.wait_for_message("/humans/persons/p1/body_id", String, 5),
                        T, "p1's body id").data
        image_pub = rospy.Publisher(IMAGE_TOPIC, Image, queue_size=5)
        roi_pub = rospy.Publisher(f"/humans/bodies/{body}/roi", NormalizedRegionOfInterest2D,
                                  queue_size=5)
        wait_for(lambda: image_pub.get_num_connections() >= 3, T, "the nodes on the image")
        now = rospy.Time.now()
        for _ in range(5):
            image_pub.publish(Image(encoding="mono16", width=0, height=0))
            image_pub.publish(Image(encoding="rgb8", width=4, height=4, step=12, data=b"\x01"))
            roi = NormalizedRegionOfInterest2D(xmin=math.nan, ymin=0.1, xmax=0.5, ymax=np.inf)
            roi.header.stamp = now
            roi_pub.publish(roi)
        n0 = len(self.got["/humans/persons/p1/willingness"])
        wait_for(lambda: len(self.got["/humans/persons/p1/willingness"]) >= n0 + 5, T,
                 "5 more willingness messages after the bad input")

    def test_5_the_monitor_shows_the_learned_willingness(self):
        def fresh_willingness():
            p1, section = monitor_person("p1")
            w = p1 and p1["willingness"]
            return section["running"] and w and w["valid"] and not w["stale"] and w
        w = wait_for(fresh_willingness, T, "p1's fresh learned willingness in /api/perception")
        self.assertIn(w["action"], ("wait", "look", "greet"))
        self.assertEqual([n for n, _ in w["probabilities"]], ["wait", "look", "greet"])
        self.assertAlmostEqual(sum(p for _, p in w["probabilities"]), 1.0, delta=0.02)
        wait_for(lambda: (monitor_person("p1")[0] or {}).get("engagement"), T,
                 "p1's learned engagement in /api/perception")

        # bad input on p1's topic (NaN, another person's id): noted, and the view goes on
        pub = rospy.Publisher("/humans/persons/p1/willingness", Willingness, queue_size=5)
        wait_for(lambda: pub.get_num_connections() >= 2, T, "the monitor and the estimator")
        pub.publish(Willingness(person_id="p1", action="greet",
                                probabilities=[math.nan, 0.5, 0.5]))
        pub.publish(Willingness(person_id="p9", action="greet", probabilities=[0.1, 0.2, 0.7]))
        errors = wait_for(lambda: len(e := monitor_get("/api/perception")["errors"]) >= 2 and e,
                          10.0, "the bad willingness messages noted")
        self.assertTrue(any("p1: probabilities not finite" in e for e in errors), errors)
        self.assertTrue(any("names 'p9'" in e for e in errors), errors)
        wait_for(fresh_willingness, T, "p1's willingness valid again after the bad messages")

        # the page, in headless Chromium (Debian's, through its chromedriver)
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        from selenium.webdriver.support.ui import WebDriverWait

        opts = webdriver.ChromeOptions()
        opts.binary_location = "/usr/bin/chromium"
        profile = tempfile.TemporaryDirectory(prefix="perception-chromium-")
        for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                     "--disable-background-networking", "--disable-component-update",
                     "--disable-sync", "--window-size=1400,1000",
                     f"--user-data-dir={profile.name}"):
            opts.add_argument(flag)
        driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
        try:
            driver.get(f"{rospy.get_param('/monitor/url')}#token={TOKEN}")
            # one script reads the row (the panel redraws at up to 10 Hz: no element kept)
            row = WebDriverWait(driver, T, poll_frequency=0.1).until(
                lambda d: d.execute_script("""
                    const td = document.querySelector(
                      '#perception tr[data-id="p1"] td.willingness[data-action]');
                    return td && td.dataset.valid === 'true' && {
                      action: td.dataset.action, stale: td.dataset.stale,
                      bars: [...td.querySelectorAll('.bar meter')].map(m => m.value),
                      classes: [...td.querySelectorAll('.bar')].map(b => b.dataset.class),
                      state: document.getElementById('perception-state').dataset.running,
                      hidden: document.getElementById('perception').hidden};"""),
                message="p1's learned willingness in the page's perception panel")
        finally:
            driver.quit()
            profile.cleanup()
        self.assertIn(row["action"], ("wait", "look", "greet"))
        self.assertEqual(row["classes"], ["wait", "look", "greet"])
        self.assertAlmostEqual(sum(row["bars"]), 1.0, delta=0.02)
        self.assertEqual((row["state"], row["hidden"]), ("true", False))


if __name__ == "__main__":
    init_node("perception_check")
    rostest.rosrun("social_perception", "perception_check", TestPerception)
