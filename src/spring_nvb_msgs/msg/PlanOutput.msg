# An output a running plan emitted (its `emit:` field), on /interaction_manager/plan_outputs.
std_msgs/Header header
string plan    # plan name
string key     # output name
string value   # value, as JSON
