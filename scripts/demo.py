#!/usr/bin/env python3
"""The main job: the full stack on the fake ARI, running the waiting-room demo scenario.

It starts `roslaunch spring_bringup stack.launch` on its own master (a free port, so it can run
beside other stacks; the monitor page gets a free port and a fresh token too, printed at start),
then:
  1. drives the fake robot with a scripted nav_vel sequence (turn in place, forward, back) while
     the simulated people walk, printing the robot's pose and who it perceives;
  2. runs the interaction manager's scenario (interaction_manager/demo_scenario.py) on the
     world's timeline: a person walks in and looks at the robot -> approach_and_greet; a member
     of the group of three calls the robot -> join_group; someone asks for the reception desk
     -> guide. It prints the interaction state as it changes and a summary (plans run and their
     outcomes, minimum distance to any person, time taken).
It ends by itself with a summary, and exits non-zero if a step failed.

The default world is waiting_room_demo (waiting_room.yaml with the demo's timeline; the plain
waiting_room keeps its own short timeline for other packages' tests).

Usage: scripts/demo.py [WORLD]   (via `./spring demo [WORLD]`)
"""

from __future__ import annotations

import math
import os
import secrets
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)


def has_node(package: str, node: str) -> bool:
    return (ROOT / "devel" / "lib" / package / node).exists()


class DriveScenario:
    """Drives the fake ARI with a scripted command sequence and reports what it sees."""

    STEPS = [  # (what, linear m/s, angular rad/s, seconds)
        ("turn left in place", 0.0, 0.8, 4.0),
        ("drive forward", 0.4, 0.0, 2.5),
        ("turn right in place", 0.0, -0.8, 4.0),
        ("drive backward", -0.15, 0.0, 2.0),
        ("stop", 0.0, 0.0, 1.0),
    ]

    def __init__(self) -> None:
        import rospy
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from std_msgs.msg import String

        from hri_msgs.msg import IdsList

        self.rospy, self.Twist = rospy, Twist
        self.odom: Odometry | None = None
        self.tracked: set[str] = set()
        self.seen: set[str] = set()
        self.collisions: list[str] = []
        self.cmd = rospy.Publisher("nav_vel", Twist, queue_size=1)
        rospy.Subscriber("/odom", Odometry, self._on_odom, queue_size=1)
        rospy.Subscriber("/humans/persons/tracked", IdsList, self._on_tracked, queue_size=1)
        rospy.Subscriber("/fake_ari/collision", String, self._on_collision, queue_size=10)

    def _on_odom(self, msg) -> None:
        self.odom = msg

    def _on_tracked(self, msg) -> None:
        self.tracked = set(msg.ids)
        self.seen |= self.tracked

    def _on_collision(self, msg) -> None:
        self.collisions.append(msg.data)

    def pose(self) -> tuple[float, float, float]:
        p = self.odom.pose.pose
        yaw = 2 * math.atan2(p.orientation.z, p.orientation.w)
        return p.position.x, p.position.y, yaw

    def run(self) -> list[str]:
        rospy = self.rospy
        deadline = time.monotonic() + 60
        while (self.odom is None or not self.tracked) and time.monotonic() < deadline:
            time.sleep(0.1)
        if self.odom is None:
            return ["no /odom from the fake ARI within 60 s"]
        start = self.pose()
        print(
            f"[demo] robot at x={start[0]:.2f} y={start[1]:.2f} "
            f"yaw={math.degrees(start[2]):.0f} deg; tracking {sorted(self.tracked)}"
        )
        rate = rospy.Rate(10)
        for what, v, w, duration in self.STEPS:
            end = time.monotonic() + duration
            while time.monotonic() < end and not rospy.is_shutdown():
                msg = self.Twist()
                msg.linear.x, msg.angular.z = v, w
                self.cmd.publish(msg)
                rate.sleep()
            x, y, yaw = self.pose()
            print(
                f"[demo] {what:20s} -> x={x:.2f} y={y:.2f} yaw={math.degrees(yaw):.0f} deg; "
                f"tracking {sorted(self.tracked)}"
            )
        failures = []
        x, y, yaw = self.pose()
        if math.hypot(x - start[0], y - start[1]) < 0.3:
            failures.append("the robot did not move as commanded")
        if not self.seen:
            failures.append("nobody was ever perceived")
        print(
            f"[demo] people perceived during the drive: {sorted(self.seen)}; "
            f"collisions refused: {len(self.collisions)}"
        )
        return failures


