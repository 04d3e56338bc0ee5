"""Metrics on hand-made trajectories with known answers: a straight line, a zig-zag, a stop, a
pass near a person, the social space and the time ratio, through and past a group's o-space,
the Social Individual Index; the summary's intervals; the table and the CSV."""

from __future__ import annotations

import csv
import math
from dataclasses import replace

import numpy as np
import pytest
from rl_nav.episodes import EpisodeRecord
from rl_nav.metrics import (
    MetricParams,
    Summary,
    episode_metrics,
    episode_row,
    markdown_table,
    mean_jerk,
    summarise_values,
    wilson_interval,
    write_csv,
)

ROBOT_R = 0.3


def record(poses, t=None, velocities=None, people_xy=None, radii=(), goal=None,
           outcome="success", collided_with=None, path=None, groups=(),
           max_linear_mps=math.nan) -> EpisodeRecord:
    poses = np.asarray(poses, float)
    n = len(poses)
    t = np.arange(n) * 0.1 if t is None else np.asarray(t, float)
    vel = np.zeros((n, 2)) if velocities is None else np.asarray(velocities, float)
    people = np.zeros((n, 0, 2)) if people_xy is None else np.asarray(people_xy, float)
    goal = tuple(poses[-1]) if goal is None else goal
    return EpisodeRecord(
        controller="test", scenario_seed=1, goal=goal, outcome=outcome, message="",
        collided_with=collided_with, period_s=float(t[1] - t[0]), t_s=t, poses=poses,
        velocities=vel, commands=vel[1:], people_ids=tuple(f"p{k}" for k in range(len(radii))),
        people_xy=people, people_radius_m=np.asarray(radii, float), robot_radius_m=ROBOT_R,
        goal_tolerance_m=0.3, global_path=np.zeros((0, 2)) if path is None else np.asarray(path),
        groups=groups, max_linear_mps=max_linear_mps)


def test_a_straight_line_to_the_goal():
    xs = np.linspace(0.0, 2.0, 21)
    poses = np.column_stack([xs, np.zeros(21), np.zeros(21)])
    vel = np.tile([1.0, 0.0], (21, 1))
    m = episode_metrics(record(poses, velocities=vel, goal=(2.2, 0.0, 0.0),
                               path=[[0.0, 0.0], [1.1, 0.0], [2.2, 0.0]]))
    assert m["success"] == 1.0 and m["collision"] == m["timeout"] == 0.0
    assert m["steps"] == m["steps_to_goal"] == 20
    assert m["time_to_goal_s"] == pytest.approx(2.0)
    assert m["path_length_m"] == pytest.approx(2.0)
    assert m["straight_line_m"] == pytest.approx(2.2)
    assert m["path_ratio_straight"] == pytest.approx(1.0)  # 2.0 driven + 0.2 left, over 2.2
    assert m["global_path_m"] == pytest.approx(2.2)
    assert m["path_ratio_global"] == pytest.approx(1.0)
    assert m["path_irregularity_rad_per_m"] == 0.0
    assert m["jerk_linear_mps3"] == m["jerk_angular_radps3"] == 0.0
    assert m["time_not_moving_s"] == 0.0
    assert math.isnan(m["min_distance_people_m"]) and m["intimate_time_s"] == 0.0


def test_a_zig_zag_turns_more_than_needed():
    # (0,0) -> (1,1) -> (2,0) -> (3,1) -> (4,0), heading along each next segment
    xy = np.array([[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]], float)
    yaw = [math.pi / 4, -math.pi / 4, math.pi / 4, -math.pi / 4, -math.pi / 4]
    m = episode_metrics(record(np.column_stack([xy, yaw]), goal=(4.0, 0.0, 0.0)))
    length = 4 * math.sqrt(2)
    assert m["path_length_m"] == pytest.approx(length)
    assert m["total_rotation_rad"] == pytest.approx(3 * math.pi / 2)
    # the initial turn of pi/4 to face the goal is needed; the rest is not
    assert m["path_irregularity_rad_per_m"] == pytest.approx((3 * math.pi / 2 - math.pi / 4)
                                                             / length)
    assert m["path_ratio_straight"] == pytest.approx(length / 4.0)


