#!/usr/bin/env python3
"""rostest client of check_robot_*.test: runs `rosrun spring_bringup check_robot.py` against the
fake ARI once it is up, and reads its table. ~missing (a topic name, default none): the launch
file removed that interface, which must be the one failing line, with its advice. ~warn (names,
default none): the lines that must be warnings (the optional ones the launch file leaves out:
the head camera's, the camera being off), every other line ok or the one failing."""

import subprocess
import unittest
from pathlib import Path

import rospkg
import rospy
import rostest
import yaml
from spring_common.ros_node import init_node
from spring_common.testing import wait_for

from hri_msgs.msg import IdsList

T = 30.0  # timeout of the wait for the fake ARI and of the check (s)


def table_rows(output: str) -> list[str]:
    """The table's lines (after its header, up to the first blank line)."""
    lines = output.splitlines()
    return lines[1:lines.index("")] if "" in lines else lines[1:]


class TestCheckRobot(unittest.TestCase):
    def test_check_robot(self):
        tracked: list[IdsList] = []
        rospy.Subscriber("/humans/persons/tracked", IdsList, tracked.append, queue_size=1)
        wait_for(lambda: tracked and tracked[-1].ids, T, "a person tracked by the fake ARI")
        done = subprocess.run(["rosrun", "spring_bringup", "check_robot.py"], text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=T)
        output = done.stdout
        rows = table_rows(output)
        self.assertGreater(len(rows), 30, output)
        missing = rospy.get_param("~missing", "")
        warn = sorted(rospy.get_param("~warn", []))
        self.assertEqual(sorted(r.split()[2] for r in rows if r.startswith("warn ")), warn,
                         output)
        if not missing:
            self.assertEqual(done.returncode, 0, output)
            self.assertEqual([r for r in rows if r.split()[0] not in ("OK", "warn")], [], output)
            return
        self.assertEqual(done.returncode, 1, output)
        failing = [r.split() for r in rows if r.startswith("FAIL ")]
        self.assertEqual([r[:4] for r in failing], [["FAIL", "topic", missing, "missing"]], output)
        interfaces = Path(rospkg.RosPack().get_path("spring_bringup"), "config", "robot",
                          "interfaces.yaml")
        advice = next(t["advice"] for t in yaml.safe_load(interfaces.read_text())["topics"]
                      if t["name"] == missing)
        self.assertIn(f"FAIL topic {missing} (missing): {advice}", output)


if __name__ == "__main__":
    init_node("check_robot_rostest", anonymous=True)
    rostest.rosrun("spring_bringup", "check_robot", TestCheckRobot)
