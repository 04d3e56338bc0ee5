#!/usr/bin/env python3
"""Control the interaction manager's plans from a shell.

    rosrun interaction_manager plans.py list
    rosrun interaction_manager plans.py start approach_and_greet target=p7 timeout_s=30
    rosrun interaction_manager plans.py stop approach_and_greet
    rosrun interaction_manager plans.py status [NAME]
    rosrun interaction_manager plans.py send guide follow_distance_m=4.0 [--event E --data k=v]

Exits 0 on success, 1 when the manager refuses (the reason is printed), 2 on a usage error or
when the manager is not running.
"""

import argparse
import sys

import rospy
from spring_common.ros_node import init_node

from spring_nvb_msgs.srv import GetPlanStatus, ListPlans, SendToPlan, StartPlan, StopPlan

NS = "/interaction_manager"


def call(name, srv_type, *args):
    service = f"{NS}/{name}"
    try:
        rospy.wait_for_service(service, timeout=5.0)
        return rospy.ServiceProxy(service, srv_type)(*args)
    except (rospy.ROSException, rospy.ServiceException) as err:
        print(
            f"error: the interaction manager does not answer on {service}: {err}", file=sys.stderr
        )
        sys.exit(2)


def print_status(plans) -> None:
    for p in plans:
        marking = ", ".join(f"{pl}={n}" for pl, n in zip(p.marked_places, p.tokens, strict=False))
        print(f"{p.name:20s} {p.state:10s} {p.explanation}")
        if p.message:
            print(f"{'':20s} message: {p.message}")
        if p.state == "running":
            print(f"{'':20s} marking: {marking or '-'}; args: {', '.join(p.arguments) or '-'}")
        for t in p.tasks:
            print(f"{'':20s} task {t.kind} {t.target}: {t.explanation}")
        for m in p.missing_capabilities:
            print(f"{'':20s} missing: {m}")


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="cmd", required=True)
    sub.add_parser("list", help="the plans and their arguments")
    start = sub.add_parser("start", help="start a plan with key=value arguments")
    start.add_argument("name")
    start.add_argument("args", nargs="*", metavar="key=value")
    stop = sub.add_parser("stop", help="stop a plan (its actions are cancelled)")
    stop.add_argument("name")
    status = sub.add_parser("status", help="status of every plan, or of one")
    status.add_argument("name", nargs="?", default="")
    send = sub.add_parser(
        "send", help="send knowledge (key=value) and/or an event to a running plan"
    )
    send.add_argument("name")
    send.add_argument("facts", nargs="*", metavar="key=value")
    send.add_argument("--event", default="", help="event name")
    send.add_argument("--data", nargs="*", default=[], metavar="key=value", help="event payload")
    a = parser.parse_args(rospy.myargv()[1:])
    init_node("plans_cli", anonymous=True, disable_signals=True)
    if a.cmd == "list":
        r = call("list_plans", ListPlans)
        for name, desc, args, missing in zip(
            r.names, r.descriptions, r.arguments, r.missing_capabilities, strict=False
        ):
            print(f"{name}: {desc}\n    arguments: {args or '-'}")
            if missing:
                print(f"    missing: {missing}")
        return 0
    if a.cmd == "start":
        r = call("start_plan", StartPlan, a.name, a.args)
    elif a.cmd == "stop":
        r = call("stop_plan", StopPlan, a.name)
    elif a.cmd == "send":
        r = call("send", SendToPlan, a.name, a.facts, a.event, a.data)
    else:
        r = call("get_status", GetPlanStatus, a.name)
        if r.success:
            print_status(r.plans)
            return 0
    print(r.message)
    return 0 if r.success else 1


if __name__ == "__main__":
    sys.exit(main())
