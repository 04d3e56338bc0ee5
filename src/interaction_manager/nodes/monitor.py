#!/usr/bin/env python3
"""The monitoring web application: serves the page and its live data (monitor/ros_monitor.py).

The page's URL (without the token) is logged and set as ``~url``; the token, and the URL that
opens the page signed in, are printed on this process's own terminal only (roslaunch shows it
with output="screen"), never through rospy's log, which every node can read on /rosout.
"""

import sys

import rospy
from interaction_manager.monitor.config import MonitorConfig
from interaction_manager.monitor.ros_monitor import MonitorNode
from spring_common.ros_node import init_node


def main() -> None:
    init_node("monitor")
    params = rospy.get_param("~", {})
    params.pop("url", None)  # our own output, left by a previous run: not a setting
    if params.get("token"):
        rospy.delete_param("~token")  # read once; not left on the parameter server
    config = MonitorConfig.from_params(params)
    try:
        node = MonitorNode(config)
    except OSError as err:
        rospy.logfatal(
            f"monitor: cannot serve on {config.host}:{config.port}: {err.strerror}; "
            "choose another host or port (monitor.launch host:=... port:=...)"
        )
        sys.exit(1)
    rospy.on_shutdown(node.close)
    rospy.set_param("~url", node.url)  # the bound address (port 0 picks one): for tests and tools
    where = "" if node.config.loopback else f" (bound to {config.host}: reachable from the network)"
    if node.server.port_was_taken:
        rospy.logwarn(f"monitor: port {config.port} is taken; serving on a free port instead")
    rospy.loginfo(f"monitor: {node.url}{where} (the token is printed on the monitor's terminal)")
    print(
        f"\nmonitor: open {node.server.login_url}\n"
        f"monitor: (page {node.url}, token {node.config.token})\n",
        flush=True,
    )
    rospy.spin()


if __name__ == "__main__":
    main()
