"""The navigation behaviours on a simulated unicycle: goals near people, people in the way,
people leaving the camera's view (memory), someone walking up to the robot, GUIDE's look-back."""

from __future__ import annotations

import dataclasses
import math

import pytest
from social_mpc_nav.global_path import PlanningError
from social_mpc_nav.grid import Grid, obstacle_cost, occupied_mask
from social_mpc_nav.navigator import (
    Goal,
    Mode,
    Navigator,
    Observation,
    Progress,
    Status,
    Target,
)
from social_mpc_nav.sim_direct import run_navigator
from social_mpc_nav.social import PersonState
from spring_common.world import World

from social_mpc_nav.config import ModeParams, NavConfig, PlannerParams

DT = 0.1


def simulate(config, bounds, hall, robot, goal, people, seen=lambda t, pid: True,
             steps=400):
    """Closed loop at 10 Hz; ``seen(t, id)`` says whether a person is observed at time t.
    Returns (outcome, trace of (t, x, y, yaw, command))."""

    def observe(t, pose):
        return Observation(t, pose, {p.id: p for p in people if seen(t, p.id)}, {}, *hall)

    return run_navigator(Navigator(config, bounds), robot, goal, observe, steps, DT)


def closest(trace, person) -> float:
    return min(math.hypot(x - person.x, y - person.y) for _, x, y, _, _ in trace)


def test_a_goal_in_front_of_a_person_is_reached(config, bounds, hall):
    # 1.2 m in front of a standing person facing the goal: their space is released near it
    person = PersonState(0.2, 0.0, math.pi, id="p")
    out, trace = simulate(config, bounds, hall, (-3.0, 1.5, 0.0),
                          Goal(Target.POSE, Mode.GO_TO, pose=(-1.0, 0.0, 0.0)), [person])
    assert out is not None and out.status == Status.SUCCEEDED, out
    assert closest(trace, person) - bounds.radius_m >= config.modes.intimate_radius_m


def test_a_person_in_the_way_is_passed_around(config, bounds, hall):
    person = PersonState(0.0, 0.0, math.pi, id="p")  # on the straight line, facing the robot
    out, trace = simulate(config, bounds, hall, (-3.0, 0.0, 0.0),
                          Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), [person])
    assert out.status == Status.SUCCEEDED, out
    assert closest(trace, person) - bounds.radius_m >= config.modes.intimate_radius_m


def test_a_target_out_of_view_is_remembered_for_memory_s(config, bounds, hall):
    person = PersonState(4.0, 0.0, math.pi, id="p")  # 7 m away: more than memory_s of driving
    goal = Goal(Target.PERSON, Mode.JOIN, target_id="p")
    blink = config.modes.memory_s - 1.5  # unseen for a while, then seen again
    out, _ = simulate(config, bounds, hall, (-4.2, 0.5, 0.0), goal, [person],
                      seen=lambda t, pid: not 0.5 < t < 0.5 + blink)
    assert out.status == Status.SUCCEEDED, out
    out, trace = simulate(config, bounds, hall, (-4.2, 0.5, 0.0), goal, [person],
                          seen=lambda t, pid: t < 0.5)
    assert out.status == Status.TARGET_LOST
    assert "lost person 'p': not seen for" in out.message
    # unseen for memory_s it stops and turns towards where the target was; lost after 3x that
    looking = [cmd for t, _, _, _, cmd in trace if cmd.phase == "looking for person 'p'"]
    assert looking and all(cmd.v == 0.0 for cmd in looking)
    assert trace[-1][0] == pytest.approx(0.5 + 3 * config.modes.memory_s, abs=0.25)


def test_someone_walking_up_makes_the_robot_step_back(config, bounds, hall):
    # the person stands 0.5 m ahead (inside their intimate space plus the robot's radius)
    person = PersonState(0.5, 0.0, math.pi, id="p")
    out, trace = simulate(config, bounds, hall, (0.0, 0.0, 0.0),
                          Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.3, 0.0)), [person], steps=30)
    dists = [math.hypot(x - person.x, y - person.y) for _, x, y, _, _ in trace]
    assert min(dists) >= dists[0] - 1e-6  # never closer
    assert dists[-1] > dists[0] + 0.1  # and away


