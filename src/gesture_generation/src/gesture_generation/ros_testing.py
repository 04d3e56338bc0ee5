"""Helpers of the package's rostests: record what the robot did and what it was told.

``Recorder`` keeps every ``/joint_states`` sample and every controller command with its receive
time, so that a test can check that the joints followed the commanded trajectory (as the
controller plays it: linear interpolation from the state at the command's start).
``ClaimsRecorder`` keeps every ``/robot/claims`` message; ``LogRecorder`` what named nodes
say on ``/rosout``, for a failure to quote (CI shows only the failures' messages); ``StandIn``
claims parts as another role would (the gaze manager, say); ``rosrun`` is ``rostest.rosrun``
with skipped tests written as skipped in the XML (rosunit writes them as passed).
"""

from __future__ import annotations

import threading
import unittest
import xml.etree.ElementTree as ET
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import rospy
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import JointState
from spring_common.robot_model import DEFAULT_CONTROLLERS
from trajectory_msgs.msg import JointTrajectory

from spring_nvb_msgs.msg import PartClaim

CONTROLLERS = tuple(DEFAULT_CONTROLLERS)  # /robot/controllers as robot.launch loads it


# shoulders and elbows of both arms: what co-speech gestures move (co_speech.retarget)
ARM_JOINTS = tuple(f"arm_{s}_{i}_joint" for s in ("right", "left") for i in range(1, 5))
# a sentence of the co-speech rostests (about 3.5 s spoken by espeak-ng)
CO_SPEECH_SENTENCE = "Welcome! The lift is over there, and the desk is right here."


@dataclass
class Command:
    received_s: float
    msg: JointTrajectory
    start: dict[str, float]  # joint positions when it arrived


class Recorder:
    """Joint states and controller commands with their receive times (rospy wall time)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.states: list[tuple[float, dict[str, float]]] = []
        self.commands: list[Command] = []
        self._subs = [rospy.Subscriber("/joint_states", JointState, self._on_state)]
        self._subs += [
            rospy.Subscriber(f"/{c}/command", JointTrajectory, self._on_command)
            for c in CONTROLLERS
        ]

    def _on_state(self, msg: JointState) -> None:
        with self._lock:
            self.states.append((rospy.get_time(), dict(zip(msg.name, msg.position, strict=False))))
            del self.states[:-5000]

    def _on_command(self, msg: JointTrajectory) -> None:
        with self._lock:
            self.commands.append(Command(rospy.get_time(), msg, self.latest()))

    def latest(self) -> dict[str, float]:
        return dict(self.states[-1][1]) if self.states else {}

    def position(self, joint: str) -> float | None:
        with self._lock:
            return self.latest().get(joint)

    def mark(self) -> float:
        """Now, to select what happens after (commands, states)."""
        return rospy.get_time()

    def commands_since(self, t_s: float) -> list[Command]:
        with self._lock:
            return [c for c in self.commands if c.received_s >= t_s]

    def states_between(self, t0_s: float, t1_s: float) -> list[tuple[float, dict[str, float]]]:
        with self._lock:
            return [s for s in self.states if t0_s <= s[0] <= t1_s]

    def joint_range(self, joints: Sequence[str], t0_s: float, t1_s: float) -> float:
        """The largest (max - min) position of ``joints`` between two times (rad; 0 if none)."""
        states = self.states_between(t0_s, t1_s)
        if not states:
            return 0.0
        q = np.array([[s[j] for j in joints] for _, s in states])
        return float(np.max(q.max(0) - q.min(0)))

    def worst_tracking_error(self, since_s: float, until_s: float) -> tuple[float, str]:
        """Largest |joint state - commanded reference| over the commands since ``since_s``.

        Each command is compared from its arrival until the next command for the same joint
        (or ``until_s``), against the linear interpolation a joint trajectory controller follows.
        """
        commands = self.commands_since(since_s)
        worst, where = 0.0, "no sample compared"
        for i, cmd in enumerate(commands):
            times = [0.0] + [p.time_from_start.to_sec() for p in cmd.msg.points]
            for j, joint in enumerate(cmd.msg.joint_names):
                if joint not in cmd.start:
                    continue
                later = [c.received_s for c in commands[i + 1 :] if joint in c.msg.joint_names]
                end = min(later + [until_s])
                values = [cmd.start[joint]] + [p.positions[j] for p in cmd.msg.points]
                for t, state in self.states_between(cmd.received_s, end):
                    if joint in state:
                        error = abs(state[joint] - np.interp(t - cmd.received_s, times, values))
                        if error > worst:
                            worst, where = error, f"{joint} at {t - cmd.received_s:.2f} s"
        return worst, where


class ClaimsRecorder:
    """Every /robot/claims message with its receive time; ``on_claim`` callbacks see each one."""

    def __init__(self, topic: str = "/robot/claims") -> None:
        self._lock = threading.Lock()
        self.claims: list[tuple[float, PartClaim]] = []
        self.callbacks: list[Callable[[PartClaim], None]] = []
        self._sub = rospy.Subscriber(topic, PartClaim, self._on_claim, queue_size=50)

    def _on_claim(self, msg: PartClaim) -> None:
        with self._lock:
            self.claims.append((rospy.get_time(), msg))
            callbacks = list(self.callbacks)
        for cb in callbacks:
            cb(msg)

    def of(self, role: str, since_s: float = 0.0) -> list[tuple[float, PartClaim]]:
        with self._lock:
            return [(t, m) for t, m in self.claims if m.role == role and t >= since_s]

    def first_holding(self, role: str, part: str, since_s: float) -> tuple[float, PartClaim] | None:
        return next(((t, m) for t, m in self.of(role, since_s) if part in m.parts), None)

    def latest(self, role: str) -> PartClaim | None:
        claims = self.of(role)
        return claims[-1][1] if claims else None


class LogRecorder:
    """The ``/rosout`` lines of the nodes ``names``, with their receive times."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = frozenset(names)
        self.said: list[tuple[float, str]] = []
        self._sub = rospy.Subscriber("/rosout", Log, self._on_log, queue_size=100)

    def _on_log(self, msg: Log) -> None:
        if msg.name in self.names:
            self.said.append((rospy.get_time(), f"{msg.name}: {msg.msg}"))

    def since(self, t_s: float) -> list[str]:
        return [text for t, text in list(self.said) if t >= t_s]


