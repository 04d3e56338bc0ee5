"""Helpers of the package's rostests: what the robot did, measured outside the navigation node.

`Trace` samples TF at 20 Hz: the robot (``map -> base_footprint``) and every person the fake
ARI publishes (``person_<id>`` of ``/humans/persons/tracked``), and keeps every ``nav_vel``
command and every ``/fake_ari/collision`` report with its receive time. `Nav` wraps the
``/behaviour/navigate`` client. `wrong_answers`, `outside_limits` and `idle_commands` are the
checks that every Navigate server (the MPC's, rl_nav's) must pass alike.
"""

from __future__ import annotations

import math
import threading

import actionlib
import rospy
import tf2_ros
from geometry_msgs.msg import Twist
from spring_common.ros_tf import TF_ERRORS, yaw_of
from spring_common.testing import wait_for
from std_msgs.msg import String

from hri_msgs.msg import IdsList
from spring_nvb_msgs.msg import NavigateAction, NavigateGoal


class Trace:
    """Robot poses, people positions, nav_vel commands and collisions, with times (s)."""

    def __init__(self, rate_hz: float = 20.0) -> None:
        self.tf = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self._lock = threading.Lock()
        self.robot: list[tuple[float, float, float, float]] = []  # (t, x, y, yaw)
        self.people: dict[str, list[tuple[float, float, float]]] = {}  # id -> [(t, x, y)]
        self.cmds: list[tuple[float, float, float]] = []  # (t, v, omega)
        self.collisions: list[tuple[float, str]] = []
        self.tracked: list[str] = []
        self._subs = [
            rospy.Subscriber("/nav_vel", Twist, self._on_cmd, queue_size=100),
            rospy.Subscriber("/fake_ari/collision", String, self._on_collision, queue_size=10),
            rospy.Subscriber("/humans/persons/tracked", IdsList, self._on_tracked, queue_size=1),
        ]
        self._timer = rospy.Timer(rospy.Duration(1.0 / rate_hz), self._sample)

    def _on_cmd(self, msg: Twist) -> None:
        with self._lock:
            self.cmds.append((rospy.get_time(), msg.linear.x, msg.angular.z))

    def _on_collision(self, msg: String) -> None:
        with self._lock:
            self.collisions.append((rospy.get_time(), msg.data))

    def _on_tracked(self, msg: IdsList) -> None:
        self.tracked = list(msg.ids)

    def _lookup(self, frame: str):
        try:
            return self.tf.lookup_transform("map", frame, rospy.Time(0))
        except TF_ERRORS:
            return None

    def _sample(self, _event) -> None:
        now = rospy.get_time()
        t = self._lookup("base_footprint")
        people = {}
        for pid in list(self.tracked):
            p = self._lookup(f"person_{pid}")
            if p is not None and now - p.header.stamp.to_sec() < 0.5:
                people[pid] = (now, p.transform.translation.x, p.transform.translation.y)
        with self._lock:
            if t is not None:
                tr = t.transform
                self.robot.append((now, tr.translation.x, tr.translation.y, yaw_of(tr.rotation)))
            for pid, sample in people.items():
                self.people.setdefault(pid, []).append(sample)

    # views ------------------------------------------------------------------------------
    def pose(self) -> tuple[float, float, float] | None:
        with self._lock:
            return self.robot[-1][1:] if self.robot else None

    def robot_since(self, t0: float) -> list[tuple[float, float, float, float]]:
        with self._lock:
            return [s for s in self.robot if s[0] >= t0]

    def cmds_since(self, t0: float) -> list[tuple[float, float, float]]:
        with self._lock:
            return [c for c in self.cmds if c[0] >= t0]

    def collisions_since(self, t0: float) -> list[tuple[float, str]]:
        with self._lock:
            return [c for c in self.collisions if c[0] >= t0]

    def person_at(self, pid: str, t: float, within_s: float = 0.3) -> tuple[float, float] | None:
        """The person's position sampled nearest to ``t`` (None if not seen within_s of it)."""
        with self._lock:
            samples = self.people.get(pid, [])
            best = min(samples, key=lambda s: abs(s[0] - t), default=None)
        if best is None or abs(best[0] - t) > within_s:
            return None
        return best[1], best[2]

    def min_distance(self, pid: str, t0: float, t1: float) -> float:
        """Smallest distance between the robot's centre and the person's over [t0, t1] (m), from
        the samples where both are known; inf if never seen together."""
        best = math.inf
        for t, x, y, _ in self.robot_since(t0):
            if t > t1:
                break
            p = self.person_at(pid, t, within_s=0.08)
            if p is not None:
                best = min(best, math.hypot(p[0] - x, p[1] - y))
        return best

    def path_length(self, t0: float, t1: float) -> float:
        pts = [(x, y) for t, x, y, _ in self.robot_since(t0) if t <= t1]
        return sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:], strict=False))


