# What the robot is doing socially and why, on /interaction_manager/interaction_state.
std_msgs/Header header
string summary              # one readable line, e.g. "approach_and_greet: approaching person p7: ..."
string[] running_plans      # names of the running plans
TaskState[] tasks           # running actions with their explanations
string last_event           # the latest social or dialogue event, readable ("" if none yet)
bool autonomous             # the planner starts interactions itself (stack.launch autonomous:=true)
string[] external_goals     # goals of other clients running now: "/behaviour/<server>: <goal id>"
float32 hold_remaining_s    # no new interaction is started for this long yet (s); inf while such goals
                            # run, 0: no hold
string hold_reason          # why the planner holds, readable ("" when it does not)
