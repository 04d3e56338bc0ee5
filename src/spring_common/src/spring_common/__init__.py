"""Shared Python library of the workspace: robot model from the robot description, validated configuration, ROS4HRI people listener, test helpers."""