def test_a_turn_towards_the_goal_is_not_irregular():
    # starting sideways, turning once by pi/2 to face the goal, then straight: nothing extra
    poses = [[0, 0, math.pi / 2], [0, 0, 0.0], [1, 0, 0.0], [2, 0, 0.0]]
    assert episode_metrics(record(poses))["path_irregularity_rad_per_m"] == 0.0
    assert math.isnan(episode_metrics(record([[0, 0, 0], [0, 0, 1.0]]))[
        "path_irregularity_rad_per_m"])  # turning on the spot: no path to divide by


def test_a_stop_counts_as_time_not_moving_and_gives_jerk():
    t = np.arange(6) * 0.2
    v = np.array([0.5, 0.5, 0.5, 0.0, 0.0, 0.0])
    poses = np.column_stack([np.cumsum(np.r_[0, v[:-1]]) * 0.2, np.zeros(6), np.zeros(6)])
    m = episode_metrics(record(poses, t=t, velocities=np.column_stack([v, np.zeros(6)]),
                               outcome="timeout", goal=(5.0, 0.0, 0.0)))
    assert m["timeout"] == 1.0 and m["success"] == 0.0
    assert math.isnan(m["steps_to_goal"]) and math.isnan(m["path_ratio_straight"])
    assert m["time_not_moving_s"] == pytest.approx(0.6)  # the last three steps
    # second differences of v at 0.2 s: 0, -0.5, 0.5, 0 -> mean |.| / 0.04 = 6.25 m/s^3
    assert m["jerk_linear_mps3"] == pytest.approx(6.25)
    assert m["jerk_angular_radps3"] == 0.0


def test_jerk_is_resampled_at_one_period_whatever_the_control_rate():
    fast = np.arange(11) * 0.1  # 0.1 s samples of the same velocity ramp-and-stop
    slow = np.arange(6) * 0.2
    profile = lambda t: np.where(t < 0.5, 0.5, 0.0)  # noqa: E731
    assert mean_jerk(fast, profile(fast), 0.2) == pytest.approx(mean_jerk(slow, profile(slow),
                                                                           0.2))
    assert math.isnan(mean_jerk(np.array([0.0, 0.2]), np.array([0.0, 1.0]), 0.2))


def test_a_pass_near_a_person():
    # along y = 0 at 1 m/s past a person at (0, 0.8): centre distance 0.8 at best, edge
    # 0.8 - 0.3 - 0.25 = 0.25; intimate (edge < 0.45, centre < 1.0) while |x| < 0.6, personal
    # (centre < 1.75) while |x| < sqrt(1.75^2 - 0.8^2) = 1.556
    xs = -2.05 + 0.1 * np.arange(42)
    poses = np.column_stack([xs, np.zeros(42), np.zeros(42)])
    people = np.tile([[0.0, 0.8]], (42, 1, 1))
    m = episode_metrics(record(poses, people_xy=people, radii=[0.25]))
    assert m["min_centre_distance_people_m"] == pytest.approx(math.hypot(0.05, 0.8))
    assert m["min_distance_people_m"] == pytest.approx(math.hypot(0.05, 0.8) - 0.55)
    centre = np.hypot(xs, 0.8)
    assert m["mean_centre_distance_people_m"] == pytest.approx(centre.mean())
    assert m["mean_distance_people_m"] == pytest.approx(centre.mean() - 0.55)
    assert m["intimate_time_s"] == pytest.approx(1.2)  # x = -0.55 .. 0.55: 12 step ends
    assert m["personal_time_s"] == pytest.approx(3.2)  # x = -1.55 .. 1.55: 32 step ends
    other = episode_metrics(record(poses, people_xy=people, radii=[0.25]),
                            MetricParams(intimate_m=0.3))
    assert other["intimate_time_s"] == pytest.approx(0.6)  # centre < 0.85: |x| < 0.287
    # the robot comes closer on the steps starting at x < 0: the ends x = -0.55 .. 0.05
    assert m["intimate_robot_time_s"] == pytest.approx(0.7)
    assert m["intimate_episode"] == m["intimate_robot_episode"] == 1.0
    # HuNavSim's distance, the robot's edge to the centre, is 0.8 - 0.3 = 0.5 at best: none
    assert m["intimate_hunav_time_s"] == m["intimate_hunav_robot_time_s"] == 0.0
    assert m["intimate_hunav_robot_episode"] == 0.0


