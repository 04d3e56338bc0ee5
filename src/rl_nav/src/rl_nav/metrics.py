"""Social-navigation metrics of recorded episodes, and their summary table (ROS-free, numpy).

`episode_metrics(record)` computes, from an `rl_nav.episodes.EpisodeRecord` (or anything with
its fields: times ``t_s``, base ``poses`` and executed ``velocities`` at the same N + 1 samples,
``commands``, the people's true positions ``people_xy`` at those samples, the goal, the outcome),
one flat ``dict`` of floats. Notation: samples i = 0..N at times t_i, robot position p_i and
heading th_i, executed velocities (v_i, w_i); dt_i = t_i - t_(i-1); a per-step quantity is taken
at the step's end (i = 1..N) and weighted by dt_i. "Edge" distances are between the robot's disc
and a person's disc (centre distance - robot radius - that person's radius); "centre" distances
between their centres.

Keys and definitions:

- ``success``, ``collision``, ``timeout``: 1 if the outcome is that, else 0 (any other outcome,
  e.g. the MPC's own ``unreachable``, is none of them);
- ``gave_up``: 1 for any other outcome: the controller ended the episode itself (the MPC's
  ``unreachable`` after its progress watchdog, ``failed``, ...);
- ``person_collision``: 1 if the collision was with a person (the base refused a step into
  their disc);
- ``steps``, ``duration_s``: the episode's control steps N, and t_N - t_0;
- ``steps_to_goal``, ``time_to_goal_s``: N and t_N - t_0 of a successful episode, else NaN
  (steps count the controller's own steps: 0.2 s for the env's policy, 0.1 s for the MPC);
- ``path_length_m``: L = sum over i of |p_i - p_(i-1)|;
- ``straight_line_m``: |goal - p_0|;
- ``path_ratio_straight``: (L + |goal - p_N|) / straight_line_m, the path completed to the goal
  by a straight bit (a success ends within the goal tolerance, 0.3 m, short of the goal), so
  >= 1; successful episodes only (NaN otherwise);
- ``global_path_m``, ``path_ratio_global``: the length of the MPC's fast-marching global path
  start -> goal on the static map, and the completed path (as above) over it (successes only);
- ``path_irregularity_rad_per_m``: the unnecessary turning per metre of path, as SocNavBench
  and Guzzi et al. (2013) define it: the total rotation of the robot minus the least rotation
  needed to reach the goal by the direct path (the initial turn to face it; the goal's own
  heading is not asked for), over L:
  max(sum_i |wrap(th_i - th_(i-1))| - |wrap(bearing(p_0 -> goal) - th_0)|, 0) / L;
  NaN when L < 0.05 m;
- ``total_rotation_rad``: sum_i |wrap(th_i - th_(i-1))|;
- ``min_distance_people_m``, ``mean_distance_people_m``: the edge distance to the nearest
  person, its minimum over the samples 0..N and its mean over them; NaN with nobody;
- ``min_centre_distance_people_m``, ``mean_centre_distance_people_m``: the same, centre to
  centre;
- ``intimate_time_s``: sum of dt_i over the steps whose end has the nearest person's edge
  distance < 0.45 m (``intimate_m``); ``personal_time_s``: the same for < 1.2 m
  (``personal_m``; it includes the intimate time);
- ``intimate_robot_time_s``: the part of ``intimate_time_s`` that the robot brought about: sum
  of dt_i over the steps ending with someone's edge distance < ``intimate_m`` while the robot's
  own displacement p_i - p_(i-1) took it towards that person (its component along the
  direction from p_(i-1) to them above ``still_linear_mps`` x dt_i). A walker who comes at a
  robot standing still, or passing by, counts in ``intimate_time_s`` only;
- ``intimate_episode``, ``intimate_robot_episode``: 1 if the episode has any such step, 0 if not
  (their mean: the share of episodes with an intrusion, and with one the robot brought about);
- ``intimate_hunav_time_s``, ``intimate_hunav_robot_time_s``, ``intimate_hunav_robot_episode``:
  the same by HuNavSim's definition of the distance (``hunav_evaluator``'s space intrusions): the
  robot's edge to the person's *centre* (the centre distance minus the robot's radius only), the
  distance that the MPC's safety check keeps >= 0.45 m;
- ``jerk_linear_mps3``, ``jerk_angular_radps3``: the mean magnitude of the jerk d2v/dt2 (and
  d2w/dt2) of the executed velocities, resampled (linear interpolation) every
  ``jerk_dt_s`` = 0.2 s from t_0 to t_N: mean |v_(k+1) - 2 v_k + v_(k-1)| / jerk_dt_s^2 (m/s^3,
  rad/s^3); one period for every controller, as a finite difference grows with 1 / dt^2; NaN
  under 3 resampled points;
- ``time_not_moving_s``: sum of dt_i over the steps ending with |v_i| < 0.01 m/s and
  |w_i| < 0.02 rad/s (HuNavSim's thresholds);
- ``social_time_s``: as ``personal_time_s`` for < 3.6 m (``social_m``; it includes the
  personal time). HuNavSim reports the three spaces as disjoint bands in % of the samples:
  its personal band is ``personal_time_s - intimate_time_s`` over ``duration_s``;
- ``time_ratio_straight``: time_to_goal_s over the time of the straight line at the base's top
  speed, straight_line_m / max_linear_mps (successes; >= 1 up to the goal tolerance);
- ``ospace_intrusions``, ``ospace_time_s``: a group's o-space (Kendon's F-formation) is the
  disc at the mean of its present members of radius (their mean distance to it) - the person
  radius, the free space they face; the robot intrudes while its disc overlaps one:
  |p_i - c_g| < r_o + robot radius. Intrusions: how many times it entered (already inside at
  i = 0 counts once); time: sum of dt_i over the steps ending inside. NaN with no group;
- ``sii_max``, ``sii_mean``: Truong and Ngo's (2017) Social Individual Index,
  SII_i = max over people of exp(-|p_i - q_k|^2 / (2 sigma_p^2)), sigma_p = d_c / 2, centre
  distances, d_c = 1.2 m (``sii_distance_m``, Hall's personal distance): 1 on a person,
  exp(-2) = 0.135 at d_c (their comfort bound is SII < 0.14); its peak and its mean over the
  samples with someone present; NaN with nobody.

`summarise(rows)` gives per key the mean and its 95 % confidence interval over the episodes where
the value is finite (Student's t, mean +- t_(0.975, n-1) s / sqrt(n); none for n < 2); rates
(``success``, ...) get Wilson's 95 % score interval. ``interval="bootstrap"`` gives the means
the percentile bootstrap's instead (`BOOTSTRAP_RESAMPLES` resamples, seeded: the same numbers
every run), which stays within the values' range (a time is never below 0) where a few skewed
values make the t interval cross it. `markdown_table(rows)` prints it.

Example::

    rows = [episode_metrics(r) for r in records]
    print(markdown_table(rows, "policy"))
    write_csv("metrics.csv", rows)
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats
from spring_common.people import wrap_angle

Z95 = 1.959963984540054  # the standard normal's 0.975 quantile
INTERVALS = ("t", "bootstrap")
BOOTSTRAP_RESAMPLES = 10_000
BOOTSTRAP_SEED = 0


@dataclass(frozen=True)
class MetricParams:
    """Thresholds of the metrics (m, s, m/s, rad/s); defaults as in the module's table."""

    intimate_m: float = 0.45
    personal_m: float = 1.2
    social_m: float = 3.6
    sii_distance_m: float = 1.2
    jerk_dt_s: float = 0.2
    still_linear_mps: float = 0.01
    still_angular_radps: float = 0.02
    min_irregularity_path_m: float = 0.05

    def __post_init__(self) -> None:
        for name in ("intimate_m", "personal_m", "social_m", "sii_distance_m", "jerk_dt_s",
                     "still_linear_mps", "still_angular_radps", "min_irregularity_path_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"MetricParams.{name}={value!r} must be a finite number > 0")


@dataclass(frozen=True)
class Metric:
    """One row of the summary table: ``key`` of `episode_metrics`, its label and unit, whether
    it is a rate (0/1 per episode), and over which episodes it is defined (for the reader)."""

    key: str
    label: str
    rate: bool = False


TABLE = (
    Metric("success", "success rate", rate=True),
    Metric("collision", "collision rate", rate=True),
    Metric("person_collision", "collision with a person, rate", rate=True),
    Metric("timeout", "timeout rate", rate=True),
    Metric("gave_up", "gave up (e.g. the MPC's unreachable), rate", rate=True),
    Metric("steps_to_goal", "steps to goal (successes)"),
    Metric("time_to_goal_s", "time to goal (s, successes)"),
    Metric("path_length_m", "path length (m)"),
    Metric("path_ratio_straight", "path length / straight line (successes)"),
    Metric("path_ratio_global", "path length / global path (successes)"),
    Metric("time_ratio_straight", "time / straight line at top speed (successes)"),
    Metric("path_irregularity_rad_per_m", "path irregularity (rad/m)"),
    Metric("min_distance_people_m", "min distance to people, edge to edge (m)"),
    Metric("mean_distance_people_m", "mean distance to the nearest person, edge (m)"),
    Metric("min_centre_distance_people_m", "min distance to people, centre to centre (m)"),
    Metric("intimate_time_s", "time in intimate space, < 0.45 m edge (s)"),
    Metric("intimate_robot_time_s", "... of which the robot moved towards them (s)"),
    Metric("intimate_episode", "episodes with someone < 0.45 m edge to edge, rate", rate=True),
    Metric("intimate_robot_episode", "... by the robot's own move, rate", rate=True),
    Metric("intimate_hunav_time_s",
           "time in intimate space as HuNavSim: < 0.45 m robot edge to person centre (s)"),
    Metric("intimate_hunav_robot_time_s",
           "... of which the robot moved towards them, HuNavSim (s)"),
    Metric("intimate_hunav_robot_episode",
           "episodes with such an intrusion by the robot's own move, rate", rate=True),
    Metric("personal_time_s", "time in personal space, < 1.2 m edge (s)"),
    Metric("social_time_s", "time in social space, < 3.6 m edge (s)"),
    Metric("ospace_intrusions", "group o-space intrusions (episodes with groups)"),
    Metric("ospace_time_s", "time in a group's o-space (s, episodes with groups)"),
    Metric("sii_max", "Social Individual Index, peak (< 0.14: comfortable)"),
    Metric("sii_mean", "Social Individual Index, mean"),
    Metric("jerk_linear_mps3", "mean linear jerk (m/s^3)"),
    Metric("jerk_angular_radps3", "mean angular jerk (rad/s^3)"),
    Metric("time_not_moving_s", "time not moving (s)"),
)


def path_length(xy: np.ndarray) -> float:
    """Sum of the segment lengths of an (N, 2) polyline (m)."""
    xy = np.asarray(xy, float).reshape(-1, 2)
    return float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum()) if len(xy) > 1 else 0.0


