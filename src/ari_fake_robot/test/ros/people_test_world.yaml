# World of the people rostest (people.test): the camera sits at the origin looking along +x,
# field of view 1.5 rad, range 5 m (set in people.test).
name: people_test
bounds: [-10.0, -10.0, 10.0, 10.0]
walls:
  - {points: [[-10, -10], [10, -10], [10, 10], [-10, 10], [-10, -10]], thickness: 0.1}
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: p_static                 # always in view; speaks every 2 s
    pose: [3.0, 0.0, 3.1416]
  - id: p_sit                    # in view, sitting
    pose: [2.5, -1.2, 1.5708]
    posture: sitting
  - id: p_hidden                 # behind the camera: never tracked
    pose: [-3.0, 0.0, 0.0]
  - id: p_caller                 # behind the camera, 2.7 m away: tracked only while heard speaking
    pose: [-2.5, 1.0, 0.0]
  - id: p_walker                 # walks out of range (5 m) and back, again and again
    pose: [2.0, 1.5, 0.0]
    motion: {type: waypoints, waypoints: [[8.0, 1.5], [2.0, 1.5]], speed_mps: 1.5, loop: true}
  - id: p_g1                     # group g1, in view
    pose: [2.8, -2.4, 0.0]
  - id: p_g2
    pose: [3.8, -2.4, 3.1416]
groups:
  - id: g1
    members: [p_g1, p_g2]
events:
  - {t: 1.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 3.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 5.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 7.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 9.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 11.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 13.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 15.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 20.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 25.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 30.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 40.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 50.0, type: say, person: p_static, text: "Hello robot!"}
  - {t: 6.0, type: say, person: p_caller, text: "Excuse me!"}
  - {t: 16.0, type: say, person: p_caller, text: "Excuse me!"}
  - {t: 26.0, type: say, person: p_caller, text: "Excuse me!"}
  - {t: 36.0, type: say, person: p_caller, text: "Excuse me!"}
  - {t: 46.0, type: say, person: p_caller, text: "Excuse me!"}
  - {t: 56.0, type: say, person: p_caller, text: "Excuse me!"}