def test_intimate_space_the_robot_closes_and_the_one_a_walker_closes():
    """A walker coming at a robot standing still puts it in their intimate space, but the
    robot did not move there; a robot driving up to someone standing and stopping did, until
    it stopped."""
    n = 30
    still = np.zeros((n, 3))
    walker = np.column_stack([np.linspace(3.0, 0.7, n), np.zeros(n)])[:, None, :]
    m = episode_metrics(record(still, people_xy=walker, radii=[0.25]))
    assert m["intimate_time_s"] == pytest.approx(0.4) and m["intimate_robot_time_s"] == 0.0
    xs = np.minimum(0.1 * np.arange(n), 1.5)  # 1 m/s up to x = 1.5, then stopped
    poses = np.column_stack([xs, np.zeros(n), np.zeros(n)])
    person = np.tile([[2.43, 0.0]], (n, 1, 1))  # edge 1.88 - x: < 0.45 at x = 1.5 only
    m = episode_metrics(record(poses, people_xy=person, radii=[0.25]))
    assert m["intimate_time_s"] == pytest.approx(1.5)  # step ends x = 1.5, held to t = 2.9
    assert m["intimate_robot_time_s"] == pytest.approx(0.1)  # only the step 1.4 -> 1.5


def test_intimate_space_by_hunavsims_distance_robot_edge_to_person_centre():
    """The robot drives at 1 m/s to x = 1.3 and stops, 0.72 m from someone's centre: 0.42 m from
    its edge to their centre (HuNavSim's intrusion, < 0.45), 0.17 m edge to edge."""
    n = 30
    xs = np.minimum(0.1 * np.arange(n), 1.3)
    poses = np.column_stack([xs, np.zeros(n), np.zeros(n)])
    person = np.tile([[2.02, 0.0]], (n, 1, 1))
    m = episode_metrics(record(poses, people_xy=person, radii=[0.25]))
    # edge to centre 1.72 - x < 0.45 from x = 1.3 on (step ends t = 1.3 .. 2.9: 17 steps)
    assert m["intimate_hunav_time_s"] == pytest.approx(1.7)
    assert m["intimate_hunav_robot_time_s"] == pytest.approx(0.1)  # the step 1.2 -> 1.3 only
    assert m["intimate_hunav_robot_episode"] == 1.0
    # edge to edge 1.47 - x < 0.45 from x = 1.1: the step ends 1.1 .. 1.3, then held
    assert m["intimate_time_s"] == pytest.approx(1.9)
    assert m["intimate_robot_time_s"] == pytest.approx(0.3)


def test_absent_people_are_skipped_and_collisions_say_with_what():
    poses = [[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0]]
    people = np.array([[[1.0, 0.0], [np.nan, np.nan]], [[1.0, 0.0], [0.1, 0.5]],
                       [[1.0, 0.0], [np.nan, np.nan]]])
    m = episode_metrics(record(poses, people_xy=people, radii=[0.25, 0.25],
                               outcome="collision", collided_with="p1"))
    assert m["min_centre_distance_people_m"] == pytest.approx(0.5)  # p1, present once
    assert m["collision"] == m["person_collision"] == 1.0 and m["success"] == 0.0
    wall = episode_metrics(record(poses, outcome="collision", collided_with="static"))
    assert wall["collision"] == 1.0 and wall["person_collision"] == 0.0