def monitor_url(rospy, timeout_s: float = 60.0) -> str:
    """The monitor node's bound URL (its ~url parameter), "" if it did not come up."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        url = rospy.get_param("/monitor/url", "")
        if url:
            return url
        time.sleep(0.2)
    return ""


def main() -> int:
    world = sys.argv[1] if len(sys.argv) > 1 else "waiting_room_demo"
    port = free_port()
    token = secrets.token_urlsafe(12)
    os.environ.update(
        ROS_MASTER_URI=f"http://127.0.0.1:{port}",
        ROS_IP="127.0.0.1",
        SPRING_MONITOR_PORT=str(free_port()),  # read by interaction_manager's monitor.launch
        SPRING_MONITOR_TOKEN=token,
    )
    os.environ.setdefault("ROS_HOME", str(ROOT / ".ros"))
    log_path = Path(os.environ["ROS_HOME"]) / "demo_stack.log"
    log_path.parent.mkdir(parents=True, exist_ok=True)
    print(
        f"[demo] starting the stack on world '{world}' (master {os.environ['ROS_MASTER_URI']}, "
        f"log {log_path})"
    )
    started = time.monotonic()
    with open(log_path, "w") as log:
        stack = subprocess.Popen(
            ["roslaunch", "-p", str(port), "spring_bringup", "stack.launch", f"world:={world}"],
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    steps: list[tuple[str, list[str]]] = []
    try:
        import rosgraph
        import rospy

        deadline = time.monotonic() + 30
        while not rosgraph.is_master_online() and time.monotonic() < deadline:
            time.sleep(0.2)
        if stack.poll() is not None or not rosgraph.is_master_online():
            steps.append(("start the stack", [f"roslaunch did not come up; see {log_path}"]))
            return report(steps, started, world)
        rospy.init_node("spring_demo", disable_signals=True)
        url = monitor_url(rospy)
        if url:
            print(f"[demo] monitor: {url}  overrides token: {token}  (or open {url}#token={token})")
        else:
            print(f"[demo] the monitor page did not come up within 60 s (see {log_path})")
        steps.append(("drive the fake ARI among walking people", DriveScenario().run()))
        if not has_node("interaction_manager", "demo_scenario.py"):
            steps.append(("waiting-room interaction scenario", ["demo_scenario.py is not built"]))
        else:
            print("[demo] running the interaction manager's waiting-room scenario")
            rc = subprocess.call(["rosrun", "interaction_manager", "demo_scenario.py"])
            failures = [] if rc == 0 else [f"demo_scenario.py exited {rc} (its summary is above)"]
            if stack.poll() is not None:
                failures.append(f"the stack stopped during the scenario; see {log_path}")
            steps.append(("waiting-room interaction scenario", failures))
    except KeyboardInterrupt:
        steps.append(("interrupted", ["Ctrl-C"]))
    finally:
        stop(stack)
    return report(steps, started, world)


def report(steps: list[tuple[str, list[str]]], started: float, world: str) -> int:
    print(f"\n[demo] summary ({time.monotonic() - started:.0f} s, world {world}):")
    for name, failures in steps:
        print(f"  {'OK  ' if not failures else 'FAIL'} {name}")
        for failure in failures:
            print(f"       - {failure}")
    ok = bool(steps) and not any(failures for _, failures in steps)
    print(f"[demo] {'all steps succeeded' if ok else 'a step failed'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
