# Started with the manager. The social monitoring task: it watches the social state and the
# dialogue and starts the interaction plans, with `idle` in between.
# While goals of other clients run on the behaviour servers (and external_hold_s after),
# external_hold() is true: no new interaction is noticed or started (the keyboard outranks it).
name: warmup
description: >-
  Start-up plan: starts idle, then watches the social and dialogue state and starts
  approach_and_greet (someone wants to interact), join_group (a group member calls the robot)
  and guide (someone asks for a place), one at a time.
knowledge:
  interactions: 0        # interaction plans started so far
  candidate: ""          # person or group the next interaction is for
  place_wanted: ""       # the place asked for by a guide request
  group_joined: ""       # the group the robot joined last: its members face the robot, close,
                         # because they talk with it, not because they want a new interaction
  caller: ""             # who called the robot while their group was out of view
places: [boot, watching, to_greet, to_join, to_guide, idle_stopped, resume, done, looking_at_caller]
initial_marking: {boot: 1}
terminal: {done: succeeded}
transitions:
  - name: start_idle
    inputs: [boot]
    outputs: [watching]
    action: {kind: start_plan, plan: idle}
    outcomes: {succeeded: [], failed: []}
    explain: "social monitoring started; idle behaviour until someone wants to interact"

  - name: notice_person
    event: wants_to_interact
    inputs: [watching]
    outputs: [to_greet]
    guard: >-
      not external_hold() and not any_plan_running('approach_and_greet', 'join_group', 'guide')
      and (group_of(event.person) == '' or group_of(event.person) != group_joined)
    set: {candidate: "${event.person}"}
    action: {kind: stop_plan, plan: idle}
    outcomes: {succeeded: idle_stopped, failed: idle_stopped}
    explain: "person ${event.person} wants to interact: ${event.reason}"
  - name: greet
    inputs: [to_greet, idle_stopped]
    guard: "not external_hold()"
    outputs: [watching]
    set: {interactions: "${interactions + 1}"}
    action: {kind: start_plan, plan: approach_and_greet, args: {target: "${candidate}"}, wait: true}
    outcomes: {succeeded: resume, failed: resume}
    explain: "approaching person ${candidate}: ${why(candidate)}"

  - name: called_by_group
    event: intent
    inputs: [watching]
    outputs: [to_join]
    guard: >-
      event.intent == 'call_robot' and group_of(event.speaker) != '' and not external_hold()
      and not any_plan_running('join_group', 'guide')
    set: {candidate: "${group_of(event.speaker)}"}
    action: {kind: stop_plan, plan: idle}
    outcomes: {succeeded: idle_stopped, failed: idle_stopped}
    explain: "${event.speaker} of group ${group_of(event.speaker)} called the robot: '${event.text}'"
  # The camera sees a group only with two of its members in view: a call from someone seen
  # alone makes the robot look at them first, then join their group if it comes into view.
  - name: called_from_out_of_view
    event: intent
    inputs: [watching]
    outputs: [watching, looking_at_caller]
    guard: >-
      event.intent == 'call_robot' and group_of(event.speaker) == '' and present(event.speaker)
      and not external_hold() and not any_plan_running('join_group', 'guide')
    set: {caller: "${event.speaker}"}
    action: {kind: look_at, target_type: person, target_id: "${event.speaker}", timeout: 3.0}
    outcomes: {succeeded: [], failed: []}
    explain: "${event.speaker} called the robot: looking at them to see their group"
  - name: caller_group_seen
    inputs: [looking_at_caller, watching]
    guard: >-
      group_of(caller) != '' and not external_hold() and not any_plan_running('join_group', 'guide')
    outputs: [to_join]
    set: {candidate: "${group_of(caller)}"}
    action: {kind: stop_plan, plan: idle}
    outcomes: {succeeded: idle_stopped, failed: idle_stopped}
    explain: "${caller} of group ${group_of(caller)} called the robot"
  - name: caller_alone
    inputs: [looking_at_caller]
    after_s: 5.0
    explain: "${caller} called the robot but no group of theirs came into view: not joining"
  - name: join                       # waits for a running approach or guide to end
    inputs: [to_join, idle_stopped]
    guard: "not external_hold() and not any_plan_running('approach_and_greet', 'guide')"
    outputs: [watching]
    set: {interactions: "${interactions + 1}", group_joined: "${candidate}"}
    action: {kind: start_plan, plan: join_group, args: {group: "${candidate}"}, wait: true}
    outcomes: {succeeded: resume, failed: resume}
    explain: "joining group ${candidate}: one of its members called the robot"

  - name: asked_for_place
    event: intent
    inputs: [watching]
    outputs: [to_guide]
    guard: >-
      event.intent == 'guide_request' and event.place in places and not external_hold()
      and not plan_running('guide')
    set: {candidate: "${event.speaker}", place_wanted: "${event.place}"}
    action: {kind: stop_plan, plan: idle}
    outcomes: {succeeded: idle_stopped, failed: idle_stopped}
    explain: "${event.speaker} asked for the ${event.place}: '${event.text}'"
  - name: guide_person               # waits for a running approach or join to end
    inputs: [to_guide, idle_stopped]
    guard: "not external_hold() and not any_plan_running('approach_and_greet', 'join_group')"
    outputs: [watching]
    set: {interactions: "${interactions + 1}"}
    action:
      kind: start_plan
      plan: guide
      args: {person: "${candidate}", place: "${place_wanted}"}
      wait: true
    outcomes: {succeeded: resume, failed: resume}
    explain: "guiding ${candidate} to the ${place_wanted}, as asked"

  - name: back_to_idle
    inputs: [resume]
    guard: "not any_plan_running('approach_and_greet', 'join_group', 'guide', 'idle')"
    action: {kind: start_plan, plan: idle}
    outcomes: {succeeded: [], failed: []}
    explain: "interaction over; back to idle"
  - name: shutdown
    event: shutdown
    inputs: [watching]
    outputs: [done]
    explain: "shut down on request"