def test_summaries_have_95_percent_intervals():
    s = summarise_values([1.0, 2.0, 3.0, math.nan])
    assert (s.mean, s.n) == (2.0, 3)
    assert s.high - s.mean == pytest.approx(4.302653 / math.sqrt(3), rel=1e-5)  # t(0.975, 2)
    assert math.isnan(summarise_values([5.0]).low)
    low, high = wilson_interval(0, 10)
    assert low == 0.0 and high == pytest.approx(0.2775, abs=1e-4)
    # all or none: the interval holds the rate itself (the figure's error bars were negative)
    assert all(wilson_interval(n, n)[1] == 1.0 and wilson_interval(0, n)[0] == 0.0
               for n in range(1, 300))
    rate = summarise_values([1.0] * 9 + [0.0], rate=True)
    assert rate.mean == 0.9 and rate.low == pytest.approx(0.5958, abs=1e-4)
    assert summarise_values([]).n == 0


def test_the_table_and_the_csv(tmp_path):
    recs = [record([[0, 0, 0], [1, 0, 0]]), record([[0, 0, 0], [0.5, 0, 0]], outcome="timeout",
                                                    goal=(2.0, 0.0, 0.0))]
    recs[1] = replace(recs[1], message="60 s without reaching the goal (1.50 m left)")
    rows = [episode_row(r) for r in recs]
    table = markdown_table(rows, "test")
    assert table.startswith("### test (2 episodes)")
    assert "| success rate | 0.500 | [0.095, 0.905] | 2 |" in table
    assert "| steps to goal (successes) | 1.000 | - | 1 |" in table
    path = write_csv(tmp_path / "out" / "m.csv", rows)
    read = list(csv.DictReader(path.open()))
    assert [r["outcome"] for r in read] == ["success", "timeout"]
    assert read[1]["message"] == "60 s without reaching the goal (1.50 m left)"  # why it ended
    assert float(read[0]["path_length_m"]) == 1.0 and read[1]["steps_to_goal"] == "nan"


def test_social_space_and_the_time_ratio_to_the_straight_line():
    # 4 m along y = 0 in 8 s at a top speed of 1 m/s (straight line: 4 s), a person at (2, 3.8):
    # edge distance 3.8 - 0.55 = 3.25 at best, 3.74 at the ends: social (< 3.6) mid-way only
    xs = np.linspace(0.0, 4.0, 81)
    poses = np.column_stack([xs, np.zeros(81), np.zeros(81)])
    people = np.tile([[2.0, 3.8]], (81, 1, 1))
    m = episode_metrics(record(poses, people_xy=people, radii=[0.25], goal=(4.0, 0.0, 0.0),
                               max_linear_mps=1.0))
    assert m["time_ratio_straight"] == pytest.approx(8.0 / 4.0)
    assert m["personal_time_s"] == 0.0
    edge = np.hypot(xs - 2.0, 3.8) - 0.55
    assert m["social_time_s"] == pytest.approx(0.1 * np.count_nonzero(edge[1:] < 3.6))
    assert 0 < m["social_time_s"] < 8.0
    unknown = episode_metrics(record(poses, goal=(4.0, 0.0, 0.0)))  # no top speed given
    assert math.isnan(unknown["time_ratio_straight"])


def group_of_three(n: int) -> np.ndarray:
    """Three members on a circle of radius 0.9 about (0, 0): o-space radius 0.9 - 0.25."""
    angles = np.array([math.pi / 2, math.pi / 2 + 2 * math.pi / 3, math.pi / 2 - 2 * math.pi / 3])
    return np.tile(0.9 * np.column_stack([np.cos(angles), np.sin(angles)])[None], (n, 1, 1))


