# The monitoring web application (nodes/monitor.py), loaded as ~ parameters of the monitor node.
host: 127.0.0.1                  # interface to bind (default 127.0.0.1); 0.0.0.0 exposes it to the network
port: 8090                       # TCP port (default 8090); 0 picks a free one
port_fallback: true              # the port is taken: serve on a free one, printed at start (default true)
token: ""                        # token for reads and overrides (default "": SPRING_MONITOR_TOKEN, else a
                                 # random one printed on the node's terminal, never logged); >= 8 chars.
                                 # A value here is readable by every node: prefer the environment
allowed_hosts: []                # Host header values accepted besides 127.0.0.1:PORT, localhost:PORT and
                                 # host:PORT, e.g. [ari-monitor.local:8090] with host 0.0.0.0 (default [])
max_event_streams: 8             # live event streams (open pages) at once; one more is answered 503 (default 8)
scene_rate_hz: 10.0              # robot, gaze and people sampling rate (Hz, default 10)
push_period_s: 0.1               # server-sent events: at most one push per this period (s, default 0.1)
keepalive_s: 10.0                # server-sent events: keepalive comment period (s, default 10)
stale_after_s: 1.0               # robot/gaze transforms older than this are not drawn (s, default 1)
max_explanations: 50             # interaction-state explanations kept, newest first (default 50)
max_utterances: 50               # utterances kept per list (default 50)
max_overrides: 20                # override outcomes kept, newest first (default 20)
call_timeout_s: 5.0              # how long an override waits for the manager's services (s, default 5)
manager_timeout_s: 3.0           # no plan status for this long: manager shown disconnected (s, default 3)
plans_dir: ""                    # plan files, to draw every place of a net (default "": this package's plans/)
interaction_plan: approach_and_greet   # plan "start interaction" starts (default approach_and_greet)
conversation_plan: approach_and_greet  # plan "start conversation" starts (default approach_and_greet)
person_argument: target          # the plans' argument taking the person id (default target)
nav_goal_topic: /social_mpc/goal # navigation goal, geometry_msgs/PoseStamped (default /social_mpc/goal)
nav_path_topic: /social_mpc/path # navigation path, nav_msgs/Path (default /social_mpc/path)
perception_stale_after_s: 2.0    # a learned network's output (social_perception's willingness, engagement,
                                 # addressee) older than this is shown stale, greyed (s, default 2)
