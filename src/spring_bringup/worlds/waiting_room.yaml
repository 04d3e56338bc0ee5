# A hospital waiting room (the default world), 12 m x 10 m. Schema: README.md in this folder.
# The waiting area spans x in [-6, 4]; a corridor (x in [4, 6]) runs along the east side and
# joins it through a 1.6 m doorway at (4, 0). The robot starts on open floor facing the doorway,
# with the standing group g1 ahead on its right.
name: waiting_room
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
  - {t: 6.0, type: arrive, person: p7}
  - {t: 6.0, type: walk_to, person: p7, goal: [0.2, 0.0], speed_mps: 0.9}
  - {t: 8.0, type: look_at_robot, person: p7, duration_s: 10.0}
  - {t: 20.0, type: say, person: p2, text: "Excuse me, robot! Could you come over here?"}
