# World of the fake ARI's rostests: a 10 m x 8 m room, the robot at the origin facing +x, a box
# ahead (its near face at x = 2.5) to drive into, one person far away at the back.
name: fake_ari_world
bounds: [-5.0, -4.0, 5.0, 4.0]
resolution: 0.05
walls:
  - {points: [[-5, -4], [5, -4], [5, 4], [-5, 4], [-5, -4]], thickness: 0.1}
obstacles:
  - {name: box, kind: box, polygon: [[2.5, -1.0], [3.5, -1.0], [3.5, 1.0], [2.5, 1.0]]}
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: q1
    pose: [-4.0, 3.0, 0.0]