class Nav:
    """The /behaviour/navigate client with feedback kept."""

    def __init__(self, timeout_s: float = 60.0) -> None:
        self.client = actionlib.SimpleActionClient("/behaviour/navigate", NavigateAction)
        if not self.client.wait_for_server(rospy.Duration(timeout_s)):
            raise AssertionError("no /behaviour/navigate server")
        self.feedback: list = []

    def send(self, target_type=NavigateGoal.TARGET_POSE, mode=NavigateGoal.MODE_GO_TO,
             pose=(0.0, 0.0, 0.0), target_id: str = "", frame: str = "", timeout: float = 0.0,
             client=None) -> float:
        """Sends a goal (on ``client`` if given) and returns the time it was sent."""
        goal = NavigateGoal(target_type=target_type, mode=mode, target_id=target_id,
                            frame_id=frame, timeout=timeout)
        goal.pose.x, goal.pose.y, goal.pose.theta = pose
        self.feedback = []
        (client or self.client).send_goal(goal, feedback_cb=self.feedback.append)
        return rospy.get_time()

    def result(self, timeout_s: float, client=None):
        c = client or self.client
        if not c.wait_for_result(rospy.Duration(timeout_s)):
            raise AssertionError(f"no Navigate result within {timeout_s} s")
        return c.get_result()

    def run(self, timeout_s: float, **goal):
        t0 = self.send(**goal)
        return self.result(timeout_s), t0


def wait_tracked(trace: Trace, pid: str, timeout_s: float) -> tuple[float, float]:
    """Waits until the person's TF is fresh; their position."""
    return wait_for(lambda: trace.person_at(pid, rospy.get_time(), 0.3), timeout_s,
                    f"person {pid} tracked (TF person_{pid})")


def wrong_answers(nav: Nav, cases, timeout_s: float = 20.0) -> list[str]:
    """Sends each case ``(goal fields for Nav.send, status, text)`` in turn; the ones answered
    with another status or a message without ``text``, described (empty: all as expected)."""
    wrong = []
    for goal, status, text in cases:
        res, _ = nav.run(timeout_s, **goal)
        if res.status != status or text not in res.message:
            wrong.append(f"{goal}: got {res.status} '{res.message}', want {status} '{text}'")
    return wrong


def outside_limits(cmds, limits, eps: float = 1e-6) -> list[tuple[float, float]]:
    """The (v, omega) of ``cmds`` ((t, v, omega) as `Trace` keeps them) outside the base's
    limits (``spring_common.robot_model.BaseLimits``)."""
    return [(v, w) for _, v, w in cmds
            if not (limits.min_linear_mps - eps <= v <= limits.max_linear_mps + eps
                    and abs(w) <= limits.max_angular_radps + eps)]


def idle_commands(trace: Trace, for_s: float = 2.0) -> list[tuple[float, float, float]]:
    """The nav_vel commands of the next ``for_s`` seconds (the caller has no goal running)."""
    t0 = rospy.get_time()
    wait_for(lambda: rospy.get_time() > t0 + for_s, for_s + 3.0, f"{for_s} s idle")
    return trace.cmds_since(t0)