def test_guide_looks_back_for_the_person_then_loses_them(config, bounds, hall):
    person = PersonState(-3.0, 0.0, 0.0, id="g")  # behind the robot, then out of view
    goal = Goal(Target.POSE, Mode.GUIDE, target_id="g", pose=(3.0, 0.0, 0.0))
    out, trace = simulate(config, bounds, hall, (-2.0, 0.0, 0.0), goal, [person],
                          seen=lambda t, pid: t < 0.2, steps=300)
    looking = [(t, cmd) for t, _, _, _, cmd in trace
               if cmd.phase == "looking for the guided person 'g'"]
    assert looking, "never looked back"
    assert looking[0][0] == pytest.approx(0.2 + config.modes.memory_s, abs=0.3)
    assert all(cmd.v == 0.0 for _, cmd in looking)
    assert any(abs(cmd.omega) > 0.1 for _, cmd in looking)
    assert out.status == Status.TARGET_LOST, out
    assert trace[-1][0] == pytest.approx(0.2 + 3 * config.modes.memory_s, abs=0.3)


def test_bad_goals(config, bounds, hall):
    nav = Navigator(config, bounds)
    obs = Observation(0.0, (0.0, 0.0, 0.0), {}, {}, *hall)
    cases = [
        (Goal(Target.PERSON, Mode.JOIN, target_id="x"), Status.INVALID_GOAL, "unknown person 'x'"),
        (Goal(Target.POSE, Mode.GO_TO, pose=(math.nan, 0, 0)), Status.INVALID_GOAL, "non-finite"),
        (Goal(Target.POSE, Mode.GO_TO, pose=(4.95, 0.0, 0.0)), Status.INVALID_GOAL, "obstacle"),
        (Goal(Target.POSE, Mode.GUIDE, pose=(1.0, 0.0, 0.0)), Status.INVALID_GOAL, "GUIDE needs"),
    ]
    for goal, status, text in cases:
        out = nav.start(goal, obs)
        assert out is not None and out.status == status and text in out.message, (goal, out)
    no_map = Observation(0.0, (0.0, 0.0, 0.0))
    out = nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(1.0, 0.0, 0.0)), no_map)
    assert out.status == Status.FAILED and "no map" in out.message


def test_guide_slows_then_waits_for_a_person_left_behind(config, bounds, hall):
    person = PersonState(-4.0, 0.0, 0.0, id="g")  # stays where it is, behind the robot
    goal = Goal(Target.POSE, Mode.GUIDE, target_id="g", pose=(4.0, 0.0, 0.0))
    out, trace = simulate(config, bounds, hall, (-3.0, 0.0, 0.0), goal, [person], steps=250)
    assert out is None  # still waiting: not stuck, not lost
    gaps = [(x - person.x, cmd.v) for _, x, _, _, cmd in trace]
    slow = [v for gap, v in gaps if config.modes.guide_slow_distance_m + 0.4 < gap  # decelerated
            < config.modes.guide_wait_distance_m - 0.1]
    assert slow and max(slow) <= config.modes.guide_slow_factor * bounds.v_max + 1e-9
    final_gap = gaps[-1][0]
    assert config.modes.guide_wait_distance_m - 0.1 < final_gap < \
        config.modes.guide_wait_distance_m + 0.3
    assert all(v == 0.0 for _, v in gaps[-50:])



def test_a_join_ends_facing_the_person_from_where_the_robot_stops(config, bounds, hall):
    # a stop within join_tolerance_m of the approach pose but beside it: the robot must turn to
    # face the person from there, not keep the approach pose's own heading
    person = PersonState(2.0, 0.0, math.pi, id="p")
    nav = Navigator(config, bounds)

    def obs(robot):
        return Observation(0.0, robot, {"p": person}, {}, *hall)

    assert nav.start(Goal(Target.PERSON, Mode.JOIN, target_id="p"), obs((-2.0, 1.0, 0.0))) is None
    nav.step(obs((-2.0, 1.0, 0.0)))
    ax, ay, ayaw = nav.approach.pose
    side = 0.8 * config.modes.join_tolerance_m  # beside the pose, same heading
    beside = (ax - side * math.sin(ayaw), ay + side * math.cos(ayaw), ayaw)
    cmd = nav.step(obs(beside))
    assert cmd.outcome is None and cmd.phase == "turning", cmd
    facing = math.atan2(person.y - beside[1], person.x - beside[0])
    assert cmd.omega * math.remainder(facing - ayaw, 2 * math.pi) > 0  # towards the person


