"""Seeded navigation scenarios: waiting-room-like rooms, people, and a goal (ROS-free).

A scenario is a `spring_common.world.World` (what `Simulation.reset` takes: walls, furniture,
the robot's start, the people and their groups) plus the goal the robot must reach: a pose, a
person or a group. Person and group goals are the approach pose that the social MPC's JOIN mode
would choose (`social_mpc_nav.approach.approach_pose`), so both controllers are asked the same.

Everything is drawn from one numpy Generator: the same seed gives the same scenario. A draw
that fails validation (start or goal not free, not connected, no approach pose) is redrawn from
the same generator, so this stays deterministic.

Every scenario can be solved without entering anyone's intimate space or a group's o-space
(``keep_passage``): a person standing or seated, or a group, that would close the last passage
from the start to the goal is not placed. The passage is the free space the social navigation
leaves the robot's centre: the walls' clearance, and disks of the intimate radius plus the
robot's radius and the MPC's margin (``passage_margin_m``, the margin the global path keeps from
those spaces) around each person who stays put, and of the o-space radius plus the same around
each group (the target person or group excepted: the robot goes to it). A walker
counts where their walk ends and they stay (a social-force walk to a goal, waypoints without a
loop); one walking a loop moves on. Overtaking walkers walk on 1.2 m past the goal (0.5 m with
``keep_passage`` off), so as not to stop on it.

Example::

    scenario = generate_scenario(np.random.default_rng(7), robot_radius_m=model.base_radius_m)
    sim.reset(seed=7, world=scenario.world); scenario.goal
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.ndimage import distance_transform_edt, label
from social_mpc_nav.approach import approach_pose
from social_mpc_nav.social import GroupState, PersonState, SocialParams
from spring_common.world import (
    DEFAULT_RESOLUTION_M,
    Obstacle,
    OccupancyGrid,
    Wall,
    World,
    rasterise,
)

from social_mpc_nav.config import ApproachParams, ModeParams, MpcParams

Pose = tuple[float, float, float]
ROLES = ("standing", "seated", "walking", "group")
WALKS = ("crossing", "overtaking", "head_on")
GOAL_KINDS = ("pose", "person", "group")
WALL_M = 0.1
MARGIN_M = 0.4  # keep people and furniture this far inside the outer walls
OVERTAKE_PAST_GOAL_M = 1.2  # an overtaking walker's walk ends this far past the goal (keep_passage)


@dataclass(frozen=True)
class ScenarioConfig:
    """Ranges (lo, hi) are drawn uniformly (integers inclusive); weights need not sum to 1."""

    room_width_m: tuple[float, float] = (6.0, 12.0)
    room_depth_m: tuple[float, float] = (5.0, 10.0)
    divider_prob: float = 0.5              # a dividing wall with one doorway (a narrow passage)
    doorway_width_m: tuple[float, float] = (0.9, 1.6)
    n_boxes: tuple[int, int] = (0, 4)      # tables, cabinets, plants
    box_size_m: tuple[float, float] = (0.4, 1.4)
    chair_row_prob: float = 0.6            # a row of chairs along a wall (seats for people)
    n_people: tuple[int, int] = (0, 20)    # at most: a person with no valid place is skipped
    role_weights: Mapping[str, float] = field(default_factory=lambda: {
        "standing": 0.3, "seated": 0.2, "walking": 0.3, "group": 0.2})
    walk_weights: Mapping[str, float] = field(default_factory=lambda: {
        "crossing": 1.0, "overtaking": 1.0, "head_on": 1.0})
    group_size: tuple[int, int] = (2, 4)
    walk_speed_mps: tuple[float, float] = (0.5, 1.2)
    goal_weights: Mapping[str, float] = field(default_factory=lambda: {
        "pose": 0.6, "person": 0.2, "group": 0.2})
    min_goal_distance_m: float = 2.5
    person_radius_m: float = 0.25          # as the fake ARI's people (PeopleSimParams)
    robot_clearance_m: float = 0.1         # free space beyond the robot's radius at start/goal
    keep_passage: bool = True              # leave a way to the goal around everyone who stays put
    # (and keep other groups off the goal); False draws exactly what the generator drew before
    # 2026-12-24 (the perception data's scenes were drawn so)
    intimate_radius_m: float = ModeParams.intimate_radius_m  # ... outside their intimate space
    # ... and this much beyond it (and beyond a group's o-space): the navigator's path keeps the
    # MPC's obstacle margin from those spaces (planner.keep_out), so a way only as wide as the
    # robot's centre is closed to it
    passage_margin_m: float = MpcParams.inflation_m
    max_attempts: int = 100

    def __post_init__(self) -> None:
        for name, keys in (("role_weights", ROLES), ("walk_weights", WALKS),
                           ("goal_weights", GOAL_KINDS)):
            weights = getattr(self, name)
            if set(weights) - set(keys) or sum(weights.values()) <= 0 or min(
                    weights.values()) < 0:
                raise ValueError(f"{name}: {dict(weights)} needs keys among {keys}, "
                                 "weights >= 0 and a positive sum")
        lo, hi = self.n_people
        if not 0 <= lo <= hi:
            raise ValueError(f"n_people={self.n_people!r}: need 0 <= lo <= hi")


@dataclass(frozen=True)
class Scenario:
    """A world to simulate and the goal in it; ``target_id``: the person or group to join.

    ``spec`` is the world as a world-file mapping (``yaml.safe_dump(spec)`` writes a world file
    that `load_world` reads back); scenarios compare equal by it, not by the World's arrays.
    """

    world: World = field(compare=False)
    spec: dict
    goal: Pose
    goal_kind: str = "pose"
    target_id: str | None = None
    seed: int | None = None

    @property
    def start(self) -> Pose:
        return self.world.robot_pose


class _Reject(Exception):
    """This draw fails validation: draw again."""


def generate_scenario(rng: np.random.Generator | int, robot_radius_m: float,
                      config: ScenarioConfig | None = None,
                      approach: ApproachParams | None = None,
                      social: SocialParams | None = None) -> Scenario:
    """One valid scenario from ``rng`` (a Generator, or a seed kept in `Scenario.seed`)."""
    seed = int(rng) if isinstance(rng, int | np.integer) else None
    gen = np.random.default_rng(rng) if seed is not None else rng
    cfg = config or ScenarioConfig()
    for _ in range(cfg.max_attempts):
        try:
            return _Draw(gen, cfg, robot_radius_m, approach or ApproachParams(),
                         social or SocialParams()).scenario(seed)
        except _Reject:
            continue
    raise RuntimeError(f"no valid scenario in {cfg.max_attempts} attempts; config {cfg}")


EVALUATION_CONFIG = ScenarioConfig(
    n_people=(5, 5), role_weights={"standing": 0.5, "walking": 0.5}, goal_weights={"pose": 1.0})
EVALUATION_SEEDS = tuple(range(10_000, 10_100))


def standard_evaluation_set(robot_radius_m: float) -> list[Scenario]:
    """The fixed 100 scenarios to compare controllers on: waiting-room family, 5 people
    (about half walking, half standing), pose goals, seeds 10000..10099."""
    return [generate_scenario(seed, robot_radius_m, EVALUATION_CONFIG) for seed in EVALUATION_SEEDS]


def clearance_map(grid: OccupancyGrid) -> tuple[np.ndarray, Callable[[float, float], float]]:
    """Distance (m) of each cell to the nearest wall/furniture cell, and a lookup (x, y) -> m."""
    dist = distance_transform_edt(grid.data < 50) * grid.resolution_m

    def at(x: float, y: float) -> float:
        row, col = grid.world_to_cell(x, y)
        return float(dist[row, col]) if grid.inside(row, col) else 0.0
    return dist, at


class _Draw:
    """One attempt: the random choices in a fixed order, then validation."""

    def __init__(self, rng: np.random.Generator, cfg: ScenarioConfig, robot_r: float,
                 approach: ApproachParams, social: SocialParams) -> None:
        self.rng, self.cfg, self.robot_r = rng, cfg, robot_r
        self.approach, self.social = approach, social
        self.people: list[dict[str, Any]] = []
        self.groups: list[dict[str, Any]] = []
        self.target_id: str | None = None

    # -- random helpers --------------------------------------------------------------------
    def uniform(self, lo_hi: tuple[float, float]) -> float:
        return float(self.rng.uniform(*lo_hi))

    def choice(self, weights: Mapping[str, float]) -> str:
        keys = list(weights)
        p = np.array([weights[k] for k in keys], float)
        return keys[int(self.rng.choice(len(keys), p=p / p.sum()))]

    def point(self) -> np.ndarray:
        return np.array([self.rng.uniform(-self.hw + MARGIN_M, self.hw - MARGIN_M),
                         self.rng.uniform(-self.hd + MARGIN_M, self.hd - MARGIN_M)])

    def inside(self, p: np.ndarray) -> np.ndarray:
        return np.clip(p, [-self.hw + MARGIN_M, -self.hd + MARGIN_M],
                       [self.hw - MARGIN_M, self.hd - MARGIN_M])

    # -- the steps ---------------------------------------------------------------------------
    def scenario(self, seed: int | None) -> Scenario:
        self.room()
        self.furniture()
        self.grid = rasterise(self.bounds(), DEFAULT_RESOLUTION_M,
                              [Wall(np.array(w, float), WALL_M) for w in self.walls],
                              [Obstacle(o["name"], np.array(o["polygon"], float), o["kind"])
                               for o in self.obstacles])
        dist, self.clearance = clearance_map(self.grid)
        need = self.robot_r + self.cfg.robot_clearance_m
        self.free = dist > need
        self.components, _ = label(self.free)
        self.start = self.free_point(lambda p: self.connected(p, None), need)
        self.start_yaw = float(self.rng.uniform(-math.pi, math.pi))
        kind = self.choice(self.cfg.goal_weights)
        far = self.far_point(need)
        n = int(self.rng.integers(self.cfg.n_people[0], self.cfg.n_people[1] + 1))
        target_id = None
        if kind == "pose":
            self.goal_xy = far
            goal_yaw = float(self.rng.uniform(-math.pi, math.pi))
        elif kind == "person":
            self.goal_xy = far  # the route's end until the approach pose is known
            target_id = self.add_person(far, float(self.rng.uniform(-math.pi, math.pi)))
            n -= 1
        else:
            size = int(self.rng.integers(self.cfg.group_size[0], self.cfg.group_size[1] + 1))
            self.goal_xy = far
            target_id = self.add_group(far, size, target=True)
            n -= size
        self.target_id = target_id
        for _ in range(4 * max(n, 0)):  # a crowded room may not take everyone: bounded tries
            if n <= 0:
                break
            # a group takes at most the places left (keep_passage off: as before, any size)
            n -= self.add_role(self.choice(self.cfg.role_weights),
                               n if self.cfg.keep_passage else None)
        if kind != "pose":
            goal = self.join_pose(kind, target_id)
            self.goal_xy = np.array(goal[:2])
            goal_yaw = goal[2]
        self.check_goal()
        spec = self.world_dict((*self.start, self.start_yaw), people=True,
                               goal=(*self.goal_xy, goal_yaw))
        goal_pose = (float(self.goal_xy[0]), float(self.goal_xy[1]), float(goal_yaw))
        return Scenario(World.from_dict(spec, "scenario"), spec, goal_pose, kind, target_id, seed)

    def room(self) -> None:
        self.hw = self.uniform(self.cfg.room_width_m) / 2
        self.hd = self.uniform(self.cfg.room_depth_m) / 2
        hw, hd = self.hw, self.hd
        self.walls = [[[-hw, -hd], [hw, -hd], [hw, hd], [-hw, hd], [-hw, -hd]]]
        self.door: np.ndarray | None = None
        self.divider_x: float | None = None
        if self.rng.random() < self.cfg.divider_prob and hw > 2.5:
            x = float(self.rng.uniform(-hw + 2.0, hw - 2.0))
            width = self.uniform(self.cfg.doorway_width_m)
            y = float(self.rng.uniform(-hd + 0.5 + width / 2, hd - 0.5 - width / 2))
            self.walls += [[[x, -hd], [x, y - width / 2]], [[x, y + width / 2], [x, hd]]]
            self.door, self.divider_x = np.array([x, y]), x

    def furniture(self) -> None:
        self.obstacles: list[dict[str, Any]] = []
        self.chairs: list[np.ndarray] = []
        if self.rng.random() < self.cfg.chair_row_prob:
            count = int(self.rng.integers(3, 7))
            side = 1.0 if self.rng.random() < 0.5 else -1.0   # north or south wall
            x0 = float(self.rng.uniform(-self.hw + 0.5, self.hw - 0.5 - 0.6 * count))
            y = side * (self.hd - 0.35)
            for i in range(count):
                c = np.array([x0 + 0.3 + 0.6 * i, y])
                if not self.blocks_door(c, 0.25):
                    self.add_box(f"chair_{i}", "chair", c, 0.25, 0.25)
                    self.chairs.append(c)
        for i in range(int(self.rng.integers(self.cfg.n_boxes[0], self.cfg.n_boxes[1] + 1))):
            hx, hy = (self.uniform(self.cfg.box_size_m) / 2 for _ in range(2))
            c = self.point()
            if not self.blocks_door(c, max(hx, hy)):
                self.add_box(f"box_{i}", "table", c, hx, hy)

    def blocks_door(self, c: np.ndarray, half: float) -> bool:
        if self.divider_x is None:
            return False
        return (abs(c[0] - self.divider_x) < half + 0.1
                or float(np.linalg.norm(c - self.door)) < half + 1.3)

    def add_box(self, name: str, kind: str, c: np.ndarray, hx: float, hy: float) -> None:
        x, y = float(c[0]), float(c[1])
        self.obstacles.append({"name": name, "kind": kind, "polygon": [
            [x - hx, y - hy], [x + hx, y - hy], [x + hx, y + hy], [x - hx, y + hy]]})

    # -- validity ----------------------------------------------------------------------------
    def connected(self, p: np.ndarray, to: np.ndarray | None) -> bool:
        row, col = self.grid.world_to_cell(p[0], p[1])
        if not self.grid.inside(row, col) or self.components[row, col] == 0:
            return False
        if to is None:
            return True
        r2, c2 = self.grid.world_to_cell(to[0], to[1])
        return bool(self.components[row, col] == self.components[r2, c2])

    def free_point(self, ok: Callable[[np.ndarray], bool], clearance: float) -> np.ndarray:
        for _ in range(50):
            p = self.point()
            if self.clearance(*p) > clearance and ok(p):
                return p
        raise _Reject

    def far_point(self, need: float) -> np.ndarray:
        """The route's end: reachable from the start, far enough, beyond the doorway if any."""
        def ok(p: np.ndarray) -> bool:
            across = (self.divider_x is None
                      or (p[0] - self.divider_x) * (self.start[0] - self.divider_x) < 0)
            return (across and self.connected(p, self.start)
                    and float(np.linalg.norm(p - self.start)) >= self.cfg.min_goal_distance_m)
        return self.free_point(ok, need)

    def person_ok(self, p: np.ndarray, seated: bool = False) -> bool:
        """Not in furniture (a seat excepted), not on anyone, clear of the robot's start/goal."""
        r = self.cfg.person_radius_m
        if not seated and self.clearance(*p) <= r + 0.05:
            return False
        if any(math.dist(p, q["pose"][:2]) < 2 * r + 0.15 for q in self.people):
            return False
        return (math.dist(p, self.start) > self.robot_r + r + 0.5
                and math.dist(p, self.goal_xy) > self.robot_r + r + 0.3)

    def check_goal(self) -> None:
        need = self.robot_r + self.cfg.robot_clearance_m
        if self.clearance(*self.goal_xy) <= need or not self.connected(self.goal_xy, self.start):
            raise _Reject
        r = self.robot_r + self.cfg.person_radius_m
        if any(math.dist(self.goal_xy, q["pose"][:2]) <= r for q in self.people):
            raise _Reject
        if not self.passage_open(final=True):
            raise _Reject

    def passage_open(self, final: bool = False) -> bool:
        """Whether the robot's centre can still go from the start to the goal around the
        safety check's disks of everyone who stays put (see the module; always with
        ``keep_passage`` off). Until the approach pose is known (not ``final``), the goal is
        the target person or group itself and their own disks are left out; at the end, only
        those of the target's members whom the approach pose is inside."""
        if not self.cfg.keep_passage:
            return True
        states = {q["id"]: social_state(q) for q in self.people}
        target = {self.target_id} | {m for g in self.groups if g["id"] == self.target_id
                                     for m in g["members"]}
        margin = self.robot_r + self.cfg.passage_margin_m
        reach = self.cfg.intimate_radius_m + margin
        disks = [(*at, reach) for q in self.people if (at := stays_at(q)) is not None
                 and not (q["id"] in target and (
                     not final or math.dist(q["pose"][:2], self.goal_xy) < reach))]
        for g in self.groups:
            if g["id"] != self.target_id:
                o = GroupState.from_members(g["id"], [states[m] for m in g["members"]])
                disks.append((o.cx, o.cy, o.radius_m + margin))
        g, free = self.grid, self.free.copy()
        for cx, cy, reach in disks:  # each disk on its bounding box of cells only
            (r0, c0), (r1, c1) = (g.world_to_cell(cx - reach, cy - reach),
                                  g.world_to_cell(cx + reach, cy + reach))
            if r1 < 0 or c1 < 0:
                continue
            r0, c0 = max(r0, 0), max(c0, 0)
            ys = g.origin_y + (np.arange(r0, r1 + 1) + 0.5) * g.resolution_m
            xs = g.origin_x + (np.arange(c0, c1 + 1) + 0.5) * g.resolution_m
            box = free[r0:r1 + 1, c0:c1 + 1]
            box &= ((xs[None, :] - cx) ** 2 + (ys[:, None] - cy) ** 2 >= reach * reach)[
                :box.shape[0], :box.shape[1]]
        components, _ = label(free)
        a, b = g.world_to_cell(*self.start), g.world_to_cell(*self.goal_xy)
        return bool(components[a] != 0 and components[a] == components[b])

    # -- people ------------------------------------------------------------------------------
    def new_id(self) -> str:
        return f"p{len(self.people)}"

    def add_person(self, p: np.ndarray, yaw: float, posture: str = "standing",
                   motion: dict | None = None) -> str:
        pid = self.new_id()
        entry: dict[str, Any] = {"id": pid, "pose": [float(p[0]), float(p[1]), float(yaw)],
                                 "posture": posture}
        if motion is not None:
            entry["motion"] = motion
        self.people.append(entry)
        return pid

    def add_group(self, centre: np.ndarray, size: int, target: bool = False) -> str:
        """Members on a circle facing its centre (an F-formation), static. The target group
        stands where the goal will be (its approach pose), so only it ignores the goal."""
        radius = max(0.6, 0.3 * size)
        phase = float(self.rng.uniform(0, 2 * math.pi))
        angles = phase + 2 * math.pi * np.arange(size) / size
        spots = [centre + radius * np.array([math.cos(a), math.sin(a)]) for a in angles]
        saved_goal = self.goal_xy
        if target or not self.cfg.keep_passage:  # off: as before 2026-12-24, anywhere
            self.goal_xy = centre + 100.0
        ok = all(self.person_ok(s) for s in spots) and all(
            math.dist(a, b) > 2 * self.cfg.person_radius_m for i, a in enumerate(spots)
            for b in spots[i + 1:])
        self.goal_xy = saved_goal
        if not ok:
            raise _Reject
        members = [self.add_person(s, a + math.pi) for s, a in zip(spots, angles, strict=True)]
        gid = f"g{len(self.groups)}"
        self.groups.append({"id": gid, "members": members})
        return gid

    def add_role(self, role: str, room: int | None = None) -> int:
        """One person (or a group of at most ``room``) of ``role``; returns how many people that
        was (0: skipped, also when they would close the last passage to the goal:
        `passage_open`)."""
        people, groups = len(self.people), len(self.groups)
        added = self.place_role(role, room)
        if added and not self.passage_open():
            del self.people[people:], self.groups[groups:]
            return 0
        return added

    def place_role(self, role: str, room: int | None = None) -> int:
        r = self.cfg.person_radius_m
        if role == "seated":
            free = [c for c in self.chairs
                    if all(math.dist(c, q["pose"][:2]) > 2 * r for q in self.people)]
            if not free:
                role = "standing"
            else:
                c = free[int(self.rng.integers(len(free)))]
                if not self.person_ok(c, seated=True):
                    return 0   # a seat next to the start or goal: nobody
                self.add_person(c, -math.pi / 2 if c[1] > 0 else math.pi / 2, "sitting")
                return 1
        if role == "group":
            size = int(self.rng.integers(self.cfg.group_size[0], self.cfg.group_size[1] + 1))
            if room is not None:
                size = min(size, room)
                if size < 2:
                    return 0
            for _ in range(20):
                try:
                    self.add_group(self.point(), size)
                    return size
                except _Reject:
                    continue
            return 0
        if role == "walking":
            return self.add_walker(self.choice(self.cfg.walk_weights))
        for _ in range(30):
            p = self.point()
            if self.person_ok(p):
                self.add_person(p, float(self.rng.uniform(-math.pi, math.pi)))
                return 1
        return 0

    def add_walker(self, walk: str) -> int:
        """Crossing the route (back and forth), overtaking the robot, or coming head-on."""
        route = self.goal_xy - self.start
        length = float(np.linalg.norm(route))
        u = route / length
        n = np.array([-u[1], u[0]])
        speed = self.uniform(self.cfg.walk_speed_mps)
        for _ in range(30):
            lateral = float(self.rng.uniform(-0.6, 0.6))
            if walk == "crossing":
                mid = self.start + u * length * float(self.rng.uniform(0.3, 0.7))
                half = float(self.rng.uniform(1.5, 3.0))
                a, b = self.inside(mid + n * half), self.inside(mid - n * half)
                motion = {"type": "waypoints", "waypoints": [b.tolist(), a.tolist()],
                          "speed_mps": speed, "loop": True}
                p, to = a, b
            elif walk == "overtaking":
                p = self.inside(self.start - u * float(self.rng.uniform(1.0, 2.0)) + n * lateral)
                ahead = OVERTAKE_PAST_GOAL_M if self.cfg.keep_passage else 0.5
                to = self.inside(self.goal_xy + u * ahead + n * lateral)
                motion = {"type": "social_force", "goal": to.tolist(),
                          "speed_mps": max(speed, 0.8)}
            else:
                p = self.inside(self.goal_xy + u * float(self.rng.uniform(0.3, 1.5)) + n * lateral)
                to = self.inside(self.start - u * 0.5 + n * lateral)
                motion = {"type": "social_force", "goal": to.tolist(), "speed_mps": speed}
            if self.person_ok(p) and self.clearance(*to) > self.cfg.person_radius_m:
                d = to - p
                self.add_person(p, math.atan2(d[1], d[0]), motion=motion)
                return 1
        return 0

    def join_pose(self, kind: str, target_id: str) -> Pose:
        """The MPC's approach pose for the target, from the people's start (see module)."""
        states = {q["id"]: social_state(q) for q in self.people}
        groups = [GroupState.from_members(g["id"], [states[m] for m in g["members"]])
                  for g in self.groups]
        if kind == "group":
            target = next(g for g in groups if g.id == target_id)
            members = [states[m] for m in target.members]
        else:
            target = states[target_id]
            members = [target]
        others = [s for s in states.values() if s not in members]
        need = self.robot_r + self.cfg.robot_clearance_m

        def free(x: float, y: float) -> bool:
            return self.clearance(x, y) > need and self.connected(np.array([x, y]), self.start)
        result = approach_pose(target, members, groups, tuple(self.start), self.approach,
                               self.social, others, free)
        if result.pose is None:
            raise _Reject
        return result.pose

    def bounds(self) -> list[float]:
        return [-self.hw - 0.2, -self.hd - 0.2, self.hw + 0.2, self.hd + 0.2]

    def world_dict(self, robot: Pose, people: bool, goal: Pose | None = None) -> dict:
        out: dict[str, Any] = {
            "name": "scenario",
            "bounds": self.bounds(),
            "walls": [{"points": w, "thickness": WALL_M} for w in self.walls],
            "obstacles": self.obstacles, "robot": {"pose": [float(v) for v in robot]}}
        if goal is not None:
            out["places"] = {"goal": [float(v) for v in goal]}
        if people:
            out["people"] = self.people
            out["groups"] = self.groups
        return out


def stays_at(person: Mapping[str, Any]) -> tuple[float, float] | None:
    """Where ``person`` (a world-file entry) ends up and stays: their pose if they stand or sit,
    the end of a social-force walk or of waypoints without a loop; None on a loop."""
    motion = person.get("motion")
    if motion is None:
        return float(person["pose"][0]), float(person["pose"][1])
    if motion.get("type") == "social_force":
        return float(motion["goal"][0]), float(motion["goal"][1])
    if motion.get("type") == "waypoints" and not motion.get("loop", False):
        return float(motion["waypoints"][-1][0]), float(motion["waypoints"][-1][1])
    return None


def social_state(person: Mapping[str, Any]) -> PersonState:
    """A world file's person entry as the social model's PersonState (at rest, at its start)."""
    x, y, yaw = person["pose"]
    return PersonState(x, y, yaw, sitting=person.get("posture") == "sitting", id=person["id"])


def scenario_social_states(world: World) -> list[PersonState]:
    """The world's people at their start as PersonStates (to recompute an approach pose)."""
    return [PersonState(*p.pose, sitting=p.posture == "sitting", id=p.id) for p in world.people]
