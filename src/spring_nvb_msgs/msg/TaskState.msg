# A behaviour action a plan of the interaction manager is running, and why.
string plan            # plan name
string request_id      # unique id of the action: "<plan>/<transition>#<n>"
string kind            # navigate | look_at | gesture | say | wait | start_plan | stop_plan
string target          # person, group, place or text it is about ("" if none)
string explanation     # why it runs, e.g. "approaching person p7: facing the robot within 2.5 m for 2 s"
time started           # when the plan started it