@pytest.mark.parametrize("speed", [0.0, 0.5])
def test_a_person_seen_just_before_the_goal_is_a_valid_target(config, bounds, hall, speed):
    # seen while idle, out of the camera's view when the goal comes: within memory_s, accepted;
    # someone standing still is remembered for still_memory_s, a walker for memory_s
    person = PersonState(2.0, 0.0, math.pi, vx=-speed, id="p")
    keep = config.modes.still_memory_s if speed < config.modes.still_speed_mps else \
        config.modes.memory_s
    assert config.modes.still_memory_s > config.modes.memory_s + 3.0
    goal = Goal(Target.PERSON, Mode.JOIN, target_id="p")
    for t, known in ((config.modes.memory_s - 1.0, True), (keep - 1.0, True),
                     (keep + 2.0, False)):
        nav = Navigator(config, bounds)
        nav.see(Observation(0.0, (-2.0, 0.0, 0.0), {"p": person}, {}, *hall))
        out = nav.start(goal, Observation(t, (-2.0, 0.0, 0.0), {}, {}, *hall))
        if known:
            assert out is None, (t, out)
        else:
            assert out.status == Status.INVALID_GOAL and "unknown person 'p'" in out.message


def test_a_group_seen_two_members_at_a_time_is_joined_as_a_whole(config, bounds, hall):
    # the camera publishes a group with the members in view only: g has three members, seen
    # together once and then two at a time; the approach is for the group of three
    a, b, c = (PersonState(2.0 + 0.8 * math.cos(k), 0.8 * math.sin(k), k + math.pi, id=pid)
               for k, pid in ((0.0, "a"), (2.1, "b"), (4.2, "c")))
    nav = Navigator(config, bounds)
    nav.see(Observation(0.0, (-2.0, 0.0, 0.0), {"a": a, "b": b, "c": c},
                        {"g": ("a", "b", "c")}, *hall))
    two = Observation(1.0, (-2.0, 0.0, 0.0), {"a": a, "b": b}, {"g": ("a", "b")}, *hall)
    assert nav.start(Goal(Target.GROUP, Mode.JOIN, target_id="g"), two) is None
    nav.step(two)
    cx, cy = nav.approach.centre
    assert (cx, cy) == pytest.approx((2.0, 0.0), abs=0.05)  # the centre of all three
    # c, seen in another group since, is no longer g's
    nav.see(Observation(2.0, (-2.0, 0.0, 0.0), {"b": b, "c": c}, {"h": ("b", "c")}, *hall))
    assert nav._remember(two).groups["g"] == ("a", "b")


@pytest.mark.parametrize("mode", [Mode.FOLLOW, Mode.JOIN, Mode.GUIDE])
def test_a_target_known_only_from_memory_is_lost_when_memory_drops_it(config, bounds, hall, mode):
    # seen at t=0 while idle, out of view when the goal starts and after: the goal ends
    # TARGET_LOST with the robot stopped (FOLLOW used to raise KeyError once memory dropped the
    # person), counted from when they were last seen, not from the goal's start
    person = PersonState(2.0, 0.0, math.pi, id="p")
    nav = Navigator(config, bounds)
    nav.see(Observation(0.0, (-2.0, 0.0, 0.0), {"p": person}, {}, *hall))
    t0 = config.modes.memory_s - 1.0
    goal = Goal(Target.PERSON, mode, target_id="p", pose=(-3.0, 2.0, 0.0))
    assert nav.start(goal, Observation(t0, (-2.0, 0.0, 0.0), {}, {}, *hall)) is None
    limit = config.modes.memory_s * (1.0 if mode == Mode.FOLLOW else 3.0)
    t, cmd = t0, None
    while t < t0 + 4 * config.modes.memory_s:
        t += DT
        cmd = nav.step(Observation(t, (-2.0, 0.0, 0.0), {}, {}, *hall))
        if cmd.outcome is not None:
            break
    assert cmd.outcome is not None and cmd.outcome.status == Status.TARGET_LOST, cmd
    assert "lost person 'p'" in cmd.outcome.message
    assert (cmd.v, cmd.omega) == (0.0, 0.0)
    assert t == pytest.approx(limit, abs=2 * DT), "lost counted from the last sighting (t=0)"
    assert nav.step(Observation(t + DT, (-2.0, 0.0, 0.0), {}, {}, *hall)).v == 0.0  # idle


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_mpc_controls_stop_the_robot_and_fail_the_goal(config, bounds, hall, bad):
    nav = Navigator(config, bounds)
    obs = Observation(0.0, (-3.0, 0.0, 0.0), {}, {}, *hall)
    assert nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), obs) is None
    assert nav.step(obs).v > 0.0  # moving, so that a stop is a change
    real = nav.controller.solver.solve

    def broken(problem):
        sol = real(problem)
        sol.controls[0] = (0.3, bad)
        return sol

    nav.controller.solver.solve = broken
    cmd = nav.step(Observation(DT, (-3.0, 0.0, 0.0), {}, {}, *hall))
    assert (cmd.v, cmd.omega) == (0.0, 0.0)
    assert cmd.outcome is not None and cmd.outcome.status == Status.FAILED, cmd
    assert "non-finite" in cmd.outcome.message and "MPC" in cmd.outcome.message
    assert nav.goal is None and (nav.u_prev == 0.0).all()


