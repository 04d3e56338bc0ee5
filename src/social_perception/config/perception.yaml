# social_perception's nodes (willingness_node.py, engagement_node.py, addressee_node.py), loaded
# as each node's ~ parameters by launch/perception.launch. Every key is optional (the value here
# is its default, as in node_config.py) and checked: an unknown key or a bad value stops the node,
# naming it. The checkpoint is perception.launch's argument (default: the shipped models/<name>.pt).
# ROS4HRI's namespace and the output topics' names are in config/estimators.yaml (hri_ns,
# *_topic), which the nodes read as the learned estimators and the monitor do: one name for
# publisher and subscribers.
image_topic: /head_front_camera/color/image_raw  # the head camera's image (sensor_msgs/Image, rgb8 or bgr8);
                               # the fake ARI's camera.topic_ns + /image_raw, PAL's ARI name (default as here)
tick_hz: 20.0                  # how often settled frames are taken and run (Hz, default 20; the camera: 5)
torch_threads: 1               # torch's intra-op threads (default 1: the nodes share a 2-core machine)
warn_every_s: 10.0             # throttle of the warnings about bad input (s, default 10)
retry_checkpoint_s: 10.0       # a missing checkpoint is looked for again this often (s, default 10)
online:                        # buffering (social_perception.online)
  settle_s: 0.05               # a frame is used this long after its image came, its ROIs with it (s, default 0.05)
  max_pending: 4               # frames waiting for their ROIs at most, the oldest dropped (default 4)
  forget_after_s: 3.0          # a person in no frame for this long is forgotten (s, default 3)
  max_people: 20               # people kept at most, the longest unseen forgotten first (default 20)
