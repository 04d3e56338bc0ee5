# Test room of gesture_generation's rostests: one person ahead-left, inside the head camera's
# field of view (86 deg) so that the fake perception tracks them (TF person_p1) from the start.
name: gesture_room
bounds: [-5.0, -5.0, 5.0, 5.0]
resolution: 0.05
walls:
  - {points: [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]], thickness: 0.1}
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: p1                               # 2.6 m away, about 38 deg to the left, facing the robot
    pose: [2.0, 1.6, -2.47]