def test_progress_starts_again_when_the_target_jumps_but_not_when_the_robot_is_stuck():
    """CI's README session: the approach pose of g1 moved to the far side of the group; the
    distance to it never beat the best one to the old pose, and the join ended UNREACHABLE."""
    watchdog = Progress(gain_m=0.1, moved_m=0.3)
    assert watchdog.update((1.0, 0.0), 1.0, 0.0) == 0.0
    assert watchdog.update((1.0, 0.0), 0.25, 4.0) == 0.0  # progress
    assert watchdog.update((1.1, 0.0), 0.3, 6.0) == 2.0  # moved a little: no new reference
    assert watchdog.update((3.0, 1.0), 2.5, 8.0) == 4.0  # jumped: farther, not progress yet
    assert watchdog.update((3.0, 1.0), 2.3, 9.0) == 0.0  # closer to the new pose: progress
    for t in range(10, 30):  # stuck in front of it
        stuck = watchdog.update((3.0, 1.0), 2.3, float(t))
    assert stuck == 20.0


def test_the_safety_stop_keeps_the_robot_out_of_a_groups_o_space(config, bounds, hall):
    # two people 1.2 m apart face each other across (1, 0); the robot's edge is on their circle
    members = [PersonState(1.0, 0.6, -math.pi / 2, id="a"),
               PersonState(1.0, -0.6, math.pi / 2, id="b")]
    x = 1.0 - 0.6 - bounds.radius_m + 0.05
    nav = Navigator(config, bounds)
    alone = Observation(0.0, (x, 0.0, 0.0), {p.id: p for p in members}, {}, *hall)
    group = Observation(0.0, (x, 0.0, 0.0), {p.id: p for p in members}, {"g": ("a", "b")}, *hall)
    assert nav._safety(alone, 0.5, 0.0)[0] == 0.5  # two people, no group: the gap is free
    assert nav._safety(group, 0.5, 0.0)[0] == 0.0  # a group: its o-space is not
    assert nav._safety(group, -0.2, 0.0)[0] == -0.2  # backing out of it is


def test_a_goal_just_beside_and_behind_the_robot_is_reached(config, bounds, box_world):
    """Campaign episode 20385: the robot faced the final yaw 0.33 m beside its goal, a wall
    0.5 m to the goal's side and someone 1.1 m behind it. Held to that heading, the MPC backed
    and turned by centimetres until the watchdog gave up; it now goes there, then turns."""
    mask = box_world(8.0, 6.0, blocks=((0.65, -3.0, 0.75, 3.0),))
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    goal = Goal(Target.POSE, Mode.GO_TO, pose=(0.17, -0.52, 0.59))
    person = PersonState(-0.30, -1.43, 0.0, id="p2")
    out, _ = run_navigator(Navigator(config, bounds), (0.10, -0.19, 0.7), goal,
                           lambda t, pose: Observation(t, pose, {"p2": person}, {}, mask, cost),
                           300, DT)
    assert out is not None and out.status == Status.SUCCEEDED, out


def test_pressed_against_a_jamb_the_robot_turns_towards_a_clear_heading(config, bounds,
                                                                         box_world):
    """Campaign episode 20472: the robot's edge on a doorway's jamb, heading past its corner.
    Every move ahead goes deeper and is refused; the MPC's own turn, a few hundredths of a
    rad/s either way, held it there for 25 s. It now turns to a heading that leads away."""
    mask = box_world(8.0, 6.0, blocks=((1.0, -3.0, 1.2, 0.0),))
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    nav = Navigator(config, bounds)
    pressed = Observation(0.0, (1.02 - bounds.radius_m, 0.05, -0.2), {}, {}, mask, cost)
    assert nav._pressed(pressed) and not nav._move_ok(pressed, 0.2)
    v, w = nav._safety(pressed, 0.2, -0.02)
    assert v == 0.0 and abs(w) >= 0.1  # not the MPC's -0.02
    x, y, th = pressed.robot
    for k in range(20):  # turning in place at the control rate, the MPC's turn alternating
        v, w = nav._safety(dataclasses.replace(pressed, robot=(x, y, th)), 0.2,
                           0.02 * (-1) ** k)
        if v > 0.0:
            break
        th += w / config.node.rate_hz
    assert v > 0.0, f"still pressed against the jamb at heading {th:.2f}"
    free = Observation(0.0, (-1.0, 1.5, 0.0), {}, {}, mask, cost)
    assert not nav._pressed(free)


