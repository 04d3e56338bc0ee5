# What the robot is doing socially and why, on /interaction_manager/interaction_state.
std_msgs/Header header
string summary              # one readable line, e.g. "approach_and_greet: approaching person p7: ..."
string[] running_plans      # names of the running plans
TaskState[] tasks           # running actions with their explanations
string last_event           # the latest social or dialogue event, readable ("" if none yet)
