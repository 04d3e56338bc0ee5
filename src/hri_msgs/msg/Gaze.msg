# Who looks at whom. An empty sender or receiver id means the robot.
std_msgs/Header header
string sender
string receiver
