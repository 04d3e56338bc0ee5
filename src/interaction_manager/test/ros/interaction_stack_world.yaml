# The world of the interaction manager's full-stack tests (tests/test_interaction_*.py).
# An open room; the robot starts at the origin facing +x.
#   p1 stands 4 m ahead, facing the robot: the one approached, greeted, and approached then
#      stopped (farther than 2.5 m: never "wants to interact" by itself).
#   p2 comes and goes: present for 9 s of every 20 s (t = 10, 30, 50, ...), 5 m away at the
#      right edge of the camera view: a test starts approaching them as they arrive, and they
#      leave before the robot gets there.
name: interaction_stack_test
bounds: [-3.0, -4.0, 8.0, 4.0]
walls:
  - {points: [[-3, -4], [8, -4], [8, 4], [-3, 4], [-3, -4]], thickness: 0.1}
places:
  corner: [6.0, 2.5, 0.0]
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: p1
    pose: [4.0, 0.5, 3.0172]
  - id: p2
    pose: [5.0, -2.2, 2.7273]
    present: false
events:
  - {t: 10.0, type: arrive, person: p2}
  - {t: 19.0, type: leave, person: p2}
  - {t: 30.0, type: arrive, person: p2}
  - {t: 39.0, type: leave, person: p2}
  - {t: 50.0, type: arrive, person: p2}
  - {t: 59.0, type: leave, person: p2}
  - {t: 70.0, type: arrive, person: p2}
  - {t: 79.0, type: leave, person: p2}
  - {t: 90.0, type: arrive, person: p2}
  - {t: 99.0, type: leave, person: p2}
  - {t: 110.0, type: arrive, person: p2}
  - {t: 119.0, type: leave, person: p2}
  - {t: 130.0, type: arrive, person: p2}
  - {t: 139.0, type: leave, person: p2}
  - {t: 150.0, type: arrive, person: p2}
  - {t: 159.0, type: leave, person: p2}
  - {t: 170.0, type: arrive, person: p2}
  - {t: 179.0, type: leave, person: p2}
  - {t: 190.0, type: arrive, person: p2}
  - {t: 199.0, type: leave, person: p2}
  - {t: 210.0, type: arrive, person: p2}
  - {t: 219.0, type: leave, person: p2}
  - {t: 230.0, type: arrive, person: p2}
  - {t: 239.0, type: leave, person: p2}
  - {t: 250.0, type: arrive, person: p2}
  - {t: 259.0, type: leave, person: p2}
  - {t: 270.0, type: arrive, person: p2}
  - {t: 279.0, type: leave, person: p2}
  - {t: 290.0, type: arrive, person: p2}
  - {t: 299.0, type: leave, person: p2}
  - {t: 310.0, type: arrive, person: p2}
  - {t: 319.0, type: leave, person: p2}
  - {t: 330.0, type: arrive, person: p2}
  - {t: 339.0, type: leave, person: p2}
  - {t: 350.0, type: arrive, person: p2}
  - {t: 359.0, type: leave, person: p2}
  - {t: 370.0, type: arrive, person: p2}
  - {t: 379.0, type: leave, person: p2}
  - {t: 390.0, type: arrive, person: p2}
  - {t: 399.0, type: leave, person: p2}
