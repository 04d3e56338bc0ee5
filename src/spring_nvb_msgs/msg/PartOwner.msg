# Who commands one part of the robot now (an entry of the monitor's ownership table).
string part            # head | eyes | arm_left | arm_right | base
string role            # the role that commands it ("" = nobody)
string node            # that role's node ("" = nobody)
string activity        # what for, readable
string[] waiting       # roles of lower priority that yielded it and take it back afterwards
