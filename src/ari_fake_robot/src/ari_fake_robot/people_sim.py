"""Simulated people of a world: standing, sitting, walking, gathering in groups (ROS-free).

`PeopleSimulation(world, params, rng)` holds every person of a `spring_common.world.World` in
numpy arrays and advances them with `step(t_s, dt_s, robot_xy, robot_radius_m)`:

- static people stand or sit at their pose;
- walkers follow their waypoints (`waypoints` motion), their goal (`social_force` motion) or the
  goal of a `walk_to` event, by the social force model (Helbing & Molnar 1995):
      dv/dt = (v0 e - v) / tau + sum_j f_ij + f_obstacle + f_robot,
      f_ij = A exp((r_i + r_j - d_ij) / B) w(phi) n_ij,  w = lambda + (1 - lambda)(1 + cos phi)/2,
  with the obstacle term from the distance field of the world's walls and furniture; a walker
  whose straight way is blocked by them (at the start of a leg, or after being pushed off it)
  heads for the corners of a detour round them (`walkways`);
- group members walk to their slot on a circle around the group centre (an F-formation: one
  o-space, everyone facing the centre) and turn to face it;
- timeline events (arrive, leave, say, walk_to, join_group, look_at_robot, wave, point) apply at
  their time; `push(event)` applies one at the next step (people driven while the simulation
  runs). A wave or a point is a gesture held for its ``duration_s`` (right arm; the head camera
  draws it), nothing else changes: a pointing person keeps facing where they faced.

The same arrays serve a reinforcement-learning simulator, where a step's cost matters: the
forces and the integration (O(N^2) pairs, N ~ 10-50) are a numba kernel (`_social_force` and
its helpers), the turning another (`_turn`), compiled once per machine (``cache=True``); they
loop over the people instead of paying numpy's per-call overhead dozens of times a step.
`PeopleSimulation._integrate_reference` and `_update_yaw_reference` are the straightforward
numpy versions they are tested against (the former also the fallback for non-finite input and
for more than 128 people): the kernels do their arithmetic operation for operation, sums in
numpy's order, so that they agree bit for bit where numpy's exp is the C library's (the tests
allow float rounding).

Example:
    sim = PeopleSimulation(world, PeopleSimParams(), np.random.default_rng(0))
    for k in range(100):
        sim.step(0.1 * (k + 1), 0.1, robot_xy=(0.0, 0.0), robot_radius_m=0.3)
    xy, radii = sim.positions_and_radii()
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numba import njit
from scipy.ndimage import distance_transform_edt
from spring_common.people import Posture, wrap_angle
from spring_common.world import World

from ari_fake_robot.people_params import PeopleSimParams
from ari_fake_robot.walkways import Walkways

STATIC, WALK, GATHER = 0, 1, 2
STALLED_MPS = 0.05  # a walker slower than this may have been pushed off their way (m/s)
EVENT_TYPES = ("arrive", "leave", "say", "walk_to", "join_group", "look_at_robot", "wave", "point")
GESTURES = ("none", "wave", "point")  # PersonState.gesture; index = the gesture array's value
_POSTURES = {int(p): p for p in Posture}  # Posture(code), without the enum call's cost
_STANDING = int(Posture.STANDING)  # a plain int: what the kernel compares against


@dataclass(frozen=True)
class PersonState:
    """Ground truth of one present person (map frame, SI units)."""

    id: str
    x: float
    y: float
    yaw: float
    vx: float
    vy: float
    posture: Posture
    group_id: str | None
    speaking: bool
    gesture: str = "none"                               # one of GESTURES, from wave/point events
    gesture_target: tuple[float, float] | None = None   # what a point points at (map, m)


@dataclass(frozen=True)
class Utterance:
    """A scripted `say` event that has happened."""

    person_id: str
    text: str
    t_s: float


def _norm(x: np.ndarray, keepdims: bool = False) -> np.ndarray:
    """``np.linalg.norm(x, axis=-1)`` of a float array, its very arithmetic (sqrt of the
    summed squares), without its argument handling (a few microseconds a call)."""
    return np.sqrt(np.add.reduce(x * x, axis=-1, keepdims=keepdims))


class ObstacleField:
    """Distance (m) to the nearest wall/furniture cell and its outward direction, on a grid."""

    def __init__(self, data: np.ndarray, origin_x: float, origin_y: float, res_m: float) -> None:
        occupied = np.asarray(data) > 50
        self.origin = np.array([origin_x, origin_y])
        self.res = res_m
        if occupied.any():
            dist = distance_transform_edt(~occupied) * res_m
        else:
            dist = np.full(occupied.shape, np.inf)
        self.dist = dist
        finite = np.where(np.isfinite(dist), dist, 0.0)
        gy, gx = np.gradient(finite, res_m)
        self.grad = np.stack([gx, gy], axis=-1)
        n = _norm(self.grad, keepdims=True)  # the unit directions per cell, as `query` gives them
        self.unit = np.divide(self.grad, n, out=np.zeros_like(self.grad), where=n > 1e-9)

    @classmethod
    def from_world(cls, world: Any, res_m: float) -> ObstacleField:
        grid = world.occupancy(res_m)
        return cls(grid.data, grid.origin_x, grid.origin_y, grid.resolution_m)

    def cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(rows, cols) of the cells holding points ``xy`` (N, 2), clipped to the grid."""
        h, w = self.dist.shape
        ij = np.floor((np.atleast_2d(xy) - self.origin) / self.res).astype(int)
        return np.clip(ij[:, 1], 0, h - 1), np.clip(ij[:, 0], 0, w - 1)

    def query(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(distances (N,), unit directions away from the obstacle (N, 2)) at points (N, 2)."""
        row, col = self.cells(xy)
        return self.dist[row, col], self.unit[row, col]


class PeopleSimulation:
    """All people of a world; see the module docstring.

    Args:
        world: a spring_common.world.World (people, groups, events, occupancy()).
        params: PeopleSimParams.
        rng: numpy Generator (kept for stochastic extensions; the model itself is deterministic).
    """

    def __init__(self, world: Any, params: PeopleSimParams | None = None,
                 rng: np.random.Generator | None = None) -> None:
        self.params = params or PeopleSimParams()
        self.rng = rng if rng is not None else np.random.default_rng()
        self.world = world
        self._specs = list(world.people)
        self.ids: list[str] = [s.id for s in self._specs]
        self._index = {pid: i for i, pid in enumerate(self.ids)}
        self._events = sorted(getattr(world, "events", []), key=lambda e: e.t)
        self._pushed: deque[Any] = deque()  # events pushed while running, applied at the next step
        for e in self._events:
            if e.type not in EVENT_TYPES:
                raise ValueError(f"event at t={e.t}: type {e.type!r} is not one of {EVENT_TYPES}")
            self._person_index(e.person, f"event at t={e.t}")
        for g in getattr(world, "groups", []):
            for m in g.members:
                self._person_index(m, f"groups[{g.id}]")
        self.field = ObstacleField.from_world(world, self.params.grid_resolution_m)
        self.walkways = Walkways(self.field, self.params.person_radius_m,
                                 self.params.walkway_margin_m)
        self._coef = _force_coefficients(self.params)
        self.reset()
        _load_kernels()

    def reset(self) -> None:
        """Back to the world's start (t = 0, no event applied); cheap: for RL episodes."""
        n = len(self._specs)
        self.pos = np.zeros((n, 2))
        self.vel = np.zeros((n, 2))
        self.yaw = np.zeros(n)
        self.yaw_target = np.zeros(n)
        self.present = np.zeros(n, dtype=bool)
        self.mode = np.zeros(n, dtype=int)
        self.goal = np.zeros((n, 2))
        self.speed = np.full(n, self.params.default_speed_mps)
        self.avoid = np.ones(n, dtype=bool)
        self.radius = np.full(n, self.params.person_radius_m)
        self.posture = np.full(n, int(Posture.STANDING))
        self.group = np.full(n, -1)
        self.speaking_until = np.full(n, -math.inf)
        self.look_until = np.full(n, -math.inf)
        self.gesture = np.zeros(n, dtype=int)             # index into GESTURES
        self.gesture_until = np.full(n, -math.inf)
        self.gesture_target = np.zeros((n, 2))
        self._routes: list[list[np.ndarray]] = [[] for _ in range(n)]
        self._route_idx = np.zeros(n, dtype=int)
        self._route_len = np.zeros(n, dtype=int)           # len(self._routes[i])
        self._detours: list[list[np.ndarray]] = [[] for _ in range(n)]  # corners to the point
        self._on_corner = np.zeros(n, dtype=bool)  # heading for a corner of a detour
        self._checked_s = np.full(n, -math.inf)  # when a stalled walker's way was last checked
        self._route_loop = np.zeros(n, dtype=bool)
        self.t_s = 0.0
        self._speech: list[Utterance] = []
        self._pushed.clear()
        self._robot_xy: np.ndarray | None = None
        for i, s in enumerate(self._specs):
            self._reset_person(i)
            self.present[i] = bool(getattr(s, "present", True))
        # groups: centre and member indices per group; a slot per member
        groups = list(getattr(self.world, "groups", []))
        self.group_ids: list[str] = [g.id for g in groups]
        self._group_members: list[list[int]] = [[] for _ in self.group_ids]
        self._group_centre = np.zeros((len(self.group_ids), 2))
        self._group_has_centre = np.zeros(len(self.group_ids), dtype=bool)
        self._slot = np.zeros((n, 2))
        for gi, g in enumerate(groups):
            for m in g.members:
                self._join(self._index[m], gi, assign=False)
            self._assign_slots(gi)  # centre = mean of the initial members
        self._next_event = 0

    # set-up helpers -------------------------------------------------------------------------
    def _person_index(self, pid: str, where: str) -> int:
        if pid not in self._index:
            raise ValueError(f"{where}: unknown person {pid!r}; known: {self.ids}")
        return self._index[pid]

    def _reset_person(self, i: int) -> None:
        """Back to the spec's pose, posture and motion (start, or an `arrive` event)."""
        s = self._specs[i]
        x, y, th = (float(v) for v in s.pose)
        self.pos[i] = (x, y)
        self.vel[i] = 0.0
        self.yaw[i] = self.yaw_target[i] = th
        posture = str(getattr(s, "posture", "standing")).upper()
        self.posture[i] = int(Posture[posture])
        m = getattr(s, "motion", None)
        mtype = getattr(m, "type", "static") if m is not None else "static"
        speed = getattr(m, "speed_mps", None) or self.params.default_speed_mps
        if mtype == "waypoints":
            pts = [np.asarray(p[:2], dtype=float) for p in m.waypoints]
            self._set_route(i, pts, speed, bool(getattr(m, "loop", False)),
                            self.params.waypoints_avoid)
        elif mtype == "social_force":
            self._set_route(i, [np.asarray(m.goal[:2], dtype=float)], speed, False, True)
        else:
            self.mode[i] = STATIC

    def _set_route(self, i: int, pts: list[np.ndarray], speed: float, loop: bool,
                   avoid: bool) -> None:
        if not pts:
            self.mode[i] = STATIC
            return
        self._routes[i] = pts
        self._route_len[i] = len(pts)
        self._route_idx[i] = 0
        self._route_loop[i] = loop
        self._steer(i)
        self.speed[i] = speed
        self.avoid[i] = avoid
        self.mode[i] = WALK
        self.posture[i] = int(Posture.STANDING)

    # groups ---------------------------------------------------------------------------------
    def _leave_group(self, i: int) -> None:
        gi = self.group[i]
        if gi >= 0:
            self._group_members[gi].remove(i)
            self.group[i] = -1
            self._assign_slots(gi)

    def _join(self, i: int, gi: int, assign: bool = True) -> None:
        self._leave_group(i)
        self.group[i] = gi
        self._group_members[gi].append(i)
        if assign:
            self._assign_slots(gi)

    def _present_members(self, gi: int) -> list[int]:
        return [m for m in self._group_members[gi] if self.present[m]]

    def _assign_slots(self, gi: int) -> None:
        """Places present members evenly on a circle around the centre, keeping their order."""
        members = self._present_members(gi)
        if not members:
            self._group_has_centre[gi] = False
            return
        if not self._group_has_centre[gi]:
            if len(members) == 1:
                i = members[0]
                fwd = np.array([math.cos(self.yaw[i]), math.sin(self.yaw[i])])
                self._group_centre[gi] = self.pos[i] + self.params.group_min_radius_m * fwd
            else:
                self._group_centre[gi] = self.pos[members].mean(axis=0)
            self._group_has_centre[gi] = True
        c = self._group_centre[gi]
        n = len(members)
        p = self.params
        radius = max(p.group_min_radius_m, p.group_spacing_m * n / (2 * math.pi))
        rel = self.pos[members] - c
        ang = np.arctan2(rel[:, 1], rel[:, 0])
        order = np.argsort(ang)
        step = 2 * math.pi / n
        # rotation of the even spacing that moves the members least (circular mean of offsets)
        offs = ang[order] - step * np.arange(n)
        theta0 = math.atan2(np.sin(offs).sum(), np.cos(offs).sum())
        for k, j in enumerate(order):
            i = members[j]
            a = theta0 + step * k
            self._slot[i] = c + radius * np.array([math.cos(a), math.sin(a)])
            if self.posture[i] == Posture.STANDING:
                self.mode[i] = GATHER
                self.goal[i] = self._slot[i]
                self._detours[i], self._on_corner[i] = [], False
                self.speed[i] = self.params.group_speed_mps
                self.avoid[i] = True

    # events ---------------------------------------------------------------------------------
    def _apply_event(self, e: Any) -> None:
        i = self._index[e.person]
        p = self.params
        if e.type == "arrive":
            self._reset_person(i)
            self.present[i] = True
            if self.group[i] >= 0:
                self._assign_slots(self.group[i])
        elif e.type == "leave":
            self.present[i] = False
            self.speaking_until[i] = -math.inf
            self._leave_group(i)
        elif not self.present[i]:
            return  # absent people neither speak nor walk
        elif e.type == "say":
            text = str(e.text)
            self._speech.append(Utterance(e.person, text, float(e.t)))
            duration = max(p.speech_min_s, p.speech_s_per_char * len(text))
            self.speaking_until[i] = float(e.t) + duration
        elif e.type == "walk_to":
            self._leave_group(i)
            speed = getattr(e, "speed_mps", None) or p.default_speed_mps
            self._set_route(i, [np.asarray(e.goal[:2], dtype=float)], speed, False, True)
        elif e.type == "join_group":
            gid = e.group
            if gid not in self.group_ids:  # a group that only exists on the timeline
                self.group_ids.append(gid)
                self._group_members.append([])
                self._group_centre = np.vstack([self._group_centre, np.zeros((1, 2))])
                self._group_has_centre = np.append(self._group_has_centre, False)
            self.posture[i] = int(Posture.STANDING)
            self._join(i, self.group_ids.index(gid))
        elif e.type == "look_at_robot":
            self.look_until[i] = float(e.t) + float(getattr(e, "duration_s", None) or 3.0)
        elif e.type in ("wave", "point"):
            self.gesture[i] = GESTURES.index(e.type)
            self.gesture_until[i] = float(e.t) + float(getattr(e, "duration_s", None) or 2.0)
            if e.type == "point":
                self.gesture_target[i] = np.asarray(e.goal[:2], dtype=float)

    def push(self, event: Any) -> None:
        """An event to apply at the next step, at that step's time (its own ``t`` is ignored):
        people driven while the simulation runs. Thread-safe (a deque's append)."""
        if event.type not in EVENT_TYPES:
            raise ValueError(f"event type {event.type!r} is not one of {EVENT_TYPES}")
        self._person_index(event.person, "pushed event")
        self._pushed.append(event)

    # the step -------------------------------------------------------------------------------
    def step(self, t_s: float, dt_s: float, robot_xy: Sequence[float] | None = None,
             robot_radius_m: float = 0.0) -> None:
        """Applies the events due by `t_s`, then advances everyone by `dt_s` seconds."""
        if not (math.isfinite(t_s) and math.isfinite(dt_s) and dt_s >= 0.0):
            raise ValueError(f"step: t_s={t_s!r}, dt_s={dt_s!r} must be finite, dt_s >= 0")
        self.t_s = float(t_s)
        while self._next_event < len(self._events) and self._events[self._next_event].t <= t_s:
            self._apply_event(self._events[self._next_event])
            self._next_event += 1
        while self._pushed:
            self._apply_event(replace(self._pushed.popleft(), t=self.t_s))
        robot = None
        if robot_xy is not None:
            robot = np.asarray(robot_xy[:2], dtype=float)
            if not np.all(np.isfinite(robot)):
                robot = None  # no valid robot position: no robot force this step
        self._robot_xy = robot
        if dt_s > 0.0:
            self._integrate(dt_s, robot, float(robot_radius_m))
        self._update_yaw(dt_s, robot)

    def _integrate(self, dt: float, robot: np.ndarray | None, robot_r: float) -> None:
        """Forces, velocities and positions of the present people by `dt` (the kernel), then
        their routes; `_integrate_reference` where an input is not finite."""
        f = self.field
        has_robot = robot is not None
        rx, ry = (float(robot[0]), float(robot[1])) if has_robot else (0.0, 0.0)
        ok, near = _social_force(
            self.pos, self.vel, self.present, self.mode, self.posture, self.goal, self.speed,
            self.avoid, self.radius, self.group, self._route_idx, self._route_len,
            self._route_loop, self._on_corner, dt, self._coef, has_robot, rx, ry, robot_r,
            f.dist, f.unit, float(f.origin[0]), float(f.origin[1]), f.res)
        if not ok:
            self._integrate_reference(dt, robot, robot_r)
        else:
            self._advance_routes(near)

    def _integrate_reference(self, dt: float, robot: np.ndarray | None, robot_r: float) -> None:
        """`_integrate` in plain vectorised numpy: what the kernel is tested against."""
        p = self.params
        idx = np.flatnonzero(self.present)
        if idx.size == 0:
            return
        pos, vel, rad = self.pos[idx], self.vel[idx], self.radius[idx]
        moving = (self.mode[idx] != STATIC) & (self.posture[idx] == Posture.STANDING)
        if not moving.any():
            self.vel[idx] = 0.0
            return
        to_goal = self.goal[idx] - pos
        dist = _norm(to_goal)
        e = np.divide(to_goal, dist[:, None], out=np.zeros_like(to_goal),
                      where=dist[:, None] > 1e-9)
        last_leg = np.array([self.mode[i] == GATHER or self._is_last_leg(i) for i in idx])
        v0 = self.speed[idx] * np.where(last_leg, np.clip(dist / p.slowdown_radius_m, 0, 1), 1.0)
        force = (e * v0[:, None] - vel) / p.relaxation_time_s
        # person-person repulsion, anisotropic
        diff = pos[:, None, :] - pos[None, :, :]
        d = _norm(diff)
        np.fill_diagonal(d, np.inf)
        n_ij = diff / np.where(np.isfinite(d), np.maximum(d, 1e-6), np.inf)[:, :, None]
        cos_phi = -np.einsum("ijk,ik->ij", n_ij, e)
        w = p.anisotropy + (1 - p.anisotropy) * (1 + cos_phi) / 2
        mag = p.person_repulsion_mps2 * np.exp((rad[:, None] + rad[None, :] - d)
                                               / p.person_repulsion_range_m) * w
        grp = self.group[idx]
        same = (grp[:, None] == grp[None, :]) & (grp[:, None] >= 0)
        mag = np.where(same, mag * p.group_repulsion_scale, mag)
        mag = np.where(d < p.interaction_range_m, mag, 0.0)
        force += (mag[:, :, None] * n_ij).sum(axis=1)
        # whatever is met head-on is passed on the right (breaks symmetric deadlocks)
        right = np.stack([e[:, 1], -e[:, 0]], axis=1)
        head_on = (mag * np.maximum(cos_phi, 0.0)).sum(axis=1)
        # walls and furniture
        d_o, n_o = self.field.query(pos)
        f_o = p.obstacle_repulsion_mps2 * np.exp((rad - d_o) / p.obstacle_repulsion_range_m)
        f_o = np.where(d_o < p.interaction_range_m, f_o, 0.0)
        force += f_o[:, None] * n_o
        head_on = head_on + f_o * np.maximum(-(n_o * e).sum(axis=1), 0.0)
        # the robot
        if robot is not None:
            rel = pos - robot
            d_r = _norm(rel)
            n_r = rel / np.maximum(d_r, 1e-6)[:, None]
            f_r = p.robot_repulsion_mps2 * np.exp((rad + robot_r - d_r) / p.robot_repulsion_range_m)
            f_r = np.where(d_r < p.interaction_range_m, f_r, 0.0)
            force += f_r[:, None] * n_r
            head_on = head_on + f_r * np.maximum(-(n_r * e).sum(axis=1), 0.0)
        force += p.pass_right_bias * head_on[:, None] * right
        # scripted walkers that do not avoid: straight at their speed
        straight = ~self.avoid[idx]
        new_vel = np.where(straight[:, None], e * v0[:, None], vel + force * dt)
        vmax = p.max_speed_factor * self.speed[idx]
        speed = _norm(new_vel)
        new_vel *= np.minimum(1.0, vmax / np.maximum(speed, 1e-9))[:, None]
        new_vel[~moving] = 0.0
        new_pos = pos + new_vel * dt
        # hard limits: nobody walks into a wall or into the robot
        d_new, _ = self.field.query(new_pos)
        blocked = (d_new < 0.5 * rad) & (d_new < d_o)
        gap_new = _norm(new_pos[:, None, :] - new_pos[None, :, :])
        np.fill_diagonal(gap_new, np.inf)
        touch = rad[:, None] + rad[None, :]
        blocked |= ((gap_new < touch) & (gap_new < d)).any(axis=1)
        if robot is not None:
            d_rn = _norm(new_pos - robot)
            blocked |= (d_rn < rad + robot_r) & (d_rn < _norm(pos - robot))
        new_pos[blocked] = pos[blocked]
        new_vel[blocked] = 0.0
        self.pos[idx], self.vel[idx] = new_pos, new_vel
        self._advance_routes(self._near_goal(idx[moving]))

    def _is_last_leg(self, i: int) -> bool:
        return (not self._route_loop[i] and self._route_idx[i] >= len(self._routes[i]) - 1
                and not self._on_corner[i])

    def _near_goal(self, idx: np.ndarray) -> np.ndarray:
        """Those of `idx` on a route who may be within tolerance of their goal (a generous
        bound: the np.linalg.norm of `_advance_routes` decides, as before). Not who gathers
        into a group: they hold their slot (and come back if pushed away)."""
        tol = self.params.goal_tolerance_m
        near = _norm(self.goal[idx] - self.pos[idx]) <= tol * (1 + 1e-9) + 1e-12
        return idx[near & (self.mode[idx] != GATHER)]

    def _advance_routes(self, near: np.ndarray) -> None:
        """The next route point (or a stop) for those of `near` who have reached theirs, then
        the detours (`_follow_detours`)."""
        tol = self.params.goal_tolerance_m
        for i in near:
            if not self._on_corner[i] and np.linalg.norm(self.goal[i] - self.pos[i]) <= tol:
                self._next_point(i)
        self._follow_detours()

    def _follow_detours(self) -> None:
        """The next corner of a detour once the point after it is in straight sight (from near
        the corner, not yet: the way there could still cut through the jamb); a detour for a
        walker who stands still with the way ahead blocked (pushed off it by others), looked
        for once a second."""
        walking = np.flatnonzero(self.present & (self.mode == WALK)
                                 & (self.posture == Posture.STANDING))
        for i in walking[self._on_corner[walking]]:
            self._pass_corner(i)
        stalled = walking[(_norm(self.vel[walking]) < STALLED_MPS) & ~self._on_corner[walking]
                          & (self.t_s - self._checked_s[walking] >= 1.0)]
        for i in stalled:
            self._checked_s[i] = self.t_s
            if not self.walkways.clear(self.pos[i], self.goal[i], self.radius[i]):
                self._steer(i)

    def _next_point(self, i: int) -> None:
        k = self._route_idx[i] + 1
        if k >= len(self._routes[i]):
            if not self._route_loop[i]:
                self.mode[i] = STATIC
                self.vel[i] = 0.0
                return
            k = 0
        self._route_idx[i] = k
        self._steer(i)

    def _steer(self, i: int) -> None:
        """Head for the current route point, by the corners of a way round obstacles where the
        straight way is blocked (`Walkways.via`)."""
        point = self._routes[i][self._route_idx[i]]
        self._detours[i] = self.walkways.via(self.pos[i], point)
        self._on_corner[i] = bool(self._detours[i])
        self.goal[i] = self._detours[i][0] if self._detours[i] else point

    def _pass_corner(self, i: int) -> None:
        detour = self._detours[i]
        after = detour[1] if len(detour) > 1 else self._routes[i][self._route_idx[i]]
        if self.walkways.clear(self.pos[i], after, self.radius[i]):
            detour.pop(0)
            self._on_corner[i] = bool(detour)
            self.goal[i] = after

    def _update_yaw(self, dt: float, robot: np.ndarray | None) -> None:
        """Everyone turns, at most at the turn rate, to their heading: where they walk, else
        their group's centre, or the robot while they look at it (the kernel `_turn`)."""
        has_robot = robot is not None
        rx, ry = (float(robot[0]), float(robot[1])) if has_robot else (0.0, 0.0)
        _turn(self.yaw, self.yaw_target, self.vel, self.pos, self.present, self.group,
              self._group_centre, self.look_until, self.t_s, has_robot, rx, ry,
              self.params.turn_rate_rad_s * dt)

    def _update_yaw_reference(self, dt: float, robot: np.ndarray | None) -> None:
        """`_update_yaw` in numpy and Python: what `_turn` is tested against."""
        speed = _norm(self.vel)
        walking = speed > 0.1
        target = self.yaw_target.copy()
        target[walking] = np.arctan2(self.vel[walking, 1], self.vel[walking, 0])
        for gi in range(len(self.group_ids)):
            c = self._group_centre[gi]
            for i in self._present_members(gi):
                if not walking[i]:
                    target[i] = math.atan2(c[1] - self.pos[i, 1], c[0] - self.pos[i, 0])
        if robot is not None:
            look = self.look_until > self.t_s
            rel = robot - self.pos[look]
            target[look] = np.arctan2(rel[:, 1], rel[:, 0])
        self.yaw_target = target
        err = wrap_angle(target - self.yaw)
        max_turn = self.params.turn_rate_rad_s * dt
        self.yaw = wrap_angle(self.yaw + np.clip(err, -max_turn, max_turn))

    # views ----------------------------------------------------------------------------------
    def _gesture_of(self, i: int) -> tuple[str, tuple[float, float] | None]:
        if self.gesture_until[i] <= self.t_s:
            return "none", None
        kind = GESTURES[self.gesture[i]]
        target = tuple(float(v) for v in self.gesture_target[i]) if kind == "point" else None
        return kind, target

    def ground_truth(self) -> list[PersonState]:
        """Present people, in world order (the arrays read once, as Python values)."""
        pos, vel, yaw = self.pos.tolist(), self.vel.tolist(), self.yaw.tolist()
        posture, group = self.posture.tolist(), self.group.tolist()
        speaking = (self.speaking_until > self.t_s).tolist()
        gesturing = (self.gesture_until > self.t_s).tolist()
        out = []
        for i in np.flatnonzero(self.present).tolist():
            gesture, target = self._gesture_of(i) if gesturing[i] else ("none", None)
            out.append(PersonState(id=self.ids[i], x=pos[i][0], y=pos[i][1], yaw=yaw[i],
                                   vx=vel[i][0], vy=vel[i][1], posture=_POSTURES[posture[i]],
                                   group_id=self.group_ids[group[i]] if group[i] >= 0 else None,
                                   speaking=speaking[i], gesture=gesture,
                                   gesture_target=target))
        return out

    def positions_and_radii(self) -> tuple[np.ndarray, np.ndarray]:
        """((N, 2) positions, (N,) radii) of the present people, in ground_truth() order."""
        idx = np.flatnonzero(self.present)
        return self.pos[idx].copy(), self.radius[idx].copy()

    def groups(self) -> dict[str, list[str]]:
        """Groups with at least two present members: group id -> member ids."""
        out = {}
        for gi, gid in enumerate(self.group_ids):
            members = self._present_members(gi)
            if len(members) >= 2:
                out[gid] = [self.ids[m] for m in members]
        return out

    def group_centre(self, group_id: str) -> tuple[float, float] | None:
        """The o-space centre of a group (None if unknown or empty)."""
        if group_id not in self.group_ids:
            return None
        gi = self.group_ids.index(group_id)
        if not self._group_has_centre[gi]:
            return None
        return (float(self._group_centre[gi, 0]), float(self._group_centre[gi, 1]))

    def pop_speech(self) -> list[Utterance]:
        """Utterances due since the last call."""
        out, self._speech = self._speech, []
        return out


# -- the kernels: the references' arithmetic, compiled --------------------------------------
MAX_ROW = 128  # the most people `_social_force` takes (`_pairwise_sum`'s limit)
_kernels_loaded = False


def _load_kernels() -> None:
    """The kernels' first call, once per process, on two walkers: numba loads them from its
    cache (about 0.5 s; or compiles them, the first time on a machine: seconds) when a
    simulation is built, not in the first step of a node's timer. That step's stall, and the
    long step after it, moved someone at the edge of the camera's view out of it (people.test).
    """
    global _kernels_loaded
    if _kernels_loaded:
        return
    _kernels_loaded = True
    walk = {"type": "social_force", "goal": [1.0, 0.0]}
    world = World.from_dict({"name": "kernels", "bounds": [-2, -2, 2, 2], "walls": [],
                             "robot": {"pose": [0.0, 1.0, 0.0]}, "people": [
                                 {"id": "a", "pose": [-1.0, 0.0, 0.0], "motion": walk},
                                 {"id": "b", "pose": [0.0, -1.0, 0.0], "motion": walk}]})
    sim = PeopleSimulation(world)
    sim.step(0.05, 0.05, (0.0, 1.0), 0.3)
    sim.step(0.1, 0.05)


def _force_coefficients(p: PeopleSimParams) -> np.ndarray:
    """The parameters `_social_force` reads, in its order (one array: one argument to pass);
    taken at construction, like the obstacle field."""
    return np.array([p.relaxation_time_s, p.slowdown_radius_m, p.person_repulsion_mps2,
                     p.person_repulsion_range_m, p.anisotropy, p.group_repulsion_scale,
                     p.obstacle_repulsion_mps2, p.obstacle_repulsion_range_m,
                     p.robot_repulsion_mps2, p.robot_repulsion_range_m, p.interaction_range_m,
                     p.pass_right_bias, p.max_speed_factor, p.goal_tolerance_m], dtype=float)


@njit(cache=True)
def _social_force(pos, vel, present, mode, posture, goal, speed, avoid, radius, group,
                  route_idx, route_len, route_loop, on_corner, dt, coef, has_robot, rx, ry,
                  robot_r, dist, unit, origin_x, origin_y, res):  # pragma: no cover - compiled
    """`_integrate_reference` up to its `_advance_routes`, operation for operation, in place
    on `pos` and `vel`: (True, its `_near_goal`: the indices of the present people who may
    move and may have reached their goal), or (False, nothing changed) where an input is not
    finite or more than `MAX_ROW` people are present (the reference's job). A pair farther
    apart than the interaction range adds no force (the reference adds its zero)."""
    idx = np.flatnonzero(present)
    if idx.size > MAX_ROW or not _finite(idx, pos, vel, goal, speed, radius, has_robot, robot_r):
        return False, idx[:0]
    moving = (mode[idx] != STATIC) & (posture[idx] == _STANDING)
    if not moving.any():
        vel[idx] = 0.0
        return True, idx[:0]
    ex, ey, v0 = _desired(idx, pos, goal, speed, mode, route_idx, route_len, route_loop,
                          on_corner, coef[1])  # slowdown_radius_m
    new_pos, new_vel, d_obst = _step_velocities(idx, moving, ex, ey, v0, pos, vel, speed,
                                                avoid, radius, group, dt, coef, has_robot, rx,
                                                ry, robot_r, dist, unit, origin_x, origin_y,
                                                res)
    blocked = np.zeros(idx.size, dtype=np.bool_)  # all decided on the positions before
    for a in range(idx.size):
        blocked[a] = _blocked(a, idx, new_pos, d_obst, pos, radius, has_robot, rx, ry, robot_r,
                              dist, origin_x, origin_y, res)
    for a in range(idx.size):
        i = idx[a]
        if blocked[a]:
            vel[i, 0] = vel[i, 1] = 0.0
        else:
            pos[i, 0], pos[i, 1] = new_pos[a, 0], new_pos[a, 1]
            vel[i, 0], vel[i, 1] = new_vel[a, 0], new_vel[a, 1]
    return True, idx[_near_goal(idx, moving, pos, goal, mode, coef[13])]  # goal_tolerance_m


@njit(cache=True)
def _near_goal(idx, moving, pos, goal, mode, tol):  # pragma: no cover - compiled
    """`PeopleSimulation._near_goal` of the moving people: a mask over `idx`."""
    near = np.zeros(idx.size, dtype=np.bool_)
    for a in range(idx.size):
        i = idx[a]
        dx, dy = goal[i, 0] - pos[i, 0], goal[i, 1] - pos[i, 1]
        near[a] = (moving[a] and mode[i] != GATHER
                   and np.sqrt(dx * dx + dy * dy) <= tol * (1 + 1e-9) + 1e-12)
    return near


@njit(cache=True)
def _finite(idx, pos, vel, goal, speed, radius, has_robot, robot_r):  # pragma: no cover
    """Whether every input of the present people (and the robot's radius) is finite."""
    if has_robot and not np.isfinite(robot_r):
        return False
    for i in idx:
        for v in (pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1], goal[i, 0], goal[i, 1], speed[i],
                  radius[i]):
            if not np.isfinite(v):
                return False
    return True


