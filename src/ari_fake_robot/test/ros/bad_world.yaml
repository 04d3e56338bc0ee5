# A malformed world (posture 'lying'): the fake ARI must refuse to start, naming file, line, field.
name: bad_world
bounds: [-5.0, -4.0, 5.0, 4.0]
robot:
  pose: [0.0, 0.0, 0.0]
people:
  - id: q1
    pose: [-4.0, 3.0, 0.0]
    posture: lying
