# An empty 10 m x 10 m test room: walls only, the robot at the centre, a few people placed for
# tests (one ahead facing the robot, one to its left, a group of two behind it). Nothing moves.
name: empty_room
bounds: [-5.0, -5.0, 5.0, 5.0]
resolution: 0.05
walls:
  - {points: [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]], thickness: 0.1}
places:
  centre: [0.0, 0.0, 0.0]
  front: [2.0, 0.0, 0.0]
  corner: [3.5, 3.5, 0.7854]
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: t1                               # 2.5 m ahead, facing the robot
    pose: [2.5, 0.0, 3.1416]
  - id: t2                               # 3 m to the left, facing the robot
    pose: [0.0, 3.0, -1.5708]
  - id: t3                               # group g1 behind the robot
    pose: [-3.0, -2.0, 0.0]
  - id: t4
    pose: [-2.0, -2.0, 3.1416]
groups:
  - id: g1
    members: [t3, t4]