def test_the_safety_check_counts_the_speed_the_base_still_has(config, bounds, box_world):
    """A stop is sent at once, but the base brakes at its deceleration (campaign episode 20027:
    stopped at 0.7 m/s and turning, it rolled into a doorway's jamb). From standstill, full
    speed towards a wall 0.55 m ahead is safe (the base only ramps up in the latency); at full
    speed it is not. Braking at 0.7 m/s, a turn towards a wall beside the robot waits until the
    base stands; a turn away from it does not."""
    mask = box_world(8.0, 6.0, blocks=((1.0, -3.0, 1.2, 3.0), (-1.0, 0.35, 1.0, 0.6)))
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    nav = Navigator(config, bounds)
    ahead = Observation(0.0, (1.0 - bounds.radius_m - 0.55, -1.5, 0.0), {}, {}, mask, cost)
    assert nav._safety(ahead, bounds.v_max, 0.0)[0] == bounds.v_max  # from standstill
    nav.v_base = bounds.v_max
    assert nav._safety(ahead, bounds.v_max, 0.0)[0] < bounds.v_max
    beside = Observation(0.0, (-0.5, 0.0, 0.0), {}, {}, mask, cost)
    nav.v_base = 0.7
    assert nav._safety(beside, 0.0, 2.0) == (0.0, 0.0)  # would curve into the wall
    assert nav._safety(beside, 0.0, -2.0) == (0.0, -2.0)  # curves away from it
    nav.v_base = 0.0
    assert nav._safety(beside, 0.0, 2.0) == (0.0, 2.0)  # standing: a turn in place is safe
    nav._command(0.0, 0.0, 1.0, "stop")  # one period on, the base is still slower than before
    assert nav.v_base == 0.0
    nav.v_base = 0.7
    nav._command(0.0, 0.0, 1.0, "stop")
    assert nav.v_base == pytest.approx(0.7 - bounds.accel_lin / config.node.rate_hz)


def test_the_safety_check_slows_the_base_where_it_could_not_stop_short_of_a_wall(
        config, bounds, box_world):
    """A wall 0.55 m ahead of the robot's edge: the next two control periods at full speed
    (0.2 m) leave it clear, but braking from 1 m/s takes 0.5 m more; half speed stops in time.
    Along the wall, away from it, or on a hard turn, full speed stays."""
    mask = box_world(8.0, 6.0, blocks=((1.0, -3.0, 1.2, 3.0),))
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    x = 1.0 - bounds.radius_m - 0.55
    nav = Navigator(config, bounds)
    at = lambda th: Observation(0.0, (x, 0.0, th), {}, {}, mask, cost)  # noqa: E731
    v = bounds.v_max
    nav.v_base = v  # driving at full speed already
    assert nav._move_ok(at(0.0), v)  # the first move alone is clear
    assert nav._safety(at(0.0), v, 0.0)[0] == pytest.approx(0.5 * v)
    assert nav._safety(at(math.pi / 2), v, 0.0)[0] == v  # along the wall
    assert nav._safety(at(0.0), v, bounds.omega_max)[0] == v  # the arc bends away in time
    assert nav._safety(at(math.pi), v, 0.0)[0] == v  # away from it
    close = Observation(0.0, (1.0 - bounds.radius_m - 0.05, 0.0, 0.0), {}, {}, mask, cost)
    assert nav._safety(close, v, 0.0)[0] == 0.0
    nav.v_base = 0.0
    assert nav._safety(close, -0.2, 0.0)[0] == -0.2  # backing away from it, once standing
    # grazing: passing a wall's end with the edge 2 cm from it, as the map's distance field
    # measures it (the fake ARI's exact clearance may be less: the cells blur the wall's end)
    end = box_world(8.0, 6.0, blocks=((1.0, -3.0, 1.2, 0.0),))
    end_cost = Grid(obstacle_cost(end.data, end.resolution_m,
                                  bounds.radius_m + config.mpc.inflation_m),
                    end.origin_x, end.origin_y, end.resolution_m)
    graze = Observation(0.0, (0.5, 0.27, 0.0), {}, {}, end, end_cost)
    nav.v_base = v
    assert end_cost.value(1.1, 0.27, 1.0) == pytest.approx(
        config.mpc.inflation_m - 0.02, abs=0.01)
    assert nav._safety(graze, v, 0.0)[0] < v
    wide = Observation(0.0, (0.5, 0.6, 0.0), {}, {}, end, end_cost)
    assert nav._safety(wide, v, 0.0)[0] == v


