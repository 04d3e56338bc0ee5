# Which of the robot's parts one node commands now, on the latched topic /robot/claims.
# Every node that commands a part publishes one on each change (its latest is latched); who wins
# a part claimed by several is fixed by /robot/ownership (spring_bringup/config/robot/ownership.yaml).
std_msgs/Header header
string role            # the claimant's role in /robot/ownership: gesture | look_at | gaze_manager | navigation
string node            # its ROS node name, for display
string[] parts         # the parts it commands now: head | eyes | arm_left | arm_right | base
string[] yielded       # parts it would command but has left to a role of higher priority
string activity        # what it does with them, readable, e.g. "gesture 'nod'" ("" when idle)
