"""The pluggable local controller: what it is asked, and what the Navigator does with its answer
(the base's limits, GUIDE's limit and the safety stop apply to any controller)."""

from __future__ import annotations

import math

import pytest
from social_mpc_nav.local_control import ControlInput, MpcController
from social_mpc_nav.navigator import Goal, Mode, Navigator, Observation, Status, Target
from social_mpc_nav.social import PersonState

from social_mpc_nav import social


class Scripted:
    """A controller that answers ``command`` and keeps every question."""

    name = "scripted controller"

    def __init__(self, command: tuple[float, float]) -> None:
        self.command, self.inputs, self.resets = command, [], 0

    def reset(self) -> None:
        self.resets += 1

    def warm_up(self) -> None:
        pass

    def control(self, inp: ControlInput) -> tuple[float, float]:
        self.inputs.append(inp)
        return self.command


def test_the_controller_gets_the_waypoint_people_and_maps(config, bounds, hall):
    ctl = Scripted((0.05, 0.1))  # within one step of acceleration
    nav = Navigator(config, bounds, ctl)
    person = PersonState(1.0, 2.0, 0.0, vx=0.5, id="p")
    obs = Observation(0.0, (-3.0, 0.0, 0.0), {"p": person}, {}, *hall)
    assert nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 1.0)), obs) is None
    assert ctl.resets == 1
    cmd = nav.step(obs)
    inp = ctl.inputs[-1]
    assert inp.pose == (-3.0, 0.0, 0.0) and inp.u_prev == (0.0, 0.0)
    assert inp.final == (3.0, 0.0, 1.0)
    # 6 m away: a waypoint of the global path (waypoint_max_m apart), the goal's yaw not yet
    assert inp.waypoint == tuple(nav.path.waypoints[nav.wp_index])
    assert 0.5 < math.dist(inp.waypoint, inp.pose[:2]) <= config.planner.waypoint_max_m + 0.1
    assert not inp.use_heading and inp.people == (person,) and inp.groups == ()
    assert inp.static_mask is hall[0] and inp.obstacles is hall[1]
    assert inp.released_people == frozenset() and inp.released_groups == frozenset()
    assert (cmd.v, cmd.omega, cmd.phase) == (0.05, 0.1, "moving")
    nav.step(Observation(0.1, (-3.0, 0.0, 0.0), {"p": person}, {}, *hall))
    assert ctl.inputs[-1].u_prev == (0.05, 0.1), "the last command sent"
    nav.step(Observation(0.2, (1.5, 0.0, 0.0), {"p": person}, {}, *hall))
    inp = ctl.inputs[-1]
    assert inp.waypoint == (3.0, 0.0) and inp.use_heading, "the goal itself, in sight"


def test_its_command_is_held_to_the_base_limits_and_one_step_of_acceleration(config, bounds,
                                                                                hall):
    nav = Navigator(config, bounds, Scripted((50.0, -50.0)))
    obs = Observation(0.0, (-3.0, 0.0, 0.0), {}, {}, *hall)
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), obs)
    dt = 1.0 / config.node.rate_hz
    cmd = nav.step(obs)
    assert cmd.v == pytest.approx(bounds.accel_lin * dt)
    assert cmd.omega == pytest.approx(-bounds.accel_ang * dt)
    for k in range(1, 40):
        cmd = nav.step(Observation(k * dt, (-3.0, 0.0, 0.0), {}, {}, *hall))
    assert (cmd.v, cmd.omega) == (pytest.approx(bounds.v_max), pytest.approx(-bounds.omega_max))


def test_the_safety_stop_overrides_it(config, bounds, hall):
    # someone 0.6 m ahead of the robot's edge: the next full-speed move (two control periods)
    # enters their intimate space
    person = PersonState(-3.0 + 0.6 + bounds.radius_m, 0.0, math.pi, id="p")
    nav = Navigator(config, bounds, Scripted((bounds.v_max, 0.0)))
    obs = Observation(0.0, (-3.0, 0.0, 0.0), {"p": person}, {}, *hall)
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), obs)
    assert nav.step(obs).v == 0.0


def test_a_non_finite_command_fails_the_goal_naming_the_controller(config, bounds, hall):
    ctl = Scripted((math.nan, 0.0))
    nav = Navigator(config, bounds, ctl)
    obs = Observation(0.0, (-3.0, 0.0, 0.0), {}, {}, *hall)
    nav.start(Goal(Target.POSE, Mode.GO_TO, pose=(3.0, 0.0, 0.0)), obs)
    cmd = nav.step(obs)
    assert (cmd.v, cmd.omega) == (0.0, 0.0) and cmd.outcome.status == Status.FAILED
    assert "scripted controller returned a non-finite command" in cmd.outcome.message
    assert nav.goal is None and ctl.resets == 2, "reset at the start and at the end"


def test_the_mpc_weakens_the_released_people_and_groups(config, bounds, hall):
    mpc = MpcController(config, bounds)
    p, q = PersonState(1.0, 0.0, 0.0, id="p"), PersonState(2.0, 0.0, 0.0, id="q")
    g = social.GroupState.from_members("g", [p, q])
    inp = ControlInput(0.0, (0.0, 0.0, 0.0), (0.0, 0.0), (1.0, 1.0), (1.0, 1.0, 0.0), True,
                       (q, p), (g,), frozenset({"q"}), frozenset({"g"}), *hall)
    mpc.control(inp)
    people, groups = mpc.last_problem.people, mpc.last_problem.groups
    weight = config.modes.join_target_weight
    assert people[0, social.PX] == 1.0 and people[0, social.PMASK] == 1.0, "p nearest, kept"
    assert people[1, social.PX] == 2.0 and people[1, social.PMASK] == weight
    assert groups[0, social.GMASK] == weight
    assert list(mpc.last_problem.goal) == [1.0, 1.0, 0.0, 1.0]
    mpc.reset()
    assert mpc.last_problem is None
