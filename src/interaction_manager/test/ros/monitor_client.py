#!/usr/bin/env python3
"""rostest client of monitor.test: the monitor node turns real topics and TF into its JSON views.

The client plays the robot's side with real publishers: a latched /map, TF map -> odom ->
base_footprint and person_<id> frames, ROS4HRI tracked ids and a voice. It checks the data
endpoints and the live stream, and that bad input (a malformed map, a non-finite person pose,
overrides without the token or without a manager) is answered without losing anything. Reads
need the token too, and the token is never logged (/rosout, the log file rosout writes) nor
left on the parameter server.
"""

from __future__ import annotations

import http.client
import json
import math
import os
import threading
import unittest
import urllib.error
import urllib.request
from urllib.parse import urlparse

import rospkg
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log
from spring_common.ros_node import init_node
from spring_common.testing import wait_for
from std_msgs.msg import String

from hri_msgs.msg import IdsList, LiveSpeech
from spring_nvb_msgs.msg import InteractionState, PartClaim, Willingness

TOKEN = "monitor-test-token"


def tf(parent: str, child: str, x: float, y: float, yaw: float) -> TransformStamped:
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.y = x, y
    t.transform.rotation.z, t.transform.rotation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return t


class World:
    """The robot's side of the test: publishes at 20 Hz what `poses` holds."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.poses = {
            "odom": ("map", 0.0, 0.0, 0.0),
            "base_footprint": ("odom", 1.0, 0.5, 0.3),
            "person_p1": ("map", 2.0, 1.0, math.pi),
            "person_p2": ("map", math.nan, 0, 0),
        }
        self.tf = tf2_ros.TransformBroadcaster()
        self.tracked = rospy.Publisher("/humans/persons/tracked", IdsList, queue_size=1)
        self.map = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        self.voice_id = rospy.Publisher(
            "/humans/persons/p1/voice_id", String, queue_size=1, latch=True
        )
        self.speech = rospy.Publisher("/humans/voices/v1/speech", LiveSpeech, queue_size=5)
        self.timer = rospy.Timer(rospy.Duration(0.05), self.tick)

    def tick(self, _event) -> None:
        with self.lock:
            poses = dict(self.poses)
        self.tf.sendTransform([tf(p, c, x, y, yaw) for c, (p, x, y, yaw) in poses.items()])
        self.tracked.publish(IdsList(ids=["p1", "p2"]))

    def move(self, child: str, x: float, y: float) -> None:
        with self.lock:
            parent, _, _, yaw = self.poses[child]
            self.poses[child] = (parent, x, y, yaw)

    def publish_map(self, width: int, height: int, cells: list[int]) -> None:
        m = OccupancyGrid()
        m.header.frame_id = "map"
        m.info.width, m.info.height, m.info.resolution = width, height, 0.1
        m.info.origin.position.x, m.info.origin.position.y = -2.0, -1.0
        m.info.origin.orientation.w = 1.0
        m.data = cells
        self.map.publish(m)


class TestMonitorNode(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        init_node("monitor_client")
        cls.world = World()
        cls.url = wait_for(lambda: rospy.get_param("/monitor/url", ""), 30.0, "/monitor/url")
        wait_for(lambda: cls.get("/api/health")[0] == 200, 10.0, "the monitor answering")

    @classmethod
    def get(cls, path: str, token: str | None = TOKEN) -> tuple[int, object]:
        req = urllib.request.Request(cls.url.rstrip("/") + path)
        if token:
            req.add_header("X-Monitor-Token", token)
        try:
            with urllib.request.urlopen(req, timeout=5) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read())

    def post(self, name: str, body: dict, token: str | None = TOKEN) -> tuple[int, dict]:
        headers = {"Content-Type": "application/json"}
        if token:
            headers["X-Monitor-Token"] = token
        req = urllib.request.Request(
            f"{self.url}api/override/{name}",
            method="POST",
            data=json.dumps(body).encode(),
            headers=headers,
        )
        try:
            with urllib.request.urlopen(req, timeout=10) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read())

    def scene(self) -> dict:
        return self.get("/api/scene")[1]

    def test_map(self) -> None:
        self.world.publish_map(4, 3, [0, 0, 0, 100, -1, 0, 0, 100, 0, 0, 0, 100])
        m = wait_for(
            lambda: (v := self.get("/api/map")[1]) and v.get("width") == 4 and v,
            10.0,
            "the 4 x 3 map in /api/map",
        )
        self.assertEqual((m["height"], m["resolution_m"], m["origin"][:2]), (3, 0.1, [-2.0, -1.0]))
        # a malformed grid (12 cells announced as 5 x 5) is ignored with a warning; the map stays
        warned = threading.Event()
        sub = rospy.Subscriber("/rosout", Log, lambda m: "malformed /map" in m.msg and warned.set())
        wait_for(lambda: sub.get_num_connections() > 0, 10.0, "/rosout connected")
        self.world.publish_map(5, 5, [0] * 12)
        wait_for(warned.is_set, 10.0, "the monitor's warning about the malformed map")
        sub.unregister()
        self.assertEqual(self.get("/api/map")[1]["width"], 4)
        self.assertEqual(self.get("/api/health")[0], 200)

    def test_robot_pose_from_tf_chain(self) -> None:
        robot = wait_for(lambda: self.scene()["robot"], 10.0, "the robot in the scene")
        self.assertAlmostEqual(robot["x"], 1.0, places=2)
        self.assertAlmostEqual(robot["y"], 0.5, places=2)
        self.assertAlmostEqual(robot["yaw"], 0.3, places=2)
        self.assertIsNotNone(robot["radius_m"], "radius from /robot_description expected")

    def test_people_and_a_non_finite_pose(self) -> None:
        people = wait_for(
            lambda: (ps := self.scene()["people"]) and abs(ps[0]["x"] - 2.0) < 0.01 and ps,
            10.0,
            "p1 at x = 2 in the scene",
        )
        self.assertEqual([p["id"] for p in people], ["p1"], "p2 has a NaN pose: not drawn")
        self.assertAlmostEqual(people[0]["y"], 1.0, places=2)
        self.assertEqual(people[0]["posture"], "standing")

    def test_live_update_as_a_person_walks(self) -> None:
        wait_for(lambda: self.scene()["people"], 10.0, "people in the scene")
        u = urlparse(self.url)
        conn = http.client.HTTPConnection(u.hostname, u.port, timeout=10)
        conn.request("GET", f"/api/events?token={TOKEN}")
        resp = conn.getresponse()
        self.assertEqual(resp.status, 200)
        self.world.move("person_p1", 3.0, -1.0)

        def moved() -> bool:
            line = resp.fp.readline().decode()
            if not line.startswith("data: "):
                return False
            scene = json.loads(line[6:])["sections"].get("scene")
            return bool(scene and scene["people"] and abs(scene["people"][0]["x"] - 3.0) < 0.05)

        wait_for(moved, 10.0, "a pushed scene with p1 at x = 3", period_s=0.0)
        conn.close()
        self.world.move("person_p1", 2.0, 1.0)

    def test_heard_speech_is_kept_as_sent(self) -> None:
        self.world.voice_id.publish(String(data="v1"))
        text = "<b>Hello</b> & <script>robot</script>"

        def heard() -> bool:
            self.world.speech.publish(LiveSpeech(final=text, confidence=1.0))
            return any(h["text"] == text for h in self.get("/api/conversation")[1]["heard"])

        wait_for(heard, 10.0, "the utterance in the conversation section", period_s=0.3)

    def test_overrides_token_and_missing_manager(self) -> None:
        status, body = self.post("stop_plan", {"plan": "idle"}, token=None)
        self.assertEqual(status, 401)
        status, body = self.post("stop_plan", {"plan": "idle"}, token="not-the-token")
        self.assertEqual(status, 401)
        self.assertEqual(self.get("/api/overrides")[1], [], "refused without token: not logged")
        wait_for(lambda: self.scene()["people"], 10.0, "people in the scene")
        status, body = self.post("start_interaction", {"person": "nobody"})
        self.assertEqual(status, 400)
        self.assertIn("'nobody' is not tracked", body["message"])
        status, body = self.post("start_interaction", {"person": "p1"})
        self.assertEqual(status, 503, body)
        self.assertIn("start_plan is not available", body["message"])
        log = self.get("/api/overrides")[1]
        self.assertEqual([o["status"] for o in log], [503, 400])

    def test_reads_need_the_token_which_is_never_logged(self) -> None:
        wait_for(lambda: self.scene()["people"], 10.0, "people in the scene")
        for path in ("/api/state", "/api/scene", "/api/conversation"):
            self.assertEqual(self.get(path, token=None)[0], 401, path)
            self.assertEqual(self.get(path, token="not-the-token")[0], 401, path)
        self.assertFalse(rospy.has_param("/monitor/token"), "the token left on the param server")
        # what the node logs through rospy (hence /rosout) is in its log file too: the start
        # line is there, the token is not
        run_dir = os.path.join(rospkg.get_log_dir(), rospy.get_param("/run_id"))

        def node_log() -> str:
            names = [n for n in os.listdir(run_dir) if n.startswith("monitor-")]
            names = [n for n in names if n.endswith(".log") and "stdout" not in n]
            return "".join(open(os.path.join(run_dir, n)).read() for n in names)

        wait_for(lambda: "monitor: http://" in node_log(), 10.0, f"the URL logged in {run_dir}")
        self.assertNotIn(TOKEN, node_log(), f"the token logged through rospy ({run_dir})")

    def test_ownership_table_follows_the_claims(self) -> None:
        parts = wait_for(
            lambda: self.get("/api/ownership")[1]["parts"], 10.0, "the ownership table"
        )
        self.assertEqual(
            [p["part"] for p in parts], ["head", "eyes", "arm_left", "arm_right", "base"]
        )
        self.assertEqual({p["role"] for p in parts}, {""}, "nobody claims a part yet")
        pub = rospy.Publisher("/robot/claims", PartClaim, queue_size=5, latch=True)
        claim = PartClaim(role="gaze_manager", node="/gaze_manager", parts=["head", "eyes"])
        claim.activity = "looking at p1"

        def head() -> dict:
            claim.header.stamp = rospy.Time.now()
            pub.publish(claim)  # renewed as its node would, so that it does not expire
            return self.get("/api/ownership")[1]["parts"][0]

        owner = wait_for(lambda: head()["role"] == "gaze_manager" and head(), 10.0, "head owned")
        self.assertEqual((owner["node"], owner["activity"]), ("/gaze_manager", "looking at p1"))
        claim.parts = []
        wait_for(lambda: head()["role"] == "", 10.0, "the head free once the claim ends")
        pub.unregister()

    def test_autonomy_and_hold_from_the_interaction_state(self) -> None:
        self.assertEqual(self.get("/api/autonomy", token=None)[0], 401)
        pub = rospy.Publisher(
            "/interaction_manager/interaction_state", InteractionState, queue_size=5
        )
        msg = InteractionState(
            summary="held: a client's goal runs; no plan running",
            autonomous=False,
            external_goals=["/behaviour/look_at: g7"],
            hold_remaining_s=math.inf,
            hold_reason="a client's goal runs",
        )

        def autonomy() -> dict:
            pub.publish(msg)
            return self.get("/api/autonomy")[1]

        a = wait_for(lambda: (a := autonomy())["known"] and a, 10.0, "the autonomy section")
        self.assertEqual(
            (a["autonomous"], a["held"], a["hold_remaining_s"], a["external_goals"]),
            (False, True, None, ["/behaviour/look_at: g7"]),
        )
        self.assertEqual(a["hold_reason"], "a client's goal runs")
        msg.autonomous, msg.hold_remaining_s, msg.hold_reason = True, 0.0, ""
        msg.external_goals = []
        wait_for(lambda: not (a := autonomy())["held"] and a["autonomous"], 10.0, "no hold")
        pub.unregister()

    def test_learned_perception_section(self) -> None:
        """No learned node runs here: the section says so; a willingness on a tracked person's
        topic shows, a NaN one is marked invalid, and the monitor goes on."""
        section = wait_for(
            lambda: (v := self.get("/api/perception")[1])["known"] and v, 10.0, "the section"
        )
        self.assertFalse(section["running"])
        self.assertTrue(section["message"].startswith("no learned perception running"), section)
        self.assertEqual(section["people"], [])
        pub = rospy.Publisher("/humans/persons/p1/willingness", Willingness, queue_size=5)
        msg = Willingness(person_id="p1", action="greet", probabilities=[0.1, 0.2, 0.7])

        def p1() -> dict:
            pub.publish(msg)
            people = self.get("/api/perception")[1]["people"]
            return next((p for p in people if p["id"] == "p1"), {}).get("willingness") or {}

        w = wait_for(lambda: (w := p1()).get("valid") and w, 10.0, "p1's willingness shown")
        self.assertEqual((w["action"], w["probabilities"][2]), ("greet", ["greet", 0.7]))
        view = self.get("/api/perception")[1]
        self.assertTrue(view["running"])
        self.assertIn("p2", [p["id"] for p in view["people"]])  # tracked, nothing learned
        msg.probabilities = [math.nan, 0.5, 0.5]
        w = wait_for(lambda: (w := p1()) and w["valid"] is False and w, 10.0, "marked invalid")
        self.assertIn("not finite", w["error"])
        self.assertEqual(self.get("/api/health")[0], 200)
        pub.unregister()


if __name__ == "__main__":
    rostest.rosrun("interaction_manager", "monitor_node", TestMonitorNode)
