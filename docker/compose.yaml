# The full stack in the container, the monitor reachable from the host:
#   docker compose -f docker/compose.yaml up            (builds the image first if it is missing)
#   WORLD=waiting_room_demo AUTONOMOUS=false CONTROLLER=rl docker compose -f docker/compose.yaml up
# The monitor prints its URL and token in the log (docker compose -f docker/compose.yaml logs);
# it serves http://127.0.0.1:${SPRING_MONITOR_PORT:-8090}/ on the host itself (host networking).
# For the two-computer set-up set ROS_IP to this computer's address on the robot's network (the
# README's Container section).
services:
  spring:
    image: ${SPRING_IMAGE:-spring-nvb}
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        SPRING_TORCH: ${SPRING_TORCH:-cpu}
    # host networking: the master, the nodes and the monitor are on the host's own interfaces,
    # as ROS 1 needs (every node is reached on its own port)
    network_mode: host
    environment:
      WORLD: ${WORLD:-waiting_room}
      AUTONOMOUS: ${AUTONOMOUS:-true}
      CONTROLLER: ${CONTROLLER:-mpc}
      ROS_MASTER_URI: ${ROS_MASTER_URI:-http://127.0.0.1:11311}
      ROS_IP: ${ROS_IP:-127.0.0.1}
      SPRING_MONITOR_PORT: ${SPRING_MONITOR_PORT:-8090}
      SPRING_MONITOR_TOKEN: ${SPRING_MONITOR_TOKEN:-}
    init: true     # roslaunch gets Ctrl-C / docker stop as SIGINT through a real init
    stop_signal: SIGINT
    stop_grace_period: 20s