def total_rotation(yaw: np.ndarray) -> float:
    """Sum of abs(wrap(th_i - th_(i-1))) (rad)."""
    yaw = np.asarray(yaw, float)
    return float(sum(abs(wrap_angle(float(d))) for d in np.diff(yaw)))


def path_irregularity(poses: np.ndarray, goal_xy: Sequence[float],
                      min_path_m: float = 0.05) -> float:
    """Unnecessary turning per metre (rad/m): see the module's table; NaN on a path < min_path_m.

    Example: a straight line towards the goal, 0; a path that turns left by 1 rad and back
    along 2 m, (2 - 0) / 2 = 1 rad/m.
    """
    poses = np.asarray(poses, float).reshape(-1, 3)
    length = path_length(poses[:, :2])
    if length < min_path_m:
        return math.nan
    x0, y0, th0 = poses[0]
    needed = abs(wrap_angle(math.atan2(goal_xy[1] - y0, goal_xy[0] - x0) - th0))
    return max(total_rotation(poses[:, 2]) - needed, 0.0) / length


def nearest_distances(robot_xy: np.ndarray, people_xy: np.ndarray, robot_radius_m: float,
                      people_radius_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per sample, the centre and the edge distance (m) to the nearest present person ((N+1,)
    each; inf where nobody is present). The nearest by edge distance, the nearest by centre
    distance (they differ only with unequal radii)."""
    robot_xy = np.asarray(robot_xy, float).reshape(-1, 2)
    n = len(robot_xy)
    people_xy = np.asarray(people_xy, float).reshape(n, -1, 2)
    if people_xy.shape[1] == 0:
        return np.full(n, math.inf), np.full(n, math.inf)
    centre = np.linalg.norm(people_xy - robot_xy[:, None, :], axis=2)  # NaN: absent
    edge = centre - robot_radius_m - np.asarray(people_radius_m, float)[None, :]
    centre = np.where(np.isnan(centre), math.inf, centre)
    edge = np.where(np.isnan(edge), math.inf, edge)
    return centre.min(axis=1), edge.min(axis=1)


def closing_in(robot_xy: np.ndarray, people_xy: np.ndarray, robot_radius_m: float,
               people_radius_m: np.ndarray, t_s: np.ndarray, within_m: float,
               min_speed_mps: float) -> np.ndarray:
    """Per step i = 1..N, whether the robot ended it within ``within_m`` (edge) of someone
    after its own displacement took it towards them faster than ``min_speed_mps`` ((N,))."""
    robot_xy = np.asarray(robot_xy, float).reshape(-1, 2)
    n = len(robot_xy)
    people_xy = np.asarray(people_xy, float).reshape(n, -1, 2)
    if people_xy.shape[1] == 0 or n < 2:
        return np.zeros(max(n - 1, 0), bool)
    rel = people_xy[1:] - robot_xy[:-1, None, :]
    dist = np.linalg.norm(rel, axis=2)
    step = np.diff(robot_xy, axis=0)[:, None, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        towards = (step * rel).sum(axis=2) / dist          # m along the way to each person
        speed = towards / np.diff(np.asarray(t_s, float))[:, None]
    edge = (np.linalg.norm(people_xy[1:] - robot_xy[1:, None, :], axis=2) - robot_radius_m
            - np.asarray(people_radius_m, float)[None, :])
    return ((edge < within_m) & (speed > min_speed_mps)).any(axis=1)  # NaN (absent): False


def ospace_inside(robot_xy: np.ndarray, people_xy: np.ndarray, groups: Sequence[Sequence[int]],
                  robot_radius_m: float, person_radius_m: np.ndarray) -> np.ndarray:
    """Per sample, whether the robot's disc overlaps any group's o-space (see the module doc).

    A group counts at a sample where at least two of its members are present.
    """
    robot_xy = np.asarray(robot_xy, float).reshape(-1, 2)
    people_xy = np.asarray(people_xy, float).reshape(len(robot_xy), -1, 2)
    radii = np.asarray(person_radius_m, float)
    inside = np.zeros(len(robot_xy), bool)
    for members in groups:
        xy = people_xy[:, list(members)]                        # (N+1, m, 2), NaN: absent
        present = np.isfinite(xy[..., 0])
        ok = present.sum(axis=1) >= 2
        with np.errstate(invalid="ignore"):
            centre = np.nanmean(np.where(present[..., None], xy, np.nan), axis=1)
            spread = np.nanmean(np.linalg.norm(xy - centre[:, None], axis=2), axis=1)
        r_o = np.maximum(spread - float(radii[list(members)].mean()), 0.0)
        d = np.linalg.norm(robot_xy - centre, axis=1)
        inside |= ok & (np.nan_to_num(d, nan=np.inf) < r_o + robot_radius_m)
    return inside


def social_individual_index(robot_xy: np.ndarray, people_xy: np.ndarray,
                            distance_m: float = 1.2) -> np.ndarray:
    """Per sample, Truong and Ngo's SII, max_k exp(-d_k^2 / (2 (d_c / 2)^2)) over the present
    people (centre distances d_k); NaN where nobody is present.

    Example: one person 1.2 m away (= d_c), exp(-2) = 0.135.
    """
    robot_xy = np.asarray(robot_xy, float).reshape(-1, 2)
    people_xy = np.asarray(people_xy, float).reshape(len(robot_xy), -1, 2)
    if people_xy.shape[1] == 0:
        return np.full(len(robot_xy), math.nan)
    d2 = np.sum((people_xy - robot_xy[:, None, :]) ** 2, axis=2)
    sigma = distance_m / 2
    with np.errstate(invalid="ignore"):
        sii = np.exp(-d2 / (2 * sigma**2))
    peak = np.nan_to_num(sii, nan=-1.0).max(axis=1)
    return np.where(peak < 0, math.nan, peak)


def mean_jerk(t_s: np.ndarray, values: np.ndarray, dt_s: float) -> float:
    """Mean abs of the second difference / dt^2 of ``values`` resampled every ``dt_s``."""
    t_s = np.asarray(t_s, float)
    if len(t_s) < 2 or t_s[-1] - t_s[0] < 2 * dt_s - 1e-9:
        return math.nan
    grid = t_s[0] + dt_s * np.arange(int(math.floor((t_s[-1] - t_s[0]) / dt_s + 1e-9)) + 1)
    resampled = np.interp(grid, t_s, np.asarray(values, float))
    return float(np.mean(np.abs(np.diff(resampled, 2)))) / dt_s**2


def episode_metrics(record: Any, params: MetricParams | None = None) -> dict[str, float]:
    """The metrics of one episode (see the module's table); every value a float (NaN: not
    defined for this episode)."""
    p = params or MetricParams()
    t = np.asarray(record.t_s, float)
    poses = np.asarray(record.poses, float).reshape(-1, 3)
    vel = np.asarray(record.velocities, float).reshape(-1, 2)
    xy = poses[:, :2]
    success = record.outcome == "success"
    collision = record.outcome == "collision"
    steps = len(t) - 1
    duration = float(t[-1] - t[0]) if len(t) else 0.0
    length = path_length(xy)
    goal_xy = np.asarray(record.goal[:2], float)
    straight = float(np.linalg.norm(goal_xy - xy[0]))
    completed = length + float(np.linalg.norm(goal_xy - xy[-1]))
    global_m = path_length(record.global_path) if len(record.global_path) > 1 else math.nan
    centre, edge = nearest_distances(xy, record.people_xy, record.robot_radius_m,
                                     record.people_radius_m)
    dt = np.diff(t)
    end_edge = edge[1:]
    still = (np.abs(vel[1:, 0]) < p.still_linear_mps) & (np.abs(vel[1:, 1]) < p.still_angular_radps)

    groups = tuple(record.groups)
    inside = ospace_inside(xy, record.people_xy, groups, record.robot_radius_m,
                           record.people_radius_m)
    entries = float(np.count_nonzero(inside[1:] & ~inside[:-1]) + int(inside[0]))
    robot_in = closing_in(xy, record.people_xy, record.robot_radius_m, record.people_radius_m,
                          t, p.intimate_m, p.still_linear_mps)
    points = np.zeros_like(np.asarray(record.people_radius_m, float))  # HuNavSim: to the centre
    _, hunav = nearest_distances(xy, record.people_xy, record.robot_radius_m, points)
    hunav_in = hunav[1:] < p.intimate_m
    hunav_robot_in = closing_in(xy, record.people_xy, record.robot_radius_m, points, t,
                                p.intimate_m, p.still_linear_mps)
    sii = social_individual_index(xy, record.people_xy, p.sii_distance_m)
    v_max = float(record.max_linear_mps)
    straight_time = straight / v_max if v_max > 0 else math.nan

    def finite_or_nan(a: np.ndarray, f) -> float:
        a = a[np.isfinite(a)]
        return float(f(a)) if len(a) else math.nan

    return {
        "success": float(success),
        "collision": float(collision),
        "person_collision": float(collision and record.collided_with not in (None, "static")),
        "timeout": float(record.outcome == "timeout"),
        "gave_up": float(record.outcome not in ("success", "collision", "timeout")),
        "steps": float(steps),
        "duration_s": duration,
        "steps_to_goal": float(steps) if success else math.nan,
        "time_to_goal_s": duration if success else math.nan,
        "path_length_m": length,
        "straight_line_m": straight,
        "path_ratio_straight": completed / straight if success and straight > 0 else math.nan,
        "global_path_m": global_m,
        "path_ratio_global": completed / global_m if success and global_m > 0 else math.nan,
        "path_irregularity_rad_per_m": path_irregularity(poses, goal_xy,
                                                         p.min_irregularity_path_m),
        "total_rotation_rad": total_rotation(poses[:, 2]),
        "min_distance_people_m": finite_or_nan(edge, np.min),
        "mean_distance_people_m": finite_or_nan(edge, np.mean),
        "min_centre_distance_people_m": finite_or_nan(centre, np.min),
        "mean_centre_distance_people_m": finite_or_nan(centre, np.mean),
        "intimate_time_s": float(dt[end_edge < p.intimate_m].sum()),
        "intimate_robot_time_s": float(dt[robot_in].sum()),
        "intimate_episode": float((end_edge < p.intimate_m).any()),
        "intimate_robot_episode": float(robot_in.any()),
        "intimate_hunav_time_s": float(dt[hunav_in].sum()),
        "intimate_hunav_robot_time_s": float(dt[hunav_robot_in].sum()),
        "intimate_hunav_robot_episode": float(hunav_robot_in.any()),
        "personal_time_s": float(dt[end_edge < p.personal_m].sum()),
        "jerk_linear_mps3": mean_jerk(t, vel[:, 0], p.jerk_dt_s),
        "jerk_angular_radps3": mean_jerk(t, vel[:, 1], p.jerk_dt_s),
        "time_not_moving_s": float(dt[still].sum()),
        "social_time_s": float(dt[end_edge < p.social_m].sum()),
        "time_ratio_straight": (duration / straight_time
                                if success and straight_time > 0 else math.nan),
        "ospace_intrusions": entries if groups else math.nan,
        "ospace_time_s": float(dt[inside[1:]].sum()) if groups else math.nan,
        "sii_max": finite_or_nan(sii, np.max),
        "sii_mean": finite_or_nan(sii, np.mean),
    }


@dataclass(frozen=True)
class Summary:
    """Mean (a rate for 0/1 values), its 95 % interval [low, high], over n finite values."""

    mean: float
    low: float
    high: float
    n: int


def wilson_interval(successes: float, n: int) -> tuple[float, float]:
    """Wilson's 95 % score interval of a proportion (0, 1 at the ends; NaN for n = 0)."""
    if n == 0:
        return math.nan, math.nan
    phat, z2 = successes / n, Z95**2
    centre = (phat + z2 / (2 * n)) / (1 + z2 / n)
    half = Z95 * math.sqrt(phat * (1 - phat) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    # exactly 0 and 1 at the ends: rounding put 10 of 10 at [0.72, 0.99999...], below the rate
    low = 0.0 if successes <= 0 else max(centre - half, 0.0)
    high = 1.0 if successes >= n else min(centre + half, 1.0)
    return low, high


def bootstrap_interval(values: np.ndarray) -> tuple[float, float]:
    """The percentile bootstrap's 95 % interval of the mean of ``values`` (n >= 2)."""
    res = stats.bootstrap((np.asarray(values, float),), np.mean, vectorized=True,
                          n_resamples=BOOTSTRAP_RESAMPLES, method="percentile",
                          rng=np.random.default_rng(BOOTSTRAP_SEED))
    return float(res.confidence_interval.low), float(res.confidence_interval.high)


def summarise_values(values: Sequence[float], rate: bool = False,
                     interval: str = "t") -> Summary:
    """`Summary` of the finite ``values``: Wilson's interval if ``rate``, else Student's t
    (``interval="t"``) or the percentile bootstrap (``"bootstrap"``)."""
    if interval not in INTERVALS:
        raise ValueError(f"interval={interval!r}: one of {', '.join(INTERVALS)}")
    a = np.asarray([v for v in values if math.isfinite(v)], float)
    n = len(a)
    if n == 0:
        return Summary(math.nan, math.nan, math.nan, 0)
    mean = float(a.mean())
    if rate:
        return Summary(mean, *wilson_interval(float(a.sum()), n), n)
    if n < 2:
        return Summary(mean, math.nan, math.nan, n)
    if interval == "bootstrap":
        if np.ptp(a) == 0:  # every value alike: no spread to resample
            return Summary(mean, mean, mean, n)
        return Summary(mean, *bootstrap_interval(a), n)
    half = float(stats.t.ppf(0.975, n - 1)) * float(a.std(ddof=1)) / math.sqrt(n)
    return Summary(mean, mean - half, mean + half, n)


def summarise(rows: Sequence[Mapping[str, float]], table: Sequence[Metric] = TABLE,
              interval: str = "t") -> dict[str, Summary]:
    """Per metric of ``table``, the `Summary` over the episodes ``rows``."""
    return {m.key: summarise_values([r[m.key] for r in rows], m.rate, interval)
            for m in table}


def _fmt(x: float) -> str:
    if not math.isfinite(x):
        return "-"
    return f"{x:.3f}" if abs(x) < 100 else f"{x:.1f}"


def markdown_table(rows: Sequence[Mapping[str, float]], title: str | None = None,
                   table: Sequence[Metric] = TABLE, interval: str = "t") -> str:
    """The summary of ``rows`` as a markdown table: metric, mean (or rate), 95 % CI, n."""
    out = [f"### {title} ({len(rows)} episodes)", ""] if title else []
    out += ["| metric | mean | 95% CI | n |", "|---|---|---|---|"]
    for m, s in zip(table, summarise(rows, table, interval).values(), strict=True):
        ci = f"[{_fmt(s.low)}, {_fmt(s.high)}]" if math.isfinite(s.low) else "-"
        out.append(f"| {m.label} | {_fmt(s.mean)} | {ci} | {s.n} |")
    return "\n".join(out) + "\n"


def markdown_comparison(rows: Mapping[str, Sequence[Mapping[str, float]]],
                        table: Sequence[Metric] = TABLE, interval: str = "t") -> str:
    """The controllers side by side (a column each): mean [95 % CI] per metric."""
    names = list(rows)
    sums = {n: summarise(rows[n], table, interval) for n in names}
    out = ["| metric | " + " | ".join(names) + " |", "|---" * (len(names) + 1) + "|"]
    for m in table:
        cells = []
        for n in names:
            s = sums[n][m.key]
            ci = f" [{_fmt(s.low)}, {_fmt(s.high)}]" if math.isfinite(s.low) else ""
            cells.append(_fmt(s.mean) + ci)
        out.append(f"| {m.label} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def write_csv(path: str | Path, rows: Sequence[Mapping[str, Any]]) -> Path:
    """Rows (dicts with the same keys) as CSV with a header; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else [])
        writer.writeheader()
        writer.writerows(rows)
    return path


def episode_row(record: Any, params: MetricParams | None = None) -> dict[str, Any]:
    """One CSV row: the controller, the scenario's seed, how it ended and why (the message:
    the watchdog's names whose space held the robot back), then `episode_metrics`."""
    return {"controller": record.controller, "scenario_seed": record.scenario_seed,
            "outcome": record.outcome, "message": record.message,
            "collided_with": record.collided_with or "",
            "period_s": record.period_s, **episode_metrics(record, params)}