@njit(cache=True)
def _cell(x, y, origin_x, origin_y, res, shape):  # pragma: no cover - compiled
    """`ObstacleField.cells` of one point: (row, col), floored, clipped to the grid."""
    col = min(max(int(np.floor((x - origin_x) / res)), 0), shape[1] - 1)
    row = min(max(int(np.floor((y - origin_y) / res)), 0), shape[0] - 1)
    return row, col


@njit(cache=True)
def _desired(idx, pos, goal, speed, mode, route_idx, route_len, route_loop, on_corner,
             slowdown_m):  # pragma: no cover - compiled
    """Unit directions to the goals (0 at the goal) and desired speeds, slowing down on the
    last leg of a route (not to a detour's corner), and into a group slot."""
    n = idx.size
    ex, ey, v0 = np.zeros(n), np.zeros(n), np.empty(n)
    for a in range(n):
        i = idx[a]
        tx, ty = goal[i, 0] - pos[i, 0], goal[i, 1] - pos[i, 1]
        d = np.sqrt(tx * tx + ty * ty)
        if d > 1e-9:
            ex[a], ey[a] = tx / d, ty / d
        last_leg = mode[i] == GATHER or (not route_loop[i] and route_idx[i] >= route_len[i] - 1
                                         and not on_corner[i])
        v0[a] = speed[i] * (min(max(d / slowdown_m, 0.0), 1.0) if last_leg else 1.0)
    return ex, ey, v0


