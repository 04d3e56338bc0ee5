#!/usr/bin/env python3
"""Send one Navigate goal to /behaviour/navigate and print its feedback and result.

    rosrun social_mpc_nav navigate.py --pose X Y THETA [--frame map|base_footprint]
    rosrun social_mpc_nav navigate.py --person ID [--mode join|follow]
    rosrun social_mpc_nav navigate.py --group ID
    rosrun social_mpc_nav navigate.py --mode guide --person ID --pose X Y THETA
    (every form takes [--timeout S]; 0 = none)

--mode defaults to go_to for a pose and join for a person or group. Exit status 0 when the goal
SUCCEEDED, 1 otherwise, 2 on a usage error or when no server answers. Ctrl-C cancels the goal.
"""

import argparse
import math
import sys

import rospy
from spring_common.ros_cli import run_goal
from spring_common.ros_node import init_node

from spring_nvb_msgs.msg import NavigateAction, NavigateGoal, NavigateResult

STATUS = {v: k for k, v in vars(NavigateResult).items() if k.isupper() and isinstance(v, int)}
MODES = {"go_to": NavigateGoal.MODE_GO_TO, "join": NavigateGoal.MODE_JOIN,
         "follow": NavigateGoal.MODE_FOLLOW, "guide": NavigateGoal.MODE_GUIDE}


def parse(argv: list[str]) -> argparse.Namespace:
    """Arguments; argparse exits with status 2 on a usage error (as do the checks here)."""
    parser = argparse.ArgumentParser(prog="navigate.py", description=__doc__.split("\n")[0])
    parser.add_argument("--pose", nargs=3, type=float, metavar=("X", "Y", "THETA"),
                        help="target pose (m, m, rad) in --frame; for guide: where to lead")
    parser.add_argument("--frame", default="map", help="frame of --pose: map or base_footprint")
    target = parser.add_mutually_exclusive_group()
    target.add_argument("--person", metavar="ID", help="ROS4HRI person id")
    target.add_argument("--group", metavar="ID", help="ROS4HRI group id")
    parser.add_argument("--mode", choices=sorted(MODES), help="default: go_to (pose), join")
    parser.add_argument("--timeout", type=float, default=0.0, help="seconds; 0 = none")
    args = parser.parse_args(argv)
    if args.mode is None:
        args.mode = "go_to" if args.person is None and args.group is None else "join"
    if args.mode == "guide":
        if args.person is None or args.pose is None:
            parser.error("--mode guide needs --person ID and --pose X Y THETA")
    elif args.mode == "follow":
        if args.person is None or args.pose is not None:
            parser.error("--mode follow needs --person ID (and no --pose)")
    elif (args.pose is None) == (args.person is None and args.group is None):
        parser.error("give exactly one target: --pose, --person or --group")
    if not math.isfinite(args.timeout) or args.timeout < 0:
        parser.error(f"--timeout {args.timeout}: must be a finite number >= 0")
    return args


def make_goal(args: argparse.Namespace) -> NavigateGoal:
    goal = NavigateGoal(mode=MODES[args.mode], timeout=args.timeout)
    if args.person is not None:
        goal.target_type, goal.target_id = NavigateGoal.TARGET_PERSON, args.person
    elif args.group is not None:
        goal.target_type, goal.target_id = NavigateGoal.TARGET_GROUP, args.group
    else:
        goal.target_type = NavigateGoal.TARGET_POSE
    if args.pose is not None:
        goal.pose.x, goal.pose.y, goal.pose.theta = args.pose
        goal.frame_id = args.frame
    return goal


def main() -> int:
    args = parse(rospy.myargv(sys.argv)[1:])
    init_node("navigate_cli", anonymous=True, disable_signals=True)

    def feedback(fb) -> None:
        p = fb.robot_pose
        print(f"feedback: distance {fb.distance:6.2f} m, robot at ({p.x:+.2f}, {p.y:+.2f}, "
              f"{p.theta:+.2f})", flush=True)

    result = run_goal("/behaviour/navigate", NavigateAction, make_goal(args), feedback,
                      "social_mpc.launch")
    if result is None:
        return 1
    print(f"result: {STATUS.get(result.status, result.status)}: {result.message}\n"
          f"  distance {result.distance:.2f} m, {result.duration:.2f} s")
    return 0 if result.status == NavigateResult.SUCCEEDED else 1


if __name__ == "__main__":
    sys.exit(main())
