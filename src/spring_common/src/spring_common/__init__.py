"""Shared Python library of the workspace.

Robot model from the robot description, validated configuration, ROS4HRI people listener,
test helpers.
"""