@njit(cache=True)
def _step_velocities(idx, moving, ex, ey, v0, pos, vel, speed, avoid, radius, group, dt, coef,
                     has_robot, rx, ry, robot_r, dist, unit, origin_x, origin_y, res
                     ):  # pragma: no cover - compiled
    """The social force on each present person, their new velocity (capped; zero for who
    does not move) and position, and their distance to the nearest obstacle now."""
    tau, _, a_p, b_p, aniso, group_scale, a_o, b_o, a_r, b_r, reach, bias, vmax_factor, _ = coef
    n = idx.size
    new_pos, new_vel, d_obst = np.empty((n, 2)), np.empty((n, 2)), np.empty(n)
    ahead = np.empty(n)  # one person's head-on terms, summed as numpy sums a row
    for a in range(n):
        i = idx[a]
        fx = (ex[a] * v0[a] - vel[i, 0]) / tau
        fy = (ey[a] * v0[a] - vel[i, 1]) / tau
        # people: anisotropic repulsion, weaker within a group
        sx = sy = 0.0
        ahead[:] = 0.0
        for b in range(n):
            j = idx[b]
            dx, dy = pos[i, 0] - pos[j, 0], pos[i, 1] - pos[j, 1]
            d = np.sqrt(dx * dx + dy * dy)
            if b == a or not d < reach:
                continue
            nx, ny = dx / max(d, 1e-6), dy / max(d, 1e-6)
            cos_phi = -(nx * ex[a] + ny * ey[a])
            w = aniso + (1 - aniso) * (1 + cos_phi) / 2
            mag = a_p * np.exp((radius[i] + radius[j] - d) / b_p) * w
            if group[i] == group[j] and group[i] >= 0:
                mag = mag * group_scale
            sx += mag * nx
            sy += mag * ny
            ahead[b] = mag * max(cos_phi, 0.0)
        fx += sx
        fy += sy
        head_on = _pairwise_sum(ahead)
        # walls and furniture
        row, col = _cell(pos[i, 0], pos[i, 1], origin_x, origin_y, res, dist.shape)
        d_o, nx, ny = dist[row, col], unit[row, col, 0], unit[row, col, 1]
        f_o = a_o * np.exp((radius[i] - d_o) / b_o) if d_o < reach else 0.0
        fx += f_o * nx
        fy += f_o * ny
        head_on = head_on + f_o * max(-(nx * ex[a] + ny * ey[a]), 0.0)
        # the robot
        if has_robot:
            dx, dy = pos[i, 0] - rx, pos[i, 1] - ry
            d_r = np.sqrt(dx * dx + dy * dy)
            nx, ny = dx / max(d_r, 1e-6), dy / max(d_r, 1e-6)
            f_r = a_r * np.exp((radius[i] + robot_r - d_r) / b_r) if d_r < reach else 0.0
            fx += f_r * nx
            fy += f_r * ny
            head_on = head_on + f_r * max(-(nx * ex[a] + ny * ey[a]), 0.0)
        # head-on: passed on the right
        fx += bias * head_on * ey[a]
        fy += bias * head_on * -ex[a]
        # scripted walkers that do not avoid go straight at their speed; the cap
        if avoid[i]:
            vx, vy = vel[i, 0] + fx * dt, vel[i, 1] + fy * dt
        else:
            vx, vy = ex[a] * v0[a], ey[a] * v0[a]
        cap = min(1.0, vmax_factor * speed[i] / max(np.sqrt(vx * vx + vy * vy), 1e-9))
        vx, vy = (vx * cap, vy * cap) if moving[a] else (0.0, 0.0)
        new_vel[a, 0], new_vel[a, 1] = vx, vy
        new_pos[a, 0], new_pos[a, 1] = pos[i, 0] + vx * dt, pos[i, 1] + vy * dt
        d_obst[a] = d_o
    return new_pos, new_vel, d_obst


