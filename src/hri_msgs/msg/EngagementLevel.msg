# Engagement of a person with the robot, on /humans/persons/<id>/engagement_status.
std_msgs/Header header
uint8 UNKNOWN=0      # no information
uint8 DISENGAGED=1   # has not looked toward the robot
uint8 ENGAGING=2     # started to look toward the robot
uint8 ENGAGED=3      # fully engaged with the robot
uint8 DISENGAGING=4  # started to look away
uint8 level
