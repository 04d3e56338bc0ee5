"""The monitoring web application (ROS-free core).

- :mod:`.config`: the node's parameters as a validated, frozen dataclass;
- :mod:`.state`: the versioned, thread-safe model the page shows (scene, planner, conversation,
  overrides), and :mod:`.views` that turn plain data into its JSON sections;
- :mod:`.overrides`: validation of the override requests against the current state;
- :mod:`.server`: the HTTP server (page, JSON endpoints, server-sent events, token check).

The ROS adapter is :mod:`.ros_monitor` (imports rospy; not imported here).
"""
