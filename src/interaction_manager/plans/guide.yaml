# Lead a person to a named place of the world, checking that they follow.
# A guided person walks beside or behind the robot, often out of its camera's view: not seeing
# them is "lagging" (distance unknown), not "left"; the plan gives up after give_up_s of it.
name: guide
description: Lead a person to a named place of the world, checking that they follow.
arguments:
  person: null                       # ROS4HRI person id of who is guided (required)
  place: null                        # a named place of the world (world file `places`)
  follow_distance_m: 3.0             # farther than this from the robot: not following (m)
  give_up_s: 30.0                    # not following for this long ends the plan (s)
  wait_at_place_s: 10.0              # arrived without them: wait this long for them (s)
  timeout_s: 120.0                   # navigation timeout (s)
knowledge:
  looked_back: false                 # turned round at the place to find the person
places: [start, told, guiding, lagging, watching, arrived, done, failed]
initial_marking: {start: 1}
terminal: {done: succeeded, failed: failed}
transitions:
  - name: unknown_place
    inputs: [start]
    guard: "len(place(place)) != 3"
    outputs: [failed]
    explain: "no place named '${place}' in the world; places: ${places}"
  - name: not_here
    inputs: [start]
    guard: "len(place(place)) == 3 and not present(person)"
    outputs: [failed]
    explain: "person ${person} is not present"
  - name: tell
    inputs: [start]
    guard: "len(place(place)) == 3 and present(person)"
    action: {kind: say, text: "Please follow me to the ${words(place)}.", to: "${person}"}
    outcomes: {succeeded: told, failed: told}
    explain: "telling ${person} to follow to the ${place}"
  - name: lead
    inputs: [told]
    outputs: [guiding, watching]
    action:
      kind: navigate
      target_type: person
      target_id: "${person}"
      mode: guide
      pose: "${place(place)}"
      timeout: "${timeout_s}"
    outcomes: {succeeded: arrived, failed: failed}
    explain: "guiding person ${person} to the ${place} at ${place(place)}"
  # Concurrently: the head keeps the person in the camera's view (they walk beside or behind);
  # when the look ends (lost from view, head at its limit) it tries again a second later.
  - name: watch
    inputs: [watching]
    after_s: 1.0
    action: {kind: look_at, target_type: person, target_id: "${person}", track: true,
             timeout: "${timeout_s}"}
    outcomes: {succeeded: watching, failed: watching}
    explain: "keeping an eye on ${person} while guiding"
  - name: person_lagging
    inputs: [guiding]
    guard: "distance(person) > follow_distance_m"
    outputs: [lagging]
    action: {kind: say, text: "Please follow me.", to: "${person}"}
    outcomes: {succeeded: [], failed: []}
    explain: "person ${person} is ${whereabouts(person)}, farther than ${follow_distance_m} m: asking them to follow"
  - name: person_caught_up
    inputs: [lagging]
    guard: "distance(person) <= follow_distance_m"
    outputs: [guiding]
    explain: "person ${person} follows again"
  - name: person_gave_up
    inputs: [lagging]
    after_s: "${give_up_s}"
    outputs: [failed]
    explain: "person ${person} did not follow for ${give_up_s} s"
  - name: arrive
    inputs: [arrived, guiding]
    action: {kind: say, text: "Here is the ${words(place)}.", to: "${person}"}
    outcomes: {succeeded: done, failed: done}
    explain: "arrived at the ${place} with ${person}"
  - name: look_back                  # at the place without them in view: turn round once, on
                                     # the side where they were last seen
    inputs: [arrived, lagging]
    guard: "not looked_back"
    outputs: [lagging]
    set: {looked_back: "${True}"}
    action: {kind: navigate, target_type: pose, pose: "${[0.0, 0.0, turn_round_yaw(person)]}",
             frame_id: base_footprint, mode: go_to, timeout: 20.0}
    outcomes: {succeeded: arrived, failed: arrived}
    explain: "at the ${place} without ${person} in view: turning round to find them"
  - name: arrive_alone
    inputs: [arrived, lagging]
    guard: "looked_back"
    after_s: "${wait_at_place_s}"
    outputs: [failed]
    explain: "arrived at the ${place} but ${person} did not follow (waited ${wait_at_place_s} s)"