class StandIn:
    """Claims parts on /robot/claims as ``role`` would, renewed every 0.5 s while it holds some."""

    def __init__(self, role: str, topic: str = "/robot/claims") -> None:
        self.role = role
        self._pub = rospy.Publisher(topic, PartClaim, queue_size=10, latch=True)
        self._msg = PartClaim(role=role, node=rospy.get_name(), activity="stand-in")
        self._timer = rospy.Timer(rospy.Duration(0.5), self._renew)

    def connections(self) -> int:
        return self._pub.get_num_connections()

    def claim(self, parts: Sequence[str], yielded: Sequence[str] = ()) -> float:
        """Publish the claim now; returns its stamp, taken just before it is published (a
        subscriber may act on it before ``publish`` returns)."""
        self._msg = PartClaim(
            role=self.role,
            node=rospy.get_name(),
            parts=list(parts),
            yielded=list(yielded),
            activity="stand-in",
        )
        self._msg.header.stamp = rospy.Time.now()
        self._pub.publish(self._msg)
        return self._msg.header.stamp.to_sec()

    def _renew(self, _event: object) -> None:
        if self._msg.parts and not rospy.is_shutdown():
            self._pub.publish(self._msg)

    def close(self) -> None:
        self._timer.shutdown()
        self.claim(())


def rosrun(package: str, test_name: str, test_class: type[unittest.TestCase]) -> None:
    """``rostest.rosrun``, with each skipped test written as ``<skipped message=...>``."""
    import rostest
    from rosunit import xmlrunner

    result_class, info_class = xmlrunner._XMLTestResult, xmlrunner._TestInfo

    def add_skip(self, test, reason) -> None:
        unittest.TestResult.addSkip(self, test, reason)
        self._skip_reason = reason

    stop_test = result_class.stopTest

    def stop(self, test) -> None:
        stop_test(self, test)
        reason = getattr(self, "_skip_reason", None)
        if reason is not None and self._tests:
            self._tests[-1]._skipped = reason
        self._skip_reason = None

    to_xml = info_class.xml

    def info_xml(self):
        testcase = to_xml(self)
        reason = getattr(self, "_skipped", None)
        if reason is not None:
            ET.SubElement(testcase, "skipped", message=str(reason)).text = str(reason)
        return testcase

    result_class.addSkip, result_class.stopTest, info_class.xml = add_skip, stop, info_xml
    rostest.rosrun(package, test_name, test_class)
