"""The shared part of the behaviour command-line clients (navigate.py, look_at.py)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import actionlib
import rospy


def run_goal(action: str, action_type: Any, goal: Any, feedback: Callable[[Any], None],
             launch_hint: str) -> Any | None:
    """Send ``goal`` to the ``action`` server with ``feedback`` as its feedback callback; Ctrl-C
    cancels the goal. Returns the result (None if none came). No server after 10 s: exits with
    status 2, saying which launch file to start."""
    client = actionlib.SimpleActionClient(action, action_type)
    if not client.wait_for_server(rospy.Duration(10.0)):
        print(f"no {action} server after 10 s: is {launch_hint} running?", file=sys.stderr)
        raise SystemExit(2)
    client.send_goal(goal, feedback_cb=feedback)
    try:
        client.wait_for_result()
    except KeyboardInterrupt:
        client.cancel_goal()
        client.wait_for_result(rospy.Duration(5.0))
    result = client.get_result()
    if result is None:
        print("no result", file=sys.stderr)
    return result
