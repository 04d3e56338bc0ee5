"""Helpers of the package's rostests: record what the robot did and what it was told.

``Recorder`` keeps every ``/joint_states`` sample and every controller command with its receive
time, so that a test can check that the joints followed the commanded trajectory (as the
controller plays it: linear interpolation from the state at the command's start).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
import rospy
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

CONTROLLERS = ("arm_left_controller", "arm_right_controller", "head_controller")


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
