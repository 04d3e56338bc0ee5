"""The navigation behaviours (go to, join, follow, guide) on top of the planner and the MPC.

ROS-free: the node hands an `Observation` (time, robot pose, people, groups, maps) to
`Navigator.step` at the control rate and gets a `Command` (velocities, feedback distance, and an
`Outcome` when the goal ends). Goals are validated by `Navigator.start`, which returns an
`Outcome` at once for a bad one (unknown id, non-finite pose, goal in an obstacle, no map).

The local controller that turns the current waypoint into a command is pluggable
(`local_control`): the social MPC by default; everything else here holds for any of them.

Modes:
- GO_TO a pose: global path, line-of-sight waypoints, MPC; at the goal, turn in place to its yaw.
- JOIN a person or group (GO_TO with a person/group target does the same): the approach pose
  (`approach.approach_pose`), recomputed as people move, then face the target.
- FOLLOW a person: keep ``follow_distance_m`` from them, facing them, until preempted or the
  timeout (which ends the goal with SUCCEEDED: it is the requested duration).
- GUIDE a person to a pose: go to the pose, slower when they fall behind, waiting when far;
  when they have been out of the camera's view for ``memory_s``, stop and turn to look for them.

Memory: the head camera sees a narrow cone, so people (the target above all) drop out of view
while the robot turns or goes around someone. A person out of view stays in the scene at their
last pose (moved on at their last velocity for up to a second) for ``modes.memory_s``, or for
``modes.still_memory_s`` if they stood still (someone standing behind the robot as it turns to
leave is still there); a target unseen for ``memory_s`` ends the goal with TARGET_LOST. A group
is published with the members in view only: it keeps every member seen in it within
``memory_s`` (a group of three seen two at a time is still joined as a group of three).

Patience: after ``modes.patience_s`` without getting ``modes.patience_progress_m`` closer to the
goal, everyone's space weakens for the MPC (as a JOIN target's does near the end), so that the
robot passes someone standing past a doorway or in a narrow gap, outside their intimate space
(the safety check), rather than wait (or creep back and forth) in front of them until the
progress watchdog gives up (``stuck_timeout_s``); progress restores the spaces.

Safety: a step whose first predicted move would enter an obstacle margin deeper, or someone's
intimate space, stops the forward motion; a speed from which the base could not stop short of an
obstacle along its arc (two control periods of latency, then braking at its deceleration) is
halved, quartered or zeroed, and where it is zeroed the robot turns in place towards the nearest
heading clear ahead; stale inputs stop the robot (the node aborts after a while).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import IntEnum
from typing import TYPE_CHECKING

import numpy as np

from social_mpc_nav import social
from social_mpc_nav.approach import ApproachResult, approach_pose
from social_mpc_nav.config import NavConfig, RobotBounds
from social_mpc_nav.global_path import GlobalPlanner, Path, PlanningError
from social_mpc_nav.grid import Grid
from social_mpc_nav.local_control import ControlInput, LocalController, MpcController
from social_mpc_nav.social import GroupState, PersonState, wrap_angle

if TYPE_CHECKING:
    from social_mpc_nav.mpc import Problem

BESIDE_GOAL_M = 0.5  # this close to a final pose behind it, the robot goes there without its yaw
SWEEP_DT_S = 0.05  # the safety check's time step along the stopping arc (s): 5 cm at 1 m/s
# headings the safety check looks at, either side, when every arc of the MPC's command is
# refused: the robot turns in place towards the nearest one clear ahead (rad)
TURN_CANDIDATES_RAD = tuple(0.1 * k for k in range(1, 9))
SWEEP_TOLERANCE = 0.005  # F_obs's interpolation wobble along a wall (m): no stop driving beside it
BLOCKED_AHEAD_M = 3.0  # the watchdog names whose space the path crosses this far ahead (m)


class Status(IntEnum):
    """spring_nvb_msgs/NavigateResult status codes."""

    SUCCEEDED = 0
    TIMED_OUT = 1
    PREEMPTED = 2
    INVALID_GOAL = 3
    UNREACHABLE = 4
    TARGET_LOST = 5
    FAILED = 6


class Target(IntEnum):
    POSE = 0
    PERSON = 1
    GROUP = 2


class Mode(IntEnum):
    GO_TO = 0
    JOIN = 1
    FOLLOW = 2
    GUIDE = 3


@dataclass(frozen=True)
class Goal:
    """A Navigate goal with its pose already in ``map`` (the node transforms base_footprint)."""

    target: Target
    mode: Mode
    target_id: str = ""
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0)
    timeout_s: float = 0.0


def describe_goal(goal: Goal) -> str:
    """A short readable description of ``goal`` (the activity of the base's claim).

    Example: ``describe_goal(Goal(Target.GROUP, Mode.JOIN, "g1"))`` -> ``"join group 'g1'"``.
    """
    x, y = goal.pose[0], goal.pose[1]
    kind = {Target.PERSON: "person", Target.GROUP: "group"}.get(goal.target, "")
    if goal.mode == Mode.GUIDE:
        return f"guide person '{goal.target_id}' to ({x:.2f}, {y:.2f})"
    if goal.mode == Mode.FOLLOW:
        return f"follow {kind or 'person'} '{goal.target_id}'"
    if goal.target == Target.POSE:
        return f"go to ({x:.2f}, {y:.2f})"
    return f"join {kind} '{goal.target_id}'"


@dataclass(frozen=True)
class Outcome:
    status: Status
    message: str


@dataclass
class Observation:
    """What the node knows at ``t_s``: fresh inputs only (None/empty when stale or missing)."""

    t_s: float
    robot: tuple[float, float, float] | None
    people: dict[str, PersonState] = field(default_factory=dict)
    groups: dict[str, tuple[str, ...]] = field(default_factory=dict)
    static_mask: Grid | None = None  # the global map's obstacles (bool)
    obstacles: Grid | None = None  # F_obs of static and dynamic obstacles


@dataclass
class Command:
    v: float
    omega: float
    distance: float = math.nan
    outcome: Outcome | None = None
    phase: str = ""


@dataclass
class Progress:
    """The progress watchdog's memory: the best distance to a target that may move.

    An approach pose is chosen again as the people move (or as more of a group comes into
    view), and may jump to the far side of a group: the distance to it then grows for a while
    without the robot being stuck. So the best distance starts again from the current one when
    the target moves by more than ``moved_m``; the time of the last progress is kept, and
    getting ``gain_m`` closer to the new target counts as progress at once."""

    gain_m: float = 0.1
    moved_m: float = 0.3
    best_m: float = math.inf
    target: tuple[float, float] | None = None
    t_s: float = 0.0

    def update(self, target_xy: tuple[float, float], distance_m: float, now_s: float) -> float:
        """Record one step; returns the time (s) since the last progress."""
        if self.target is None or math.dist(target_xy, self.target) > self.moved_m:
            self.target, self.best_m = tuple(target_xy), distance_m
        if distance_m < self.best_m - self.gain_m:
            self.best_m, self.t_s = distance_m, now_s
        return now_s - self.t_s


class Navigator:
    """One goal at a time; `start`, then `step` at the control rate until an outcome.

    ``controller``: the local controller (`local_control.LocalController`) that turns the
    current waypoint into a command; default the social MPC (`local_control.MpcController`).
    """

    def __init__(self, config: NavConfig, bounds: RobotBounds,
                 controller: LocalController | None = None):
        self.cfg, self.bounds = config, bounds
        self.planner = GlobalPlanner(config.planner, bounds.radius_m,
                                     bounds.radius_m + config.mpc.inflation_m)
        self.controller = controller if controller is not None else MpcController(config, bounds)
        self.goal: Goal | None = None
        self.u_prev = np.zeros(2)
        self.v_base = 0.0  # the base's forward speed as it follows our commands (m/s)
        self.press_side = 0.0  # pressed against an obstacle: the side it turns to (+1, -1)
        self.memory: dict[str, tuple[float, PersonState]] = {}
        self.group_memory: dict[str, dict[str, float]] = {}  # group -> member -> last seen in it
        self._reset_goal_state()

    # -- goal life cycle ------------------------------------------------------------------
    def _reset_goal_state(self) -> None:
        self.t_start = 0.0
        self.path: Path | None = None
        self.wp_index = 0
        self.t_plan = -math.inf
        self.plan_goal: tuple[float, float] | None = None
        self.final: tuple[float, float, float] | None = None
        self.approach: ApproachResult | None = None
        self.t_approach = -math.inf
        self.rotating = False
        self.target_last_seen = 0.0
        self.target_state: PersonState | None = None
        self.progress = Progress()
        self.headway = Progress(gain_m=self.cfg.modes.patience_progress_m)  # for patience_s
        self.t_stale = None

    def start(self, goal: Goal, obs: Observation) -> Outcome | None:
        """Validate and accept ``goal``; an `Outcome` (and no goal) if it is rejected."""
        self.goal = None
        self._reset_goal_state()
        self.controller.reset()
        # people seen within memory_s count, across goals too: a person just out of the camera's
        # view (the robot turned to talk to someone else) is still a valid target
        obs = self._remember(obs)
        bad = self._validate(goal, obs)
        if bad is not None:
            return bad
        self.goal = goal
        self.t_start = self.progress.t_s = self.headway.t_s = obs.t_s
        # a target known from memory only was last seen before the goal: count from then
        self.target_last_seen, self.target_state = self._last_sighting(goal, obs.t_s)
        if goal.target == Target.POSE or goal.mode == Mode.GUIDE:
            try:
                self.planner.check_goal(obs.static_mask, goal.pose[:2])
                if obs.robot is not None:
                    self._plan(obs, goal.pose[:2])
            except PlanningError as err:
                self.goal = None
                status = Status.INVALID_GOAL if err.kind == "invalid" else Status.UNREACHABLE
                return Outcome(status, str(err))
        elif self._needs_approach(goal):
            self._update_approach(obs, force=True)
            if self.approach.pose is None and self.cfg.approach.on_no_pose == "abort":
                why = f"no approach pose for {self._target_name()}: {self.approach.reason}"
                self.goal = None
                return Outcome(Status.UNREACHABLE, why)
        return None

    def cancel(self) -> None:
        self.goal = None
        self.controller.reset()

    def forget(self) -> None:
        """Back to the state of a new Navigator, but for the compiled solver: no goal, no last
        command, no people or groups in memory (a new episode; the clock may start again)."""
        self.cancel()
        self._reset_goal_state()
        self.u_prev = np.zeros(2)
        self.v_base = self.press_side = 0.0
        self.memory.clear()
        self.group_memory.clear()

    @property
    def last_problem(self) -> Problem | None:
        """The MPC's latest problem while a goal runs (the node's maps show its people); None
        with another controller."""
        return getattr(self.controller, "last_problem", None)

    def _last_sighting(self, goal: Goal, now_s: float) -> tuple[float, PersonState | None]:
        """When the goal's person (or a member of its group) was last seen, and how."""
        if goal.target == Target.PERSON or goal.mode == Mode.GUIDE:
            seen, state = self.memory.get(goal.target_id, (now_s, None))
            return seen, state
        if goal.target == Target.GROUP:
            times = self.group_memory.get(goal.target_id, {}).values()
            return max(times, default=now_s), None
        return now_s, None

    def see(self, obs: Observation) -> None:
        """Keep the people and groups in ``obs`` in memory while no goal runs."""
        self._remember(obs)

    def _validate(self, goal: Goal, obs: Observation) -> Outcome | None:
        if not all(math.isfinite(v) for v in (*goal.pose, goal.timeout_s)):
            return Outcome(Status.INVALID_GOAL, f"non-finite pose or timeout: pose={goal.pose}, "
                           f"timeout={goal.timeout_s}")
        if goal.timeout_s < 0:
            return Outcome(Status.INVALID_GOAL,
                           f"timeout {goal.timeout_s} s is negative (0 = none)")
        if obs.static_mask is None:
            return Outcome(Status.FAILED, "no map received yet on /map")
        if goal.mode == Mode.FOLLOW and goal.target != Target.PERSON:
            return Outcome(Status.INVALID_GOAL, "FOLLOW needs a person target (TARGET_PERSON)")
        if goal.mode == Mode.GUIDE and not goal.target_id:
            return Outcome(Status.INVALID_GOAL, "GUIDE needs target_id: the person to guide")
        if goal.target == Target.GROUP and goal.mode in (Mode.FOLLOW, Mode.GUIDE):
            return Outcome(Status.INVALID_GOAL, f"{goal.mode.name} does not take a group target")
        if goal.target == Target.PERSON or goal.mode == Mode.GUIDE:
            if goal.target_id not in obs.people:
                known = ", ".join(sorted(obs.people)) or "none"
                return Outcome(Status.INVALID_GOAL,
                               f"unknown person '{goal.target_id}'; tracked persons: {known}")
        if goal.target == Target.GROUP:
            members = [m for m in obs.groups.get(goal.target_id, ()) if m in obs.people]
            if not members:
                known = ", ".join(sorted(obs.groups)) or "none"
                return Outcome(Status.INVALID_GOAL,
                               f"unknown group '{goal.target_id}'; tracked groups: {known}")
        if obs.robot is None:
            return Outcome(Status.FAILED,
                           "the robot's pose (TF map -> base_footprint) is unavailable")
        return None

    def _needs_approach(self, goal: Goal) -> bool:
        return goal.target in (Target.PERSON, Target.GROUP) and goal.mode in (Mode.GO_TO, Mode.JOIN)

    def _target_name(self) -> str:
        g = self.goal
        if g.mode == Mode.GUIDE:
            return f"the pose (guiding '{g.target_id}')"
        return {Target.PERSON: f"person '{g.target_id}'", Target.GROUP: f"group '{g.target_id}'",
                Target.POSE: "the pose"}[g.target]

    # -- the control step -----------------------------------------------------------------
    def step(self, obs: Observation) -> Command:
        """One control step: velocities (zero when idle or stale) and the outcome when done."""
        if self.goal is None:
            return self._stop()
        goal, cfg = self.goal, self.cfg
        elapsed = obs.t_s - self.t_start
        if obs.robot is None or obs.obstacles is None or obs.static_mask is None:
            what = "robot pose (TF)" if obs.robot is None else "map"
            self.t_stale = obs.t_s if self.t_stale is None else self.t_stale
            if obs.t_s - self.t_stale > cfg.node.stale_abort_s:
                return self._end(Status.FAILED,
                                 f"no fresh {what} for {obs.t_s - self.t_stale:.1f} s")
            return self._stop(phase=f"waiting for {what}")
        self.t_stale = None
        seen = obs
        obs = self._remember(obs)
        if goal.timeout_s > 0 and elapsed > goal.timeout_s:
            if goal.mode == Mode.FOLLOW:
                return self._end(Status.SUCCEEDED, f"followed '{goal.target_id}' for "
                                 f"{goal.timeout_s:.1f} s", self._distance(obs))
            return self._end(Status.TIMED_OUT, f"timeout of {goal.timeout_s:.1f} s reached, "
                             f"{self._distance(obs):.2f} m from {self._target_name()}",
                             self._distance(obs))
        lost = self._check_target(seen)
        if lost is not None:
            return lost
        if self._searches(goal) and obs.t_s - self.target_last_seen > cfg.modes.memory_s:
            return self._look_back(obs)
        if goal.mode == Mode.FOLLOW and goal.target_id not in obs.people:
            # memory dropped them (it keeps people memory_s after their last sighting)
            return self._end(Status.TARGET_LOST, f"lost person '{goal.target_id}': not seen for "
                             f"{obs.t_s - self.target_last_seen:.1f} s")
        final, heading = self._final_goal(obs)
        if final is None:  # JOIN with no approach pose, waiting
            why = self.approach.reason if self.approach is not None else "target not in view"
            return self._stop(phase=f"waiting for an approach pose: {why}")
        self.final = final
        dist = self._distance(obs)
        # progress watchdog (not in FOLLOW, where the target may stand still next to us)
        stuck_s = self.progress.update(final[:2], dist, obs.t_s)
        self.headway.update(final[:2], dist, obs.t_s)
        if goal.mode != Mode.FOLLOW and stuck_s > cfg.modes.stuck_timeout_s:
            return self._end(Status.UNREACHABLE, f"no progress towards {self._target_name()} for "
                             f"{cfg.modes.stuck_timeout_s:.0f} s ({dist:.2f} m left)"
                             f"{self._in_the_way(obs, final)}", dist)
        pos_err = math.hypot(final[0] - obs.robot[0], final[1] - obs.robot[1])
        tol = (cfg.modes.join_tolerance_m if self._needs_approach(goal)
               else cfg.modes.goal_tolerance_m)
        if goal.mode == Mode.FOLLOW:
            tol = 0.25
        if pos_err < tol or (self.rotating and pos_err < 2 * tol):
            self.rotating = True
            want = final[2]
            if self._needs_approach(goal) and self.approach is not None:
                # within tolerance but not on the approach pose: face the target from here
                cx, cy = self.approach.centre
                want = math.atan2(cy - obs.robot[1], cx - obs.robot[0])
            yaw_err = wrap_angle(want - obs.robot[2])
            if abs(yaw_err) < cfg.modes.yaw_tolerance_rad:
                if goal.mode == Mode.FOLLOW:
                    return self._command(0.0, 0.0, dist, phase="following (in place)")
                return self._end(Status.SUCCEEDED, f"reached {self._target_name()} "
                                 f"({pos_err:.2f} m, {abs(yaw_err):.2f} rad)", dist)
            w = float(np.clip(cfg.modes.rotate_gain * yaw_err, -self.bounds.omega_max,
                              self.bounds.omega_max))
            return self._command(0.0, w, dist, phase="turning")
        self.rotating = False
        try:
            target = self._waypoint(obs, final)
        except PlanningError as err:
            if goal.mode in (Mode.FOLLOW, Mode.GUIDE) or self._needs_approach(goal):
                return self._stop(dist, phase=f"no path yet: {err}")
            status = Status.INVALID_GOAL if err.kind == "invalid" else Status.UNREACHABLE
            return self._end(status, str(err), dist)
        is_final = math.hypot(target[0] - final[0], target[1] - final[1]) < 1e-6
        v, w = self.controller.control(self._control_input(
            obs, target, final, is_final and heading and self._ahead(obs, final)))
        if not (math.isfinite(v) and math.isfinite(w)):
            return self._end(Status.FAILED, f"the {self.controller.name} returned a non-finite "
                             f"command ({v}, {w}); stopped", dist)
        v, w = self.bounds.clamp(v, w)  # the safety check predicts with a feasible speed
        v = self._guide_limit(obs, v)
        v, w = self._safety(obs, v, w)
        return self._command(v, w, dist, phase="moving")

    # -- helpers ---------------------------------------------------------------------------
    def _stop(self, distance: float = math.nan, phase: str = "idle") -> Command:
        self.u_prev = np.zeros(2)
        self._follow(0.0)
        return Command(0.0, 0.0, distance, None, phase)

    def _end(self, status: Status, message: str, distance: float = math.nan) -> Command:
        self.goal = None
        self.controller.reset()
        cmd = self._stop(distance, phase="done")
        cmd.outcome = Outcome(status, message)
        return cmd

    def _command(self, v: float, w: float, distance: float, phase: str) -> Command:
        """Clamp to the base limits and to one step of acceleration (a stop is always allowed)."""
        dt = 1.0 / self.cfg.node.rate_hz
        v, w = self.bounds.clamp(float(v), float(w))
        dv, dw = self.bounds.accel_lin * dt, self.bounds.accel_ang * dt
        v = float(np.clip(v, self.u_prev[0] - dv, self.u_prev[0] + dv)) if v != 0.0 else 0.0
        w = float(np.clip(w, self.u_prev[1] - dw, self.u_prev[1] + dw))
        self.u_prev = np.array([v, w])
        self._follow(v)
        return Command(v, w, distance, None, phase)

    def _follow(self, v: float) -> None:
        """The base's speed one period on: it ramps to a command at its acceleration, a stop
        included (which `_command` sends at once)."""
        dv = self.bounds.accel_lin / self.cfg.node.rate_hz
        self.v_base = float(np.clip(v, self.v_base - dv, self.v_base + dv))

    def _check_target(self, obs: Observation) -> Command | None:
        goal = self.goal
        if goal.target == Target.PERSON or goal.mode == Mode.GUIDE:
            seen = goal.target_id in obs.people
        elif goal.target == Target.GROUP:
            seen = any(m in obs.people for m in obs.groups.get(goal.target_id, ()))
        else:
            return None
        if seen:
            self.target_last_seen = obs.t_s
            self.target_state = obs.people.get(goal.target_id)
            return None
        limit = self.cfg.modes.memory_s * (3.0 if self._searches(goal) else 1.0)
        if obs.t_s - self.target_last_seen > limit:
            kind = "group" if goal.target == Target.GROUP else "person"
            name = f"{kind} '{goal.target_id}'"
            return self._end(Status.TARGET_LOST, f"lost {name}: not seen for "
                             f"{obs.t_s - self.target_last_seen:.1f} s")
        return None

    @staticmethod
    def _searches(goal: Goal) -> bool:
        """GUIDE and JOIN look for a target out of the camera's view (the guided person walks
        behind; the robot turned its back on whom it joins to go round someone) before losing it."""
        return goal.mode in (Mode.GUIDE, Mode.JOIN)

    def _look_back(self, obs: Observation) -> Command:
        """The target unseen for ``memory_s``: stop and turn towards where it was last seen (a
        person, or the approach circle's centre for a group), to find it again."""
        p, (x, y, th) = self.target_state, obs.robot
        where = (p.x, p.y) if p is not None else (self.approach.centre if self.approach else None)
        err = 0.0 if where is None else wrap_angle(math.atan2(where[1] - y, where[0] - x) - th)
        w = float(np.clip(self.cfg.modes.rotate_gain * err, -self.bounds.omega_max,
                          self.bounds.omega_max))
        whom = (f"the guided person '{self.goal.target_id}'" if self.goal.mode == Mode.GUIDE
                else self._target_name())
        return self._command(0.0, w, self._distance(obs), phase=f"looking for {whom}")

    def _remember(self, obs: Observation) -> Observation:
        """``obs`` with the people and groups seen in the last ``memory_s`` (``still_memory_s``
        for those standing still; see the module doc)."""
        t, keep = obs.t_s, self.cfg.modes.memory_s
        for pid, p in obs.people.items():
            self.memory[pid] = (t, p)
        for gid, members in obs.groups.items():
            for other in self.group_memory.values():  # seen in this group now: not in another
                for m in members:
                    other.pop(m, None)
            self.group_memory.setdefault(gid, {}).update(dict.fromkeys(members, t))
        still = self.cfg.modes.still_memory_s, self.cfg.modes.still_speed_mps
        self.memory = {k: (seen, p) for k, (seen, p) in self.memory.items()
                       if t - seen <= (still[0] if math.hypot(p.vx, p.vy) < still[1] else keep)}
        self.group_memory = {
            gid: kept
            for gid, seen in self.group_memory.items()
            if (kept := {m: s for m, s in seen.items() if t - s <= keep and m in self.memory})
        }
        people = {}
        for pid, (seen, p) in self.memory.items():
            age = min(t - seen, 1.0)
            people[pid] = p if age <= 0 else replace(p, x=p.x + age * p.vx, y=p.y + age * p.vy)
        groups = {gid: tuple(sorted(m)) for gid, m in self.group_memory.items()}
        return replace(obs, people=people, groups=groups)

    def _group(self, obs: Observation, group_id: str) -> tuple[GroupState, list[PersonState]]:
        members = [obs.people[m] for m in obs.groups.get(group_id, ()) if m in obs.people]
        return GroupState.from_members(group_id, members), members

    def _all_groups(self, obs: Observation) -> list[GroupState]:
        out = []
        for gid, ids in obs.groups.items():
            members = [obs.people[m] for m in ids if m in obs.people]
            if len(members) >= 2:
                out.append(GroupState.from_members(gid, members))
        return out

    def _update_approach(self, obs: Observation, force: bool = False) -> None:
        if not force and obs.t_s - self.t_approach < self.cfg.planner.replan_period_s:
            return
        goal = self.goal
        robot_xy = obs.robot[:2] if obs.robot else (0.0, 0.0)
        if goal.target == Target.GROUP:
            if not any(m in obs.people for m in obs.groups.get(goal.target_id, ())):
                return
            target, members = self._group(obs, goal.target_id)
        else:
            if goal.target_id not in obs.people:
                return
            target = obs.people[goal.target_id]
            members = [target]
        others = [p for pid, p in obs.people.items() if p not in members]
        groups = self._all_groups(obs)

        def free(x: float, y: float) -> bool:
            return obs.obstacles is None or obs.obstacles.value(x, y, outside=1.0) <= 0.0

        self.approach = approach_pose(target, members, groups, robot_xy, self.cfg.approach,
                                      self.cfg.social, others, free)
        self.t_approach = obs.t_s

    def _final_goal(self, obs: Observation) -> tuple[tuple[float, float, float] | None, bool]:
        """The pose to end at now (it moves with people), and whether its yaw matters."""
        goal = self.goal
        if self._needs_approach(goal):
            self._update_approach(obs)
            return (self.approach.pose if self.approach else None), True
        if goal.mode == Mode.FOLLOW:
            p = obs.people.get(goal.target_id)
            if p is None:  # step ends the goal TARGET_LOST before asking
                return None, True
            rx, ry = obs.robot[:2]
            d = math.hypot(rx - p.x, ry - p.y)
            k = self.cfg.modes.follow_distance_m / max(d, 1e-6)
            gx, gy = p.x + k * (rx - p.x), p.y + k * (ry - p.y)
            return (gx, gy, math.atan2(p.y - gy, p.x - gx)), True
        return goal.pose, True

    def _distance(self, obs: Observation) -> float:
        """Distance to the target (the pose, the approach pose, the followed person)."""
        if obs.robot is None:
            return math.nan
        goal = self.goal
        if goal.mode == Mode.FOLLOW and goal.target_id in obs.people:
            p = obs.people[goal.target_id]
            return math.hypot(p.x - obs.robot[0], p.y - obs.robot[1])
        ref = self.final or (goal.pose if goal.target == Target.POSE else None)
        if ref is None:
            return math.nan
        return math.hypot(ref[0] - obs.robot[0], ref[1] - obs.robot[1])

    def _plan(self, obs: Observation, goal_xy: tuple[float, float]) -> None:
        """The global path; around the safety check's disks of the people who stand still
        (`_keep_out`) where a way around exists, else through them (the robot then waits there,
        or passes once they move or make room).

        The disks are tried grown by the MPC's margin, then not grown: the planner keeps the
        margin from kept-out cells itself, so the grown disks keep it twice, and close ways
        the safety check leaves open (campaign episode 20299: someone 0.7 m from a door jamb,
        the way round their other side 0.1 m wide for the robot's centre)."""
        social_layer = self._social_layer(obs)
        start, path = obs.robot[:2], None
        for margin_m in (self.cfg.mpc.inflation_m, 0.0):
            keep_out = self._keep_out(obs, goal_xy, margin_m)
            if keep_out is None:
                continue
            try:
                path = self.planner.plan(obs.static_mask, start, goal_xy, social_layer, keep_out)
                break
            except PlanningError as err:
                if err.kind != "unreachable":
                    raise
        if path is None:
            path = self.planner.plan(obs.static_mask, start, goal_xy, social_layer)
        self.path = path
        self.wp_index = 0
        self.t_plan = obs.t_s
        self.plan_goal = tuple(goal_xy)

    def _waypoint(self, obs: Observation, final: tuple[float, float, float]) -> tuple[float, float]:
        """The farthest waypoint of the global path in line of sight of the robot (replanned when
        the goal moved, periodically, or when the current one is hidden)."""
        robot_xy = obs.robot[:2]
        moved = (self.plan_goal is None
                 or math.hypot(final[0] - self.plan_goal[0], final[1] - self.plan_goal[1]) > 0.25)
        if (self.path is None or moved
                or obs.t_s - self.t_plan > self.cfg.planner.replan_period_s):
            self._plan(obs, final[:2])
        wps = self.path.waypoints
        self.wp_index = self.planner.next_waypoint(obs.static_mask, wps, self.wp_index,
                                                   robot_xy, self.path.sight)
        return float(wps[self.wp_index][0]), float(wps[self.wp_index][1])

    def _control_input(self, obs: Observation, waypoint: tuple[float, float],
                       final: tuple[float, float, float], use_heading: bool) -> ControlInput:
        """The local controller's question; released: see `_release_targets`."""
        released = self._release_targets(obs)
        if obs.t_s - self.headway.t_s > self.cfg.modes.patience_s:
            released |= set(obs.people)  # waited long enough: pass by, outside intimate space
        groups = frozenset({self.goal.target_id} if self.goal.target == Target.GROUP and released
                           else ())
        return ControlInput(obs.t_s, tuple(obs.robot), tuple(self.u_prev), waypoint, final,
                            use_heading, tuple(obs.people.values()),
                            tuple(self._all_groups(obs)), frozenset(released), groups,
                            obs.static_mask, obs.obstacles)

    @staticmethod
    def _ahead(obs: Observation, final: tuple[float, float, float]) -> bool:
        """False when the final pose is within ``BESIDE_GOAL_M`` and more than 90 degrees off
        the robot's heading: it is reached without its heading, then turned to. With it, the
        MPC's heading term held a robot already facing the final yaw 0.33 m beside the goal,
        backing and turning by centimetres until the watchdog gave up (campaign episode
        20385). Farther away the heading stays: without it, a robot held back by someone
        standing at the goal crept round them for ever."""
        x, y, th = obs.robot
        return (math.hypot(final[0] - x, final[1] - y) > BESIDE_GOAL_M
                or abs(wrap_angle(math.atan2(final[1] - y, final[0] - x) - th)) < math.pi / 2)

    def _release_targets(self, obs: Observation) -> set[str]:
        """Ids whose spaces weaken near the end: the JOIN target (person or group members), and
        in every mode the people whose personal space at the final pose exceeds ``release_level``
        (a goal 1.2 m in front of someone must stay reachable)."""
        goal, final = self.goal, self.final
        if final is None or goal.mode == Mode.FOLLOW or math.hypot(
                final[0] - obs.robot[0], final[1] - obs.robot[1]) > self.cfg.modes.join_release_m:
            return set()
        return self._at_the_end(obs, final)

    def _at_the_end(self, obs: Observation, final: tuple[float, ...]) -> set[str]:
        """The JOIN target (person or group members) and the people whose personal space at
        ``final`` exceeds ``release_level``."""
        none = social.pack_groups([], 1)
        out = {pid for pid, p in obs.people.items()
               if social.social_cost(np, np.array([final[0]]), np.array([final[1]]),
                                     social.pack_people([p], 1, self.cfg.social.sitting_scale),
                                     none, self.cfg.social)[0] > self.cfg.modes.release_level}
        return out | self._join_target(obs)

    def _in_the_way(self, obs: Observation, final: tuple[float, ...]) -> str:
        """What the watchdog's message adds: whose space the safety check keeps the robot out of
        (intimate space, a group's o-space), at the goal or on the next ``BLOCKED_AHEAD_M`` of
        the path; '' if no one's (the static map, or the MPC's costs, hold it back)."""
        leave_out = self._join_target(obs)
        people = {pid: p for pid, p in obs.people.items() if pid not in leave_out}
        groups = [g for g in self._all_groups(obs) if not leave_out & set(g.members)]
        names = [f"'{pid}'" for pid in people] + [f"group '{g.id}'" for g in groups]
        disks = dict(zip(names, self._safety_disks(list(people.values()), groups), strict=True))

        def holding(points: np.ndarray) -> str:
            """The names of the disks that hold one of ``points`` ((K, 2)), sorted."""
            return ", ".join(sorted(name for name, (x, y, reach) in disks.items()
                                    if np.any(np.hypot(*(points - (x, y)).T) < reach)))

        at_goal = holding(np.array([final[:2]]))
        if at_goal:
            return f"; the goal is inside the space the robot keeps from {at_goal}"
        if self.path is None or not len(self.path.points):
            return ""
        points = np.asarray(self.path.points, float)[:, :2]
        start = int(np.argmin(np.hypot(*(points - obs.robot[:2]).T)))
        ahead = points[start:]
        along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(ahead, axis=0).T))])
        blocking = holding(ahead[along <= BLOCKED_AHEAD_M])
        return f"; held back by the space it keeps from {blocking}" if blocking else ""

    def _join_target(self, obs: Observation) -> set[str]:
        """The ids of the JOIN target (the person, or the group's members); none otherwise."""
        goal = self.goal
        if not self._needs_approach(goal):
            return set()
        return ({goal.target_id} if goal.target == Target.PERSON
                else set(obs.groups.get(goal.target_id, ())))

    def _standing(self, obs: Observation, leave_out: set[str]) -> tuple[list, list]:
        """The people standing still (slower than ``still_speed_mps``) and the groups, but
        none of ``leave_out`` (nor a group with one of them)."""
        still = [p for pid, p in obs.people.items() if pid not in leave_out
                 and math.hypot(p.vx, p.vy) < self.cfg.modes.still_speed_mps]
        return still, [g for g in self._all_groups(obs) if not leave_out & set(g.members)]

    def _social_layer(self, obs: Observation) -> np.ndarray | None:
        """F_soc for the global path (`GlobalPlanner.plan`): the spaces of the people standing
        still and of the groups, but of none that the goal is at (`_at_the_end`); 1 inside the
        disks the safety check keeps the robot out of (intimate space, o-space). Walkers are
        left to the MPC: their spaces move faster than the path is replanned."""
        cfg = self.cfg
        if cfg.planner.people_slowdown <= 0.0 or self.goal.mode == Mode.FOLLOW:
            return None
        still, groups = self._standing(obs, self._at_the_end(obs, self.final or self.goal.pose))
        if not still and not groups:
            return None
        grid = self.planner.planning_grid(obs.static_mask)
        layer = social.social_grid(
            social.pack_people(still, max(len(still), 1), cfg.social.sitting_scale),
            social.pack_groups(groups, max(len(groups), 1), cfg.social.group_sigma_scale),
            cfg.social, grid.origin_x, grid.origin_y, grid.resolution_m, grid.data.shape)
        inside = self._disk_cells(obs, self._safety_disks(still, groups))
        layer[inside] = np.maximum(layer[inside], 1.0)
        return layer

    def _keep_out(self, obs: Observation, goal_xy: tuple[float, float],
                  margin_m: float | None = None) -> np.ndarray | None:
        """The cells of the planning grid that the path treats as obstacles: the intimate
        space of the people standing still and the o-space of the groups, grown by
        ``margin_m`` (default the MPC's obstacle margin ``inflation_m``; the planner keeps the
        robot's centre a radius and that margin from them, where the safety check lets it),
        but not the JOIN target's and none whose grown disk holds the robot or the goal already
        (someone walked up); None: nothing to keep out of (``planner.keep_out`` off, FOLLOW,
        nobody)."""
        cfg = self.cfg
        if not cfg.planner.keep_out or self.goal.mode == Mode.FOLLOW:
            return None
        still, groups = self._standing(obs, self._join_target(obs))
        points, r = (obs.robot[:2], goal_xy), self.bounds.radius_m
        margin = cfg.mpc.inflation_m if margin_m is None else margin_m
        disks = [(cx, cy, space + margin)
                 for cx, cy, space in self._safety_disks(still, groups, 0.0)
                 if all(math.hypot(x - cx, y - cy) >= space + margin + r for x, y in points)]
        return self._disk_cells(obs, disks) if disks else None

    def _safety_disks(self, people: list, groups: list, robot_radius_m: float | None = None
                      ) -> list[tuple[float, float, float]]:
        """(x, y, reach) of the disks `_move_ok` keeps the robot's centre out of, around
        ``people`` (intimate space) and ``groups`` (o-space), grown by ``robot_radius_m`` (default
        the base radius; 0: the spaces themselves)."""
        r = self.bounds.radius_m if robot_radius_m is None else robot_radius_m
        return ([(p.x, p.y, self.cfg.modes.intimate_radius_m + r) for p in people]
                + [(g.cx, g.cy, g.radius_m + r) for g in groups])

    def _disk_cells(self, obs: Observation, disks: list) -> np.ndarray:
        """The cells of the planning grid inside any of ``disks``."""
        grid = self.planner.planning_grid(obs.static_mask)
        h, w = grid.data.shape
        xs = grid.origin_x + (np.arange(w) + 0.5) * grid.resolution_m
        ys = grid.origin_y + (np.arange(h) + 0.5) * grid.resolution_m
        inside = np.zeros((h, w), bool)
        for cx, cy, reach in disks:
            inside |= (xs[None, :] - cx) ** 2 + (ys[:, None] - cy) ** 2 < reach ** 2
        return inside

    def _guide_limit(self, obs: Observation, v: float) -> float:
        """GUIDE: slower when the person has fallen behind (farther from the goal than the robot)
        by more than ``guide_slow_distance_m``, stopped (waiting, not stuck) beyond
        ``guide_wait_distance_m``."""
        goal = self.goal
        if goal.mode != Mode.GUIDE or goal.target_id not in obs.people:
            return v
        p, (rx, ry, _) = obs.people[goal.target_id], obs.robot
        gx, gy = goal.pose[:2]
        if math.hypot(p.x - gx, p.y - gy) <= math.hypot(rx - gx, ry - gy):
            return v  # the person is ahead: nothing to wait for
        d = math.hypot(p.x - rx, p.y - ry)
        if d > self.cfg.modes.guide_wait_distance_m:
            self.progress.t_s = self.headway.t_s = obs.t_s  # waiting for them is not being stuck
            return 0.0
        if d > self.cfg.modes.guide_slow_distance_m:
            return min(v, self.cfg.modes.guide_slow_factor * self.bounds.v_max)
        return v

    def _safety(self, obs: Observation, v: float, w: float) -> tuple[float, float]:
        """The command the base may take: the MPC's (v, w) if the robot could still stop short
        of the obstacles along its arc (`_stops_clear`), else the largest of its half and
        quarter speed that can, else no forward speed and a turn in place towards the nearest
        heading clear ahead (`_turn_to_clear`). No forward speed either if the next move goes
        into someone's intimate space or into a group's o-space (the members' circle: the MPC's
        disk there is a soft cost); inside someone's intimate space (they walked up to the
        robot), a slow step back when that leaves it.

        The turn matters at a door jamb: the MPC's smooth obstacle cost held the robot on a
        heading whose arc grazed the jamb's corner, refused each period, until the watchdog
        gave up (campaign episode 20366)."""
        pressed = self._pressed(obs)
        if not pressed:
            self.press_side = 0.0
        if v == 0.0:
            return self._stop_turning(obs, w)
        if self._move_ok(obs, v):
            for scale in (1.0, 0.5, 0.25):
                if self._stops_clear(obs, scale * v, w):
                    return scale * v, w
            return self._stop_turning(obs, self._turn_to_clear(obs, v, w))
        back = 0.5 * self.bounds.v_min
        if back < 0.0 and self._inside_intimate(obs) and self._move_ok(obs, back):
            return back, w
        if pressed:  # against a jamb: the MPC's own turns held it there
            self.press_side = self.press_side or (math.copysign(1.0, w) if w else 1.0)
            w = self._turn_rate(self.press_side * TURN_CANDIDATES_RAD[-1])
        return self._stop_turning(obs, w)

    def _pressed(self, obs: Observation) -> bool:
        """Whether the robot's edge is already within ``safety_margin_m`` of an obstacle. There,
        its next move ahead is refused and the MPC's turns of a few hundredths of a rad/s left
        and right kept it pressed against a doorway's jamb until the watchdog gave up
        (campaign episode 20472). It turns in place instead (at the rate for the largest turn
        `_turn_to_clear` looks at), on the side it first chose (the MPC's side changes from one
        period to the next), until a move ahead is allowed."""
        return obs.obstacles.value(obs.robot[0], obs.robot[1], 1.0) > self._margin_level()

    def _margin_level(self) -> float:
        """The obstacle cost F_obs = r - d above which the robot's edge is within
        ``safety_margin_m`` of an obstacle."""
        return self.cfg.mpc.inflation_m - self.cfg.mpc.safety_margin_m

    def _stop_turning(self, obs: Observation, w: float) -> tuple[float, float]:
        """No forward speed, and the turn ``w``, unless the base, still rolling from its last
        command while it brakes, would curve into an obstacle with it and not without it: then
        no turn until it stands. Turning as it braked at 0.7 m/s took a robot into a doorway's
        jamb (campaign episode 20027)."""
        if (self.v_base == 0.0 or w == 0.0 or self._stops_clear(obs, 0.0, w)
                or not self._stops_clear(obs, 0.0, 0.0)):
            return 0.0, w
        return 0.0, 0.0

    def _turn_to_clear(self, obs: Observation, v: float, w: float) -> float:
        """The turn rate, in place, towards the nearest heading from which a quarter of ``v``
        straight ahead stops clear (`_stops_clear`); ``w`` if none within 0.8 rad."""
        x, y, th = obs.robot
        for turn in TURN_CANDIDATES_RAD:
            for signed in sorted((turn, -turn), key=lambda t: -t * w):  # the MPC's side first
                ahead = replace(obs, robot=(x, y, th + signed))
                if self._stops_clear(ahead, 0.25 * v, 0.0):
                    return self._turn_rate(signed)
        return w

    def _turn_rate(self, heading_error: float) -> float:
        return float(np.clip(self.cfg.modes.rotate_gain * heading_error,
                             -self.bounds.omega_max, self.bounds.omega_max))

    def _stops_clear(self, obs: Observation, v: float, w: float) -> bool:
        """Whether the base, going from its speed (`v_base`) to (v, w) at its acceleration for
        two control periods (the command's latency), then braking along the same arc, keeps its
        edge ``safety_margin_m`` from the static and seen obstacles (or, already closer, does
        not go deeper), and its centre out of the safety disks of `_move_ok` (or no deeper into
        one). The MPC's own collision term is a soft cost sampled every ``mpc.dt_s``: at full
        speed it let the base cut the end of a wall at a doorway, and `_move_ok`'s two periods
        ahead let it follow a walker at 1 m/s into them when they stopped at a doorway (campaign
        episode 20336)."""
        x, y, th = obs.robot
        disks = [(cx, cy, reach, math.hypot(cx - x, cy - y)) for cx, cy, reach in self._disks(obs)]
        react_s, accel = 2.0 / self.cfg.node.rate_hz, self.bounds.accel_lin
        v_now = self.v_base  # the base ramps from here to v within the latency
        v_react = v_now + float(np.clip(v - v_now, -accel * react_s, accel * react_s))
        brake_s = abs(v_react) / accel
        limit = max(self._margin_level(), obs.obstacles.value(x, y, 1.0)) + SWEEP_TOLERANCE
        steps = max(int(math.ceil((react_s + brake_s) / SWEEP_DT_S)), 1)
        dt = (react_s + brake_s) / steps
        for k in range(steps):
            t = (k + 0.5) * dt
            if t <= react_s:
                speed = v_now + float(np.clip(v - v_now, -accel * t, accel * t))
            else:
                speed = math.copysign(max(abs(v_react) - accel * (t - react_s), 0.0), v_react)
            x, y = x + dt * speed * math.cos(th), y + dt * speed * math.sin(th)
            th += dt * (speed / v if v != 0.0 else 1.0) * w
            if obs.obstacles.value(x, y, 1.0) > limit:
                return False
            for cx, cy, reach, now in disks:
                d = math.hypot(cx - x, cy - y)
                if d < reach and d < now:
                    return False
        return True

    def _inside_intimate(self, obs: Observation) -> bool:
        r = self.cfg.modes.intimate_radius_m + self.bounds.radius_m
        x, y, _ = obs.robot
        return any(math.hypot(p.x - x, p.y - y) < r for p in obs.people.values())

    def _move_ok(self, obs: Observation, v: float) -> bool:
        x, y, th = obs.robot
        dt = 2.0 / self.cfg.node.rate_hz
        nx, ny = x + dt * v * math.cos(th), y + dt * v * math.sin(th)
        inflation = self.cfg.mpc.inflation_m
        now_c, next_c = obs.obstacles.value(x, y, 1.0), obs.obstacles.value(nx, ny, 1.0)
        if next_c > inflation and next_c > now_c:
            return False
        for cx, cy, reach in self._disks(obs):
            d_next = math.hypot(cx - nx, cy - ny)
            if d_next < reach and d_next < math.hypot(cx - x, cy - y):
                return False
        return True

    def _disks(self, obs: Observation) -> list[tuple[float, float, float]]:
        """(x, y, reach) the robot's centre stays out of: everyone's intimate space and every
        group's o-space, each grown by the base radius."""
        return self._safety_disks(list(obs.people.values()), self._all_groups(obs))
