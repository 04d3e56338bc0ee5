# Test room of gaze_control's rostests: a walker passing in front of the robot (back and forth),
# a second one passing on its left to behind it (where the head camera loses it), a person
# standing ahead-left, and a group of two ahead-right. Everyone starts inside the head camera's
# field of view (86 deg) so that they are tracked from the start.
name: gaze_test
bounds: [-5.0, -5.0, 5.0, 5.0]
resolution: 0.05
walls:
  - {points: [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]], thickness: 0.1}
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: w1                               # walks across 2.5 m ahead, right to left and back
    pose: [2.5, -1.8, 1.5708]
    motion: {type: waypoints, waypoints: [[2.5, -1.8], [2.5, 1.4]], speed_mps: 0.6, loop: true}
  - id: w2                               # walks from ahead-left to behind the robot and back
    pose: [3.2, 2.2, 3.1416]
    motion: {type: waypoints, waypoints: [[3.2, 2.2], [-3.0, 2.2]], speed_mps: 1.0, loop: true}
  - id: s1                               # stands ahead-left (about 35 deg), facing the robot
    pose: [1.4, 1.0, -2.5]
  - id: a1                               # group g1, ahead-right (about -25 deg)
    pose: [3.6, -1.2, 3.1416]
  - id: a2
    pose: [3.6, -2.2, 3.1416]
groups:
  - id: g1
    members: [a1, a2]
