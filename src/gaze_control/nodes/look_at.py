#!/usr/bin/env python3
"""Send one LookAt goal and print its feedback and result.

    rosrun gaze_control look_at.py --person p1 [--timeout 5] [--track]
    rosrun gaze_control look_at.py --group g1
    rosrun gaze_control look_at.py --point 1.0 0.5 1.2 [--frame map]

Exit status 0 when the goal SUCCEEDED, 1 otherwise (2: no server). Ctrl-C cancels the goal.
"""

import argparse
import math
import sys

import rospy
from spring_common.ros_cli import run_goal
from spring_common.ros_node import init_node

from spring_nvb_msgs.msg import LookAtAction, LookAtGoal, LookAtResult

STATUS = {v: k for k, v in vars(LookAtResult).items() if k.isupper() and isinstance(v, int)}


def parse(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="look_at.py", description=__doc__.split("\n")[0])
    target = parser.add_mutually_exclusive_group(required=True)
    target.add_argument("--person", metavar="ID", help="ROS4HRI person id")
    target.add_argument("--group", metavar="ID", help="ROS4HRI group id")
    target.add_argument("--point", nargs=3, type=float, metavar=("X", "Y", "Z"),
                        help="a point (m) in --frame")
    parser.add_argument("--frame", default="base_footprint", help="frame of --point")
    parser.add_argument("--timeout", type=float, default=0.0, help="seconds; 0 = none")
    parser.add_argument("--track", action="store_true", help="keep looking until timeout/Ctrl-C")
    return parser.parse_args(argv)


def make_goal(args: argparse.Namespace) -> LookAtGoal:
    goal = LookAtGoal(timeout=args.timeout, track=args.track)
    if args.person is not None:
        goal.target_type, goal.target_id = LookAtGoal.TARGET_PERSON, args.person
    elif args.group is not None:
        goal.target_type, goal.target_id = LookAtGoal.TARGET_GROUP, args.group
    else:
        goal.target_type = LookAtGoal.TARGET_POINT
        goal.point.header.frame_id = args.frame
        goal.point.point.x, goal.point.point.y, goal.point.point.z = args.point
    return goal


def main() -> int:
    args = parse(rospy.myargv(sys.argv)[1:])
    init_node("look_at_cli", anonymous=True, disable_signals=True)

    def feedback(fb) -> None:
        print(f"feedback: pan error {math.degrees(fb.pan_error):+6.1f} deg, "
              f"tilt error {math.degrees(fb.tilt_error):+6.1f} deg", flush=True)

    result = run_goal("/behaviour/look_at", LookAtAction, make_goal(args), feedback, "gaze.launch")
    if result is None:
        return 1
    print(f"result: {STATUS.get(result.status, result.status)}: {result.message}\n"
          f"  pan error {math.degrees(result.pan_error):+.1f} deg, tilt error "
          f"{math.degrees(result.tilt_error):+.1f} deg, {result.duration:.2f} s")
    return 0 if result.status == LookAtResult.SUCCEEDED else 1


if __name__ == "__main__":
    sys.exit(main())
