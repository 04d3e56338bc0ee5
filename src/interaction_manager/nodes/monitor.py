#!/usr/bin/env python3
"""The monitoring web application: serves the page and its live data (monitor/ros_monitor.py)."""

import sys

import rospy
from interaction_manager.monitor.config import MonitorConfig
from interaction_manager.monitor.ros_monitor import MonitorNode


def main() -> None:
    rospy.init_node("monitor")
    params = rospy.get_param("~", {})
    params.pop("url", None)  # our own output, left by a previous run: not a setting
    config = MonitorConfig.from_params(params)
    try:
        node = MonitorNode(config)
    except OSError as err:
        rospy.logfatal(
            f"monitor: cannot serve on {config.host}:{config.port}: {err.strerror}; "
            "choose another port (monitor.launch port:=...)"
        )
        sys.exit(1)
    rospy.on_shutdown(node.close)
    rospy.set_param("~url", node.url)  # the bound address (port 0 picks one): for tests and tools
    where = "" if node.config.loopback else f" (bound to {config.host}: reachable from the network)"
    rospy.loginfo(f"monitor: {node.url}{where}")
    rospy.loginfo(
        f"monitor: overrides token {node.config.token} "
        f"(or open {node.url}#token={node.config.token})"
    )
    rospy.spin()


if __name__ == "__main__":
    main()
