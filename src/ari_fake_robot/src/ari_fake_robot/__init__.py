"""A fake ARI standing in for the robot and its perception.

Base and joint kinematics, eyes, occupancy grids and simulated people (ROS4HRI).
"""
