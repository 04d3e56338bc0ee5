# docker compose -f docker/compose.yaml up
services:
  spring:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: ["./spring", "launch", "waiting_room"]
    environment:
      ROS_MASTER_URI: http://127.0.0.1:11311
    network_mode: host
