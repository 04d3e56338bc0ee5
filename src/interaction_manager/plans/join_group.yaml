# Join a group (F-formation) whose member called the robot, look at it and greet it.
name: join_group
description: Join a group of people (its F-formation), look at the group and greet it.
arguments:
  group: null                        # ROS4HRI group id (required)
  greeting: "Hello everyone! You called me?"   # what the robot says once in the group
  timeout_s: 60.0                    # navigation timeout (s)
places: [start, joining, tracking, joined, looked, done, failed]
initial_marking: {start: 1}
terminal: {done: succeeded, failed: failed}
transitions:
  - name: no_group
    inputs: [start]
    guard: "len(members(group)) == 0"
    outputs: [failed]
    explain: "group ${group} is not present"
  - name: approach_group
    inputs: [start]
    guard: "len(members(group)) > 0"
    outputs: [joining, tracking]
    action: {kind: navigate, target_type: group, target_id: "${group}", mode: join,
             timeout: "${timeout_s}"}
    outcomes: {succeeded: joined, failed: failed}
    explain: "joining group ${group} (${len(members(group))} people: ${members(group)})"
  # While joining, the head follows the group (best effort): its members stay in view.
  - name: track
    inputs: [tracking]
    action: {kind: look_at, target_type: group, target_id: "${group}", track: true,
             timeout: "${timeout_s}"}
    outcomes: {succeeded: [], failed: []}
    explain: "following group ${group} with the head while joining"
  - name: look_at_group
    inputs: [joined, joining]
    cancel: [track]
    action: {kind: look_at, target_type: group, target_id: "${group}", timeout: 5.0}
    outcomes: {succeeded: looked, failed: looked}
    explain: "looking at group ${group}"
  - name: greet_group
    inputs: [looked]
    action: {kind: say, text: "${greeting}", to: "${group}"}
    outcomes: {succeeded: done, failed: failed}
    explain: "greeting group ${group}"
  - name: group_gone
    event: group_dissolved
    guard: "event.group == group"
    inputs: [joining]
    outputs: [failed]
    explain: "group ${group} dissolved"
