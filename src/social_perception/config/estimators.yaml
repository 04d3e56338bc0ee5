# The interaction manager's learned estimators (social_perception.ros_estimators), loaded by
# launch/perception.launch under /social_perception/learned_estimators. Every key is optional
# (the value here is its default) and checked: an unknown key stops the social state node, naming it.
# hri_ns and the *_topic names are also where the perception nodes publish (and hri_ns where they
# read ROS4HRI), and what the monitor reads: rename a topic here, for all of them.
stale_after_s: 1.0             # a network's output older than this is not used: fallback (s, default 1)
greet_min_p: 0.5               # intent: willingness "greet" with at least this probability wants to
                               # interact (0..1, default 0.5)
greet_hold_s: 1.5              # intent: ... once it has said greet this long on end (s, default 1.5; the
                               # geometric estimator holds its conditions 2 s): one frame's greet, as
                               # when someone walks up behind a person, is not enough
release_s: 2.0                 # intent: still wants to interact this long after the last "greet" (s, default 2)
max_people: 50                 # latest outputs kept at most, the oldest dropped (default 50)
hri_ns: /humans                # ROS4HRI's namespace (absolute; default /humans)
willingness_topic: willingness # under /humans/persons/<id>/ (relative; default willingness)
engagement_value_topic: engagement_value             # (default engagement_value)
engagement_level_topic: learned/engagement_status    # (default learned/engagement_status: the
                               # social state node owns engagement_status)
addressee_topic: addressee     # (default addressee)