def test_refused_ahead_at_a_door_jamb_the_robot_turns_towards_a_clear_heading(
        config, bounds, box_world):
    """Campaign episode 20366: beside a wall's end, inside the obstacle margin by the map's
    cells, the MPC held a heading whose every arc the safety check refused, and the robot stood
    in the doorway until the watchdog gave up. Now it turns in place towards the nearest
    heading clear ahead (here along the wall), even against the MPC's own turn, and goes on."""
    mask = box_world(8.0, 6.0, blocks=((-0.05, -3.0, 0.05, -0.5),))  # its end at (0, -0.5)
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    x, y, th = 0.202, -0.288, -2.3  # facing the wall's side, past its end
    nav = Navigator(config, bounds)
    v, w = nav._safety(Observation(0.0, (x, y, th), {}, {}, mask, cost), 0.2, -0.3)
    assert v == 0.0 and w > 0.0  # no arc ahead is clear: it turns, the other way than asked
    clear = th + w / config.modes.rotate_gain  # the heading it turns to
    assert nav._safety(Observation(0.0, (x, y, clear), {}, {}, mask, cost), 0.2, 0.0)[0] > 0.0
    # out in the open nothing changes: the MPC's command as it is
    assert nav._safety(Observation(0.0, (x + 1.0, y, th), {}, {}, mask, cost), 0.2, -0.3) == (
        0.2, -0.3)


def test_the_safety_check_slows_the_base_where_it_could_not_stop_short_of_someones_space(
        config, bounds, hall):
    """Campaign episode 20336: the robot followed a walker at 1 m/s, 1 m behind, and they
    stopped at a doorway. Two control periods ahead stay out of their intimate space, but the
    brake from full speed takes 0.5 m more: the speed drops so that it stops outside it, or to
    none where even that is too late; far enough behind, or beside them, full speed stays."""
    nav = Navigator(config, bounds)
    v, reach = bounds.v_max, config.modes.intimate_radius_m + bounds.radius_m
    nav.v_base = v  # following at full speed

    def at(gap, lateral=0.0):
        person = PersonState(reach + gap, lateral, 0.0, id="p")
        return Observation(0.0, (0.0, 0.0, 0.0), {"p": person}, {}, *hall)

    assert nav._move_ok(at(0.3), v)  # the next move alone keeps out of their space
    assert 0.0 < nav._safety(at(0.6), v, 0.0)[0] < v
    assert nav._safety(at(0.3), v, 0.0)[0] == 0.0  # only braking at once stops in time
    assert nav._safety(at(1.0), v, 0.0)[0] == v
    assert nav._safety(at(0.3, lateral=reach + 0.05), v, 0.0)[0] == v  # passing beside them
    assert nav._safety(at(0.05), v, 0.0)[0] == 0.0


def test_after_patience_s_the_robot_passes_someone_standing_past_a_doorway(config, bounds,
                                                                           box_world):
    """Campaign episodes 20094 and 20117: someone stands a metre past the doorway, facing it. The
    MPC's social cost holds the robot in front of the door until the watchdog gives up; after
    ``patience_s`` without progress the spaces weaken and the robot passes, outside their
    intimate space (the safety check). Patience counts from the last 0.5 m of headway: with
    the path around their intimate space, the MPC's personal-space cost had it creep back and
    forth in front of the door (0.1 m gains, enough for the watchdog) for 60 s."""
    mask = box_world(10.0, 8.0, blocks=((-0.05, -4.0, 0.05, -0.7), (-0.05, 0.7, 0.05, 4.0)))
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    person = PersonState(1.0, 0.0, math.pi, id="p")
    goal = Goal(Target.POSE, Mode.GO_TO, pose=(3.0, -1.0, 0.0))

    def run(cfg):
        return run_navigator(Navigator(cfg, bounds), (-3.0, 0.0, 0.0), goal,
                             lambda t, pose: Observation(t, pose, {"p": person}, {}, mask, cost),
                             500, DT)

    out, trace = run(config)
    assert out is not None and out.status == Status.SUCCEEDED, out
    assert closest(trace, person) - bounds.radius_m >= config.modes.intimate_radius_m
    patient = dataclasses.replace(config, modes=dataclasses.replace(
        config.modes, patience_s=config.modes.stuck_timeout_s - 0.1))
    out, trace = run(patient)  # without patience, held in front of the door for 50 s
    assert out is None or out.status != Status.SUCCEEDED, out
    assert max(x for _, x, _, _, _ in trace) < 0.3


