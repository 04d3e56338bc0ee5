# The state of one plan (Petri net) of the interaction manager.
string name                      # plan name
string description               # what the plan does
string state                     # idle (never started) | running | succeeded | failed | stopped
string message                   # why it ended (failure cause), "" while running
string explanation               # the latest transition's explanation
string[] arguments               # start arguments, "key=value"
string[] marked_places           # places holding tokens ...
uint16[] tokens                  # ... and how many (same order)
TaskState[] tasks                # its running actions
string[] missing_capabilities    # capabilities it uses that are not available, with why
time started
time ended                       # zero while running
