# A group of people, on /humans/interactions/groups.
std_msgs/Header header
string group_id
string[] members   # person ids of the group's members
