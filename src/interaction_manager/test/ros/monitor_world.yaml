# A small world for the monitor's browser test (tests/test_monitor_browser.py): everyone stands
# in the robot's field of view; p2 walks back and forth for ever, so the page has motion to show.
name: monitor_test
bounds: [-3.0, -3.0, 6.0, 3.0]
walls:
  - {points: [[-3, -3], [6, -3], [6, 3], [-3, 3], [-3, -3]], thickness: 0.1}
obstacles:
  - {name: desk, polygon: [[4.6, 1.9], [5.6, 1.9], [5.6, 2.6], [4.6, 2.6]], kind: desk}
places:
  desk: [4.0, 1.6, 0.0]
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: p1
    pose: [2.5, 1.2, -2.6]
    posture: sitting
  - id: p2
    pose: [3.2, -1.3, 1.5708]
    motion: {type: waypoints, waypoints: [[3.2, 1.3], [3.2, -1.3]], speed_mps: 0.8, loop: true}
  - id: p3
    pose: [4.6, -0.5, 3.1416]
  - id: p4
    pose: [4.6, 0.5, 3.1416]
groups:
  - id: g1
    members: [p3, p4]
