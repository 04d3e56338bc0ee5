# A list of ROS4HRI ids (face, body, voice or person ids), for instance on /humans/faces/tracked.
std_msgs/Header header
string[] ids
