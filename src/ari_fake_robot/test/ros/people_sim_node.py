#!/usr/bin/env python3
"""Test driver of people.test: a world's people, seen from a fixed camera, published per REP-155.

The same three parts the fake ARI runs in its timer (PeopleSimulation, Perception,
PeoplePublisher), without the rest of the robot, so the people tests need no base or joints.
Params: ~world (path), ~people (config/people.yaml), ~camera_pose [x, y, yaw] (map, default
origin), ~robot_radius_m (0.3), ~rate_hz (20), ~seed (0), /humans/reference_frame (map).
"""

import numpy as np
import rospy
from ari_fake_robot.people_params import PeopleConfig
from ari_fake_robot.people_sim import PeopleSimulation
from ari_fake_robot.perception import Perception
from ari_fake_robot.ros_people_publisher import PeoplePublisher
from spring_common.ros_node import init_node
from spring_common.world import load_world


def main() -> None:
    init_node("people_sim")
    world = load_world(rospy.get_param("~world"))
    cfg = PeopleConfig.from_params(rospy.get_param("~people", {}))
    camera = [float(v) for v in rospy.get_param("~camera_pose", [0.0, 0.0, 0.0])]
    robot_r = float(rospy.get_param("~robot_radius_m", 0.3))
    rng = np.random.default_rng(int(rospy.get_param("~seed", 0)))
    people = PeopleSimulation(world, cfg.sim, rng)
    perception = Perception(cfg.perception, rng)
    publisher = PeoplePublisher(cfg.publisher, rospy.get_param("/humans/reference_frame", "map"))
    t0 = rospy.get_time()
    last = [0.0]

    def tick(_event) -> None:
        t = rospy.get_time() - t0
        people.step(t, max(0.0, t - last[0]), camera[:2], robot_r)
        last[0] = t
        obs = perception.observe(t, camera, people.ground_truth())
        publisher.publish(rospy.Time.now(), obs, people.groups(), people.pop_speech())

    rospy.Timer(rospy.Duration(1.0 / float(rospy.get_param("~rate_hz", 20.0))), tick)
    rospy.on_shutdown(publisher.close)
    rospy.spin()


if __name__ == "__main__":
    main()
