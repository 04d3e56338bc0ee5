# The waiting room of waiting_room.yaml with the timeline of the full-stack demo
# (src/interaction_manager/nodes/demo_scenario.py; owned by interaction_manager).
# The robot starts at (-1, 0) facing the doorway; its events start at t = 30 s, once the stack
# is up (navigation compiles its MPC first), spaced so that each interaction can end before the
# next begins (the manager would queue them anyway):
#   t=30  p7 walks in from the corridor and stops 1.9 m in front of the robot, looking at it
#         -> approach_and_greet p7 (wants to interact: standing, facing the robot within 2.5 m);
#         at t=50 p7 walks back out
#   t=60  p3 (group g1, the member nearest ARI's line of sight) calls the robot, again at t=66
#         -> join_group g1 (ARI stands in the group's circle)
#   t=85  p4, in the group, asks for the reception desk, again at t=91, and walks there
#         slowly from t=87 (to ARI's right at the desk)
#         -> guide p4 to reception_desk
# People are heard only while ARI perceives them (ROS4HRI voices belong to tracks) and its head
# glances aside now and then (the idle plan): so each request is said twice; the manager acts on
# the first it hears and ignores the repeat while that interaction runs.
name: waiting_room_demo
bounds: [-6.0, -5.0, 6.0, 5.0]
resolution: 0.05
walls:
  - {points: [[-6, -5], [6, -5], [6, 5], [-6, 5], [-6, -5]], thickness: 0.1}   # outer walls
  - {points: [[4, -5], [4, -0.8]], thickness: 0.1}     # corridor wall, south of the doorway
  - {points: [[4, 0.8], [4, 5]], thickness: 0.1}       # corridor wall, north of the doorway
obstacles:
  - {name: reception_desk, kind: desk, polygon: [[1.5, 3.6], [3.5, 3.6], [3.5, 4.4], [1.5, 4.4]]}
  # front row of chairs (0.5 m x 0.5 m, facing north)
  - {name: chair_1, kind: chair, polygon: [[-5.25, -3.2], [-4.75, -3.2], [-4.75, -2.7], [-5.25, -2.7]]}
  - {name: chair_2, kind: chair, polygon: [[-4.65, -3.2], [-4.15, -3.2], [-4.15, -2.7], [-4.65, -2.7]]}
  - {name: chair_3, kind: chair, polygon: [[-4.05, -3.2], [-3.55, -3.2], [-3.55, -2.7], [-4.05, -2.7]]}
  - {name: chair_4, kind: chair, polygon: [[-3.45, -3.2], [-2.95, -3.2], [-2.95, -2.7], [-3.45, -2.7]]}
  - {name: chair_5, kind: chair, polygon: [[-2.85, -3.2], [-2.35, -3.2], [-2.35, -2.7], [-2.85, -2.7]]}
  # back row, against the south wall
  - {name: chair_6, kind: chair, polygon: [[-5.25, -4.9], [-4.75, -4.9], [-4.75, -4.4], [-5.25, -4.4]]}
  - {name: chair_7, kind: chair, polygon: [[-4.65, -4.9], [-4.15, -4.9], [-4.15, -4.4], [-4.65, -4.4]]}
  - {name: chair_8, kind: chair, polygon: [[-4.05, -4.9], [-3.55, -4.9], [-3.55, -4.4], [-4.05, -4.4]]}
  - {name: chair_9, kind: chair, polygon: [[-3.45, -4.9], [-2.95, -4.9], [-2.95, -4.4], [-3.45, -4.4]]}
  - {name: chair_10, kind: chair, polygon: [[-2.85, -4.9], [-2.35, -4.9], [-2.35, -4.4], [-2.85, -4.4]]}
  - {name: plant, kind: plant, polygon: [[-5.7, 4.3], [-5.3, 4.3], [-5.1, 4.5], [-5.3, 4.7], [-5.7, 4.7]]}
  - {name: water_dispenser, kind: appliance, polygon: [[3.4, -4.9], [3.9, -4.9], [3.9, -4.5], [3.4, -4.5]]}
places:
  reception_desk: [2.5, 2.9, 1.5708]     # in front of the desk, facing it
  entrance: [3.2, 0.0, 0.0]              # inside the doorway to the corridor, facing it
  waiting_area: [-3.8, -1.75, -1.5708]   # in front of the chairs, facing them, 1.2 m from p1
  robot_home: [-1.0, 0.0, 0.0]           # the robot's start
robot:
  pose: [-1.0, 0.0, 0.0]
people:
  - id: p1                               # a patient seated on chair_3
    pose: [-3.8, -2.95, 1.5708]
    posture: sitting
  - id: p2                               # group g1, standing ahead-right of the robot (centre (2.0, -1.2))
    pose: [1.35, -1.2, 0.0]
  - id: p3
    pose: [2.33, -0.64, -2.0944]
  - id: p4
    pose: [2.33, -1.76, 2.0944]
  - id: p5                               # walks a loop in the north of the room
    pose: [-4.0, 2.0, 0.0]
    motion: {type: waypoints, waypoints: [[0.5, 2.0], [0.5, 3.0], [-4.0, 3.0], [-4.0, 2.0]], speed_mps: 0.8, loop: true}
  - id: p6                               # crosses the room past the robot, by social force
    pose: [3.0, 1.2, 3.1416]
    motion: {type: social_force, goal: [-5.0, -1.2], speed_mps: 1.0}
  - id: p7                               # arrives from the corridor later, comes to the robot
    pose: [5.0, 0.0, 3.1416]
    present: false
groups:
  - id: g1
    members: [p2, p3, p4]
events:
  - {t: 30.0, type: arrive, person: p7}
  - {t: 30.0, type: walk_to, person: p7, goal: [0.9, 0.0], speed_mps: 0.9}
  - {t: 32.0, type: look_at_robot, person: p7, duration_s: 16.0}
  - {t: 50.0, type: walk_to, person: p7, goal: [5.2, 0.0], speed_mps: 0.9}
  - {t: 57.0, type: leave, person: p7}
  - {t: 60.0, type: say, person: p3, text: "Excuse me, robot! Could you come over here?"}
  - {t: 66.0, type: say, person: p3, text: "Robot, please come over here!"}
  - {t: 85.0, type: say, person: p4, text: "Could you show me the way to the reception desk?"}
  - {t: 91.0, type: say, person: p4, text: "Where is the reception desk?"}
  - {t: 87.0, type: walk_to, person: p4, goal: [3.5, 2.7], speed_mps: 0.5}