def test_crossing_a_groups_o_space_is_an_intrusion_and_passing_by_is_not():
    # along y = -0.3 from x = -3 to 3: the robot's disc overlaps the o-space (|p - c| < 0.65 +
    # 0.3 = 0.95) while |x| < sqrt(0.95^2 - 0.3^2) = 0.901; along y = -2 it never does
    xs = np.linspace(-3.0, 3.0, 61)
    people = group_of_three(61)
    through = episode_metrics(record(np.column_stack([xs, np.full(61, -0.3), np.zeros(61)]),
                                     people_xy=people, radii=[0.25] * 3, groups=((0, 1, 2),)))
    assert through["ospace_intrusions"] == 1.0
    inside = np.hypot(xs, 0.3) < 0.95
    assert through["ospace_time_s"] == pytest.approx(0.1 * np.count_nonzero(inside[1:]))
    past = episode_metrics(record(np.column_stack([xs, np.full(61, -2.0), np.zeros(61)]),
                                  people_xy=people, radii=[0.25] * 3, groups=((0, 1, 2),)))
    assert past["ospace_intrusions"] == past["ospace_time_s"] == 0.0
    # in and out twice; no group at all: not defined
    back = np.r_[xs, xs[::-1]]
    twice = episode_metrics(record(np.column_stack([back, np.full(122, -0.3), np.zeros(122)]),
                                   people_xy=group_of_three(122), radii=[0.25] * 3,
                                   groups=((0, 1, 2),)))
    assert twice["ospace_intrusions"] == 2.0
    alone = episode_metrics(record(np.column_stack([xs, np.full(61, -0.3), np.zeros(61)]),
                                   people_xy=people, radii=[0.25] * 3))
    assert math.isnan(alone["ospace_intrusions"]) and math.isnan(alone["ospace_time_s"])


def test_the_social_individual_index():
    # a person 1.2 m (d_c) ahead all along: exp(-2); then one coming to 0.6 m: exp(-0.5)
    poses = np.zeros((3, 3))
    at_dc = episode_metrics(record(poses, people_xy=np.tile([[1.2, 0.0]], (3, 1, 1)),
                                   radii=[0.25]))
    assert at_dc["sii_max"] == pytest.approx(math.exp(-2)) and at_dc["sii_max"] < 0.14
    people = np.array([[[1.2, 0.0], [np.nan, np.nan]], [[1.2, 0.0], [0.0, 0.6]],
                       [[1.2, 0.0], [np.nan, np.nan]]])
    closer = episode_metrics(record(poses, people_xy=people, radii=[0.25, 0.25]))
    assert closer["sii_max"] == pytest.approx(math.exp(-0.5))
    assert closer["sii_mean"] == pytest.approx((2 * math.exp(-2) + math.exp(-0.5)) / 3)
    assert math.isnan(episode_metrics(record(poses))["sii_max"])  # nobody: not defined


def test_the_bootstrap_interval_stays_within_the_values():
    # skewed non-negative values (a few long times): the t interval goes below 0, the
    # percentile bootstrap's cannot; both hold the mean; the same numbers every run
    values = [0.0] * 8 + [5.0, 9.0]
    t = summarise_values(values)
    boot = summarise_values(values, interval="bootstrap")
    assert t.low < 0 <= boot.low <= boot.mean == t.mean <= boot.high <= 9.0
    assert boot == summarise_values(values, interval="bootstrap")
    assert summarise_values([2.0, 2.0], interval="bootstrap") == Summary(2.0, 2.0, 2.0, 2)
    assert summarise_values([1.0, 0.0], rate=True, interval="bootstrap").low == (
        wilson_interval(1, 2)[0])  # rates keep Wilson's
    with pytest.raises(ValueError, match="interval='bca'"):
        summarise_values(values, interval="bca")


def test_an_episode_the_controller_ended_itself_is_a_give_up():
    poses = [[0, 0, 0], [0.1, 0, 0]]
    m = episode_metrics(record(poses, outcome="unreachable", goal=(3.0, 0.0, 0.0)))
    assert m["gave_up"] == 1.0 and m["success"] == m["collision"] == m["timeout"] == 0.0
    for outcome in ("success", "collision", "timeout"):
        assert episode_metrics(record(poses, outcome=outcome))["gave_up"] == 0.0
