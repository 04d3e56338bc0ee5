# Join a person who wants to interact, look at them and wave (concurrently), then greet, then
# stay in the conversation with the conversation gaze planner driving the gaze.
name: approach_and_greet
description: >-
  Join a person who wants to interact, look at them and wave (at once), then greet; then take
  part in the conversation (the conversation gaze planner drives the gaze) until it goes quiet,
  the person leaves or another plan takes over.
arguments:
  target: null                       # ROS4HRI person id (required)
  greeting: "Hello! I am ARI. How can I help you?"   # what the robot says
  timeout_s: 60.0                    # navigation timeout (s)
  face_height_m: 1.5                 # where to look for the face of someone out of view (m)
  quiet_s: 6.0                       # the conversation is over once no one spoke this long (s)
  max_conversation_s: 180.0          # and at the latest this long after the greeting (s)
  handover_intents: [guide_request, goodbye]   # intents that end the conversation at once
places: [start, with_person, approaching, tracking, track_lost, near, to_look, look_again, to_wave,
         look_done, wave_done, conversing, gazing, talk_clock, done, failed, lost]
initial_marking: {start: 1}
terminal: {done: succeeded, failed: failed, lost: failed}
transitions:
  - name: not_here
    inputs: [start]
    guard: "not present(target)"
    outputs: [failed]
    explain: "person ${target} is not present"
  - name: approach
    inputs: [start]
    guard: "present(target)"
    outputs: [with_person, approaching, tracking]
    action: {kind: navigate, target_type: person, target_id: "${target}", mode: join,
             timeout: "${timeout_s}"}
    outcomes: {succeeded: near, failed: failed}
    explain: "approaching person ${target}: ${why(target)}"
  # While approaching, the head follows the person (best effort): they stay in the camera's view.
  - name: track
    inputs: [tracking]
    action: {kind: look_at, target_type: person, target_id: "${target}", track: true,
             timeout: "${timeout_s}"}
    outcomes: {succeeded: [], failed: [track_lost]}
    explain: "following person ${target} with the head while approaching"
  # The robot can turn faster than the head: the person falls out of view and the tracking ends.
  # Look for them again (the server starts where they were last seen) while they count as
  # present, or the social state would soon call them gone.
  - name: track_again
    inputs: [track_lost, approaching]
    guard: "present(target)"
    after_s: 0.5
    outputs: [tracking, approaching]
    explain: "person ${target} out of the head's view: following them again"
  # Fork: look at the person and wave at the same time (both best effort), join to greet.
  - name: face_person
    inputs: [near, approaching]
    outputs: [to_look, to_wave]
    cancel: [track]
    explain: "near person ${target} (${whereabouts(target)}): looking and waving"
  - name: look
    inputs: [to_look]
    action: {kind: look_at, target_type: person, target_id: "${target}", timeout: 5.0}
    outcomes: {succeeded: look_done, failed: look_again}
    explain: "looking at person ${target}"
  # Out of the camera's view on arrival (the robot turned to face them): look where they were
  # last seen, which brings them back into view; then greet anyway.
  - name: look_where_seen
    inputs: [look_again]
    guard: "len(position(target)) == 2"
    action: {kind: look_at, target_type: point, point: "${position(target) + [face_height_m]}",
             frame_id: map, timeout: 5.0}
    outcomes: {succeeded: look_done, failed: look_done}
    explain: "person ${target} out of view: looking where they were last seen"
  - name: nowhere_to_look
    inputs: [look_again]
    guard: "len(position(target)) != 2"
    outputs: [look_done]
    explain: "person ${target} out of view and their position unknown: greeting anyway"
  - name: wave
    inputs: [to_wave]
    action: {kind: gesture, name: wave, target_type: person, target_id: "${target}", timeout: 10.0}
    outcomes: {succeeded: wave_done, failed: wave_done}
    explain: "waving at person ${target}"
  - name: greet
    inputs: [look_done, wave_done]
    # iconic: false: the plan has just waved at them (the transition above), no second wave
    action: {kind: say, text: "${greeting}", to: "${target}", iconic: false}
    outcomes: {succeeded: [conversing, gazing, talk_clock], failed: failed}
    explain: "greeting person ${target}"
  # After the greeting (said looking at them: a newcomer's glance must not lose them mid-way),
  # the conversation gaze planner drives the gaze; the plan's end cancels the hold, which
  # switches it off.
  - name: conversation_gaze
    inputs: [gazing]
    action: {kind: gaze, mode: conversation, hold: true}
    outcomes: {succeeded: [], failed: []}
    explain: "in the conversation with ${target}: looking where the conversation calls for"
  - name: keep_conversing            # anyone heard speaks
    event: speech
    inputs: [conversing]
    outputs: [conversing]
    explain: "${event.speaker} speaks: '${event.text}'"
  - name: conversation_handed_over
    event: intent
    guard: "event.intent in handover_intents"
    inputs: [conversing]
    outputs: [done]
    explain: "${event.speaker} ${words(event.intent)}: the conversation with ${target} ends here"
  - name: conversation_over
    inputs: [conversing]
    after_s: "${quiet_s}"
    outputs: [done]
    explain: "no one spoke for ${quiet_s} s: the conversation with ${target} is over"
  - name: conversation_long_enough
    inputs: [talk_clock]
    after_s: "${max_conversation_s}"
    outputs: [done]
    explain: "${max_conversation_s} s in the conversation with ${target}: it is over"
  - name: left_after_greeting        # before target_left: the greeting was made, so no failure
    event: person_left
    guard: "event.person == target"
    inputs: [with_person, conversing]
    outputs: [done]
    priority: 1
    explain: "person ${target} left after the greeting; the conversation is over"
  - name: target_left
    event: person_left
    guard: "event.person == target"
    inputs: [with_person]
    outputs: [lost]
    explain: "person ${target} left; interaction ended"