@njit(cache=True)
def _pairwise_sum(x):  # pragma: no cover - compiled
    """``np.add.reduce(x)`` of a float array of at most `MAX_ROW` values, its very order
    (numpy's pairwise summation: eight running sums), so that the kernel's sums over a row are
    the reference's to the last bit. Above 128 numpy halves the row, recursively; a recursive
    function is what numba's cache cannot hold (numba issue 6061: a segfault on loading)."""
    n = x.size
    if n < 8:
        total = 0.0
        for k in range(n):
            total += x[k]
        return total
    r = x[:8].copy()
    blocks_end = n - n % 8
    for k in range(8, blocks_end, 8):
        r += x[k:k + 8]
    total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    for k in range(blocks_end, n):
        total += x[k]
    return total


@njit(cache=True)
def _blocked(a, idx, new_pos, d_obst, pos, radius, has_robot, rx, ry, robot_r, dist, origin_x,
             origin_y, res):  # pragma: no cover - compiled
    """The hard limits: whether the `a`-th present person's step would take them into a wall
    (closer than half their radius and closer than before), into someone (discs overlapping
    and closer than before) or into the robot."""
    i = idx[a]
    row, col = _cell(new_pos[a, 0], new_pos[a, 1], origin_x, origin_y, res, dist.shape)
    if dist[row, col] < 0.5 * radius[i] and dist[row, col] < d_obst[a]:
        return True
    for b in range(idx.size):
        j = idx[b]
        if b == a:
            continue
        dx, dy = new_pos[a, 0] - new_pos[b, 0], new_pos[a, 1] - new_pos[b, 1]
        gap = np.sqrt(dx * dx + dy * dy)
        ox, oy = pos[i, 0] - pos[j, 0], pos[i, 1] - pos[j, 1]
        if gap < radius[i] + radius[j] and gap < np.sqrt(ox * ox + oy * oy):
            return True
    if has_robot:
        dx, dy = new_pos[a, 0] - rx, new_pos[a, 1] - ry
        d_new = np.sqrt(dx * dx + dy * dy)
        dx, dy = pos[i, 0] - rx, pos[i, 1] - ry
        return d_new < radius[i] + robot_r and d_new < np.sqrt(dx * dx + dy * dy)
    return False


@njit(cache=True)
def _turn(yaw, yaw_target, vel, pos, present, group, group_centre, look_until, t_s, has_robot,
          rx, ry, max_turn):  # pragma: no cover - compiled
    """`_update_yaw_reference`, operation for operation, in place on `yaw` and `yaw_target`
    (a present group member belongs to their group's present members)."""
    for i in range(yaw.size):
        target = yaw_target[i]
        if np.sqrt(vel[i, 0] * vel[i, 0] + vel[i, 1] * vel[i, 1]) > 0.1:
            target = np.arctan2(vel[i, 1], vel[i, 0])
        elif present[i] and group[i] >= 0:
            c = group_centre[group[i]]
            target = np.arctan2(c[1] - pos[i, 1], c[0] - pos[i, 0])
        if has_robot and look_until[i] > t_s:
            target = np.arctan2(ry - pos[i, 1], rx - pos[i, 0])
        yaw_target[i] = target
        err = (target - yaw[i] + np.pi) % (2.0 * np.pi) - np.pi  # wrap_angle
        turn = -max_turn if err < -max_turn else max_turn if err > max_turn else err  # np.clip
        yaw[i] = (yaw[i] + turn + np.pi) % (2.0 * np.pi) - np.pi