def test_a_pose_goal_in_someones_intimate_space_gives_up_naming_them(config, bounds, box_world):
    """The robot keeps its edge out of intimate space, so a pose 0.3 m from someone standing
    there is never reached: the watchdog gives up and says whose space holds the goal."""
    mask = box_world(10.0, 8.0)
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    person = PersonState(2.0, 0.0, math.pi, id="p7")
    goal = Goal(Target.POSE, Mode.GO_TO, pose=(1.7, 0.0, 0.0))
    out, trace = run_navigator(
        Navigator(config, bounds), (-2.0, 0.0, 0.0), goal,
        lambda t, pose: Observation(t, pose, {"p7": person}, {}, mask, cost), 500, DT)
    assert out is not None and out.status == Status.UNREACHABLE, out
    assert out.message.startswith(
        f"no progress towards the pose for {config.modes.stuck_timeout_s:.0f} s"), out.message
    assert out.message.endswith("; the goal is inside the space the robot keeps from 'p7'"), (
        out.message)
    assert closest(trace, person) - bounds.radius_m >= config.modes.intimate_radius_m - 1e-6


def test_the_path_goes_around_someone_standing_past_a_doorway_where_a_way_around_exists(
        config, bounds, box_world):
    """Campaign episode 20385: past the doorway someone stands between the robot and the goal,
    too close to the wall to pass on that side; the way round their other side is open. The
    path keeps out of their space (``planner.keep_out``) and the robot goes round at once; with
    the static path alone it heads for the gap, where the safety check stops it, and gives up."""
    mask = box_world(10.0, 8.0, blocks=((0.65, -4.0, 0.75, -2.9), (0.65, -1.6, 0.75, 4.0)))
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    person = PersonState(-0.3, -1.43, 0.0, id="p")
    goal = Goal(Target.POSE, Mode.GO_TO, pose=(0.17, -0.52, 0.6))

    def run(cfg, steps):
        return run_navigator(
            Navigator(cfg, bounds), (2.77, -2.65, math.pi), goal,
            lambda t, pose: Observation(t, pose, {"p": person}, {}, mask, cost), steps, DT)

    out, trace = run(config, 300)
    assert out is not None and out.status == Status.SUCCEEDED, out
    assert trace[-1][0] < 25.0  # the static path alone gives up after 30 s stuck (below)
    assert closest(trace, person) - bounds.radius_m >= config.modes.intimate_radius_m
    static_only = dataclasses.replace(config, planner=dataclasses.replace(config.planner,
                                                                          keep_out=False))
    out, _ = run(static_only, 600)
    assert out is not None and out.status == Status.UNREACHABLE, out


def test_a_way_only_the_single_margin_leaves_open_is_taken(config, bounds):
    """Campaign episode 20299 (its room, rounded): someone stands 0.7 m from a door jamb, the
    way round their other side into the doorway a few centimetres wide for the robot's centre.
    Their disk grown by the MPC's margin, then kept that margin from again, closed it: the robot
    waited at them until the watchdog gave up. The planner now tries the disks not grown before
    giving up on keeping out, and the robot goes round, outside their intimate space."""
    room = {"name": "20299", "bounds": [-3.82, -5.09, 3.82, 5.09],
            "robot": {"pose": [-0.92, 2.93, -1.79]},
            "walls": [{"points": [[-3.62, -4.89], [3.62, -4.89], [3.62, 4.89], [-3.62, 4.89],
                                  [-3.62, -4.89]], "thickness": 0.1},
                      {"points": [[1.517, -4.89], [1.517, -2.213]], "thickness": 0.1},
                      {"points": [[1.517, -1.077], [1.517, 4.89]], "thickness": 0.1}]}
    occ = World.from_dict(room).occupancy()
    mask = Grid(occupied_mask(occ.data), occ.origin_x, occ.origin_y, occ.resolution_m)
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    person = PersonState(0.812, -1.003, -1.18, id="p7")
    goal = Goal(Target.POSE, Mode.GO_TO, pose=(3.007, -3.859, -2.62))
    observe = lambda t, pose: Observation(t, pose, {"p7": person}, {}, mask, cost)  # noqa: E731
    nav = Navigator(config, bounds)
    start = (-0.92, 2.93, -1.79)
    assert nav.start(goal, observe(0.0, start)) is None
    grown = nav._keep_out(observe(0.0, start), goal.pose[:2])
    with pytest.raises(PlanningError, match="no free path"):
        nav.planner.plan(mask, start[:2], goal.pose[:2], keep_out=grown)
    out, trace = run_navigator(Navigator(config, bounds), start, goal, observe, 600, DT)
    assert out is not None and out.status == Status.SUCCEEDED, out
    assert closest(trace, person) - bounds.radius_m >= config.modes.intimate_radius_m - 1e-6


