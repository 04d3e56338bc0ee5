"""A fake ARI: base and joint kinematics, eyes, occupancy grids and simulated people (ROS4HRI), standing in for the robot and its perception."""
