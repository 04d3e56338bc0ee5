"""Ending an actionlib goal the same way in every behaviour server."""

from __future__ import annotations

from typing import Any

import actionlib
import rospy


def end_goal(
    server: actionlib.SimpleActionServer, node: str, status: str, result: Any, message: str
) -> None:
    """Ends the current goal of ``server`` from the result's status name and logs it.

    ``status`` "SUCCEEDED" sets it succeeded, "PREEMPTED" preempted, anything else aborted (the
    result's own status code says why); the message is the goal status text clients see.
    """
    log = rospy.loginfo if status in ("SUCCEEDED", "PREEMPTED") else rospy.logwarn
    log("%s: goal %s: %s", node, status, message)
    if status == "SUCCEEDED":
        server.set_succeeded(result, message)
    elif status == "PREEMPTED":
        server.set_preempted(result, message)
    else:
        server.set_aborted(result, message)
