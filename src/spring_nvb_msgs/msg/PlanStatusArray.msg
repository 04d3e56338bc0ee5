# Every plan of the interaction manager, on /interaction_manager/plans (1 Hz and on change).
std_msgs/Header header
PlanStatus[] plans