def test_a_path_through_someone_when_their_space_closes_every_way(config, bounds, box_world):
    """Kept-out spaces are a preference: someone standing in the only doorway still leaves the
    path through it (the robot waits there, as the safety check makes it), not no path."""
    mask = box_world(10.0, 8.0, blocks=((-0.05, -4.0, 0.05, -0.6), (-0.05, 0.6, 0.05, 4.0)))
    cost = Grid(obstacle_cost(mask.data, mask.resolution_m,
                              bounds.radius_m + config.mpc.inflation_m),
                mask.origin_x, mask.origin_y, mask.resolution_m)
    person = PersonState(0.6, 0.0, math.pi, id="p")
    obs = Observation(0.0, (-3.0, 0.0, 0.0), {"p": person}, {}, mask, cost)
    nav = Navigator(config, bounds)
    assert nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), obs) is None
    assert nav._keep_out(obs, (3.0, 0.0)) is not None
    nav._plan(obs, (3.0, 0.0))
    assert nav.path is not None and nav.path.points[-1][0] == pytest.approx(3.0)
    # and the robot waits at the doorway until the watchdog gives up, saying who stands there
    out, trace = run_navigator(Navigator(config, bounds), (-3.0, 0.0, 0.0),
                               Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)),
                               lambda t, pose: Observation(t, pose, {"p": person}, {}, mask, cost),
                               500, DT)
    assert out is not None and out.status == Status.UNREACHABLE, out
    assert out.message.endswith("; held back by the space it keeps from 'p'"), out.message
    assert closest(trace, person) - bounds.radius_m >= config.modes.intimate_radius_m - 1e-6


def test_the_social_layer_leaves_out_walkers_and_the_person_at_the_goal(config, bounds, hall):
    cfg = dataclasses.replace(config, planner=dataclasses.replace(config.planner,
                                                                  people_slowdown=8.0))
    nav = Navigator(cfg, bounds)
    standing = PersonState(0.0, 0.0, 0.0, id="s")
    walker = PersonState(0.0, 2.0, 0.0, vx=1.0, id="w")
    host = PersonState(3.0, -1.0, math.pi, id="h")  # the goal is 1 m in front of them
    obs = Observation(0.0, (-3.0, 0.0, 0.0), {p.id: p for p in (standing, walker, host)}, {},
                      *hall)
    assert nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(2.0, -1.0, 0.0)), obs) is None
    layer = nav._social_layer(obs)
    grid = nav.planner.planning_grid(hall[0])
    at = lambda x, y: layer[grid.world_to_cell(x, y)]  # noqa: E731
    assert at(0.0, 0.0) == pytest.approx(1.0)  # inside the standing person's intimate disk
    assert at(0.9, 0.0) > 0.1  # in front of them
    assert at(0.0, 2.0) < 0.01 and at(2.5, -1.0) < 0.01  # the walker's and the host's places
    off = Navigator(config, bounds)
    assert off.start(Goal(Target.POSE, Mode.GO_TO, pose=(2.0, -1.0, 0.0)), obs) is None
    assert off._social_layer(obs) is None  # people_slowdown 0: the static map alone


def test_bad_patience_and_planner_params_are_rejected():
    with pytest.raises(ValueError, match="modes.patience_s: 30.0 must be shorter"):
        ModeParams(patience_s=30.0)
    with pytest.raises(ValueError, match="planner.people_slowdown"):
        PlannerParams(people_slowdown=-1.0)
    with pytest.raises(ValueError, match="planner.people_sight_level"):
        PlannerParams(people_sight_level=0.0)
    with pytest.raises(ValueError, match="planner.keep_out: 1 must be true or false"):
        NavConfig.from_params({"planner": {"keep_out": 1}})
