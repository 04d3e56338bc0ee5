# Between interactions: glance around now and then and make small alive gestures; nothing while
# goals of other clients hold the planner (external_hold()).
name: idle
description: Glance left and right now and then and make small alive gestures (best effort).
arguments:
  period_s: 8.0                      # time between two idle behaviours (s)
  motion: alive_1                    # gesture of the gesture library played now and then
places: [resting, glanced, alive_done, done]
initial_marking: {resting: 1}
terminal: {done: succeeded}
transitions:
  - name: glance
    guard: "not external_hold()"
    inputs: [resting]
    after_s: "${period_s}"
    action:
      kind: look_at
      target_type: point
      point: [2.0, 1.5, 1.2]
      frame_id: base_footprint
      timeout: 3.0
    outcomes: {succeeded: glanced, failed: glanced}
    explain: "idle: glancing around"
  - name: look_ahead
    guard: "not external_hold()"
    inputs: [glanced]
    after_s: "${period_s / 2}"
    action:
      kind: look_at
      target_type: point
      point: [2.0, 0.0, 1.2]
      frame_id: base_footprint
      timeout: 3.0
    outcomes: {succeeded: alive_done, failed: alive_done}
    explain: "idle: looking ahead"
  - name: alive
    guard: "not external_hold()"
    inputs: [alive_done]
    after_s: "${period_s / 2}"
    action: {kind: gesture, name: "${motion}", timeout: 10.0}
    outcomes: {succeeded: resting, failed: resting}
    explain: "idle: alive gesture ${motion}"
  - name: finish
    event: idle_done
    inputs: [resting]
    outputs: [done]
    explain: "idle ended on request"
