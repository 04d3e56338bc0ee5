"""ARI's differential-drive base, simulated (ROS-free, numpy).

`BaseSim` integrates velocity commands with a unicycle model at a fixed rate, as ARI's
``mobile_base_controller`` would execute them:

- commands are clamped to the velocity limits, then the velocity ramps towards them within the
  acceleration limits; when no command came for ``cmd_timeout_s`` the target drops to zero (the
  base brakes at its acceleration limit);
- a step moves along the exact arc: with v, w over dt,
  ``x += v/w (sin(th + w dt) - sin th)``, ``y -= v/w (cos(th + w dt) - cos th)``, ``th += w dt``;
- the wheels turn consistently with the motion actually made:
  ``d_left = (ds - dth * L/2) / r``, ``d_right = (ds + dth * L/2) / r`` (L separation, r radius);
- a step that would bring the base's disc into a wall, furniture or a person's disc (or deeper
  into one) is refused: the base stops there (velocity zero) and the step reports a `Collision`.
  Rotating in place and moving away from an obstacle stay allowed, so the robot can get free;
- odometry integrates the same motion with optional multiplicative noise (zero by default), so
  ``map -> odom`` drifts as on a real robot: ``T_map_odom = T_map_base * inv(T_odom_base)``.

Example::

    base = BaseSim(BaseSimConfig.from_model(model, limits), pose=(0, 0, 0), clearance=field)
    base.command(t=0.0, linear_mps=0.5, angular_radps=0.0)
    base.advance_to(1.0)          # fixed substeps of 1/rate_hz
    base.pose, base.velocity, base.wheel_positions
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import distance_transform_edt
from spring_common.people import wrap_angle  # noqa: F401 - also this module's API
from spring_common.robot_model import BaseLimits, RobotModel
from spring_common.world import OccupancyGrid

Pose = tuple[float, float, float]



@dataclass(frozen=True)
class BaseSimConfig:
    """Geometry, limits and simulation settings of the base (SI units).

    ``odom_noise_linear`` is the std of the relative error of each step's travelled distance,
    ``odom_noise_angular`` the std of the relative error of each step's rotation (both 0 by
    default: odom == map).
    """

    limits: BaseLimits
    wheel_radius_m: float
    wheel_separation_m: float
    radius_m: float
    rate_hz: float = 50.0
    odom_noise_linear: float = 0.0
    odom_noise_angular: float = 0.0
    max_substeps: int = 50

    def __post_init__(self) -> None:
        for name in ("wheel_radius_m", "wheel_separation_m", "radius_m", "rate_hz"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name}={value!r} must be a finite number > 0")
        for name in ("odom_noise_linear", "odom_noise_angular"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"{name}={value!r} must be a finite number >= 0")
        if self.max_substeps < 1:
            raise ValueError(f"max_substeps={self.max_substeps!r} must be >= 1")

    @classmethod
    def from_model(cls, model: RobotModel, limits: BaseLimits, **settings: float) -> BaseSimConfig:
        """Geometry from the robot description, limits from the base configuration."""
        return cls(limits=limits, wheel_radius_m=model.wheel_radius_m,
                   wheel_separation_m=model.wheel_separation_m, radius_m=model.base_radius_m,
                   **settings)

    @property
    def dt_s(self) -> float:
        return 1.0 / self.rate_hz


class StaticClearance:
    """Distance (m) from a point to the nearest occupied cell (its square, not its centre).

    Far from obstacles one lookup in a distance map (scipy's Euclidean distance transform,
    computed once) answers; within ``exact_within_m`` of an occupied cell the distance to the
    nearby cells' squares is computed exactly, so contact is found to the map's rasterisation,
    not to a cell. Outside the grid the distance is 0 (outside the map counts as occupied).
    """

    def __init__(self, grid: OccupancyGrid, exact_within_m: float = 0.5) -> None:
        self.grid = grid
        self.exact_within_m = exact_within_m
        self._occupied = grid.data >= 50
        if self._occupied.any():
            self._dist = distance_transform_edt(~self._occupied) * grid.resolution_m
        else:
            self._dist = np.full(grid.data.shape, np.inf)

    def distance(self, x: float, y: float) -> float:
        grid = self.grid
        row, col = grid.world_to_cell(x, y)
        if not grid.inside(row, col):
            return 0.0
        coarse = float(self._dist[row, col])
        if coarse > self.exact_within_m:
            return coarse - 1.5 * grid.resolution_m  # slack: cell centres, not the point
        half = math.ceil(self.exact_within_m / grid.resolution_m) + 1
        r0, c0 = max(row - half, 0), max(col - half, 0)
        rows, cols = np.nonzero(self._occupied[r0:row + half + 1, c0:col + half + 1])
        if len(rows) == 0:
            return coarse
        cx, cy = grid.cell_to_world(rows + r0, cols + c0)
        h = grid.resolution_m / 2.0
        dx = np.maximum(np.abs(cx - x) - h, 0.0)
        dy = np.maximum(np.abs(cy - y) - h, 0.0)
        return float(np.hypot(dx, dy).min())


@dataclass(frozen=True)
class Collision:
    """A refused step: what the base would have hit (``"static"`` or a person id) and where."""

    t_s: float
    obstacle: str
    pose: Pose
    linear_mps: float
    angular_radps: float

    def describe(self) -> str:
        what = "a wall or furniture" if self.obstacle == "static" else f"person '{self.obstacle}'"
        x, y, th = self.pose
        return (f"collision refused: moving at v={self.linear_mps:.2f} m/s, "
                f"w={self.angular_radps:.2f} rad/s would hit {what} at "
                f"x={x:.2f} y={y:.2f} th={th:.2f}; base stopped")


@dataclass
class _People:
    xy: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    radii: np.ndarray = field(default_factory=lambda: np.zeros(0))
    ids: Sequence[str] = ()


class BaseSim:
    """The simulated base; see the module docstring. Time ``t`` in seconds (any epoch)."""

    def __init__(self, config: BaseSimConfig, pose: Sequence[float] = (0.0, 0.0, 0.0),
                 clearance: StaticClearance | None = None,
                 rng: np.random.Generator | None = None, t0_s: float = 0.0) -> None:
        self.config = config
        self.clearance = clearance
        self.rng = rng if rng is not None else np.random.default_rng()
        self.pose: Pose = (float(pose[0]), float(pose[1]), float(pose[2]))
        self.odom_pose: Pose = (0.0, 0.0, 0.0)
        self._map_odom: Pose = self.pose  # odom starts at the robot's start pose
        self.velocity: tuple[float, float] = (0.0, 0.0)
        self.target: tuple[float, float] = (0.0, 0.0)
        self.wheel_positions: tuple[float, float] = (0.0, 0.0)
        self.wheel_velocities: tuple[float, float] = (0.0, 0.0)
        self.t_s = float(t0_s)
        self._last_command_s = -math.inf
        self._people = _People()
        self.last_collision: Collision | None = None

    # -- inputs -------------------------------------------------------------------------------
    def command(self, t_s: float, linear_mps: float, angular_radps: float) -> tuple[float, float]:
        """Sets the target velocity; returns it clamped to the limits. Raises ValueError on NaN."""
        if not (math.isfinite(linear_mps) and math.isfinite(angular_radps)):
            raise ValueError(f"velocity command ({linear_mps}, {angular_radps}) is not finite")
        self.target = self.config.limits.clamp(float(linear_mps), float(angular_radps))
        self._last_command_s = float(t_s)
        return self.target

    def stop(self) -> None:
        """Drops the target to zero now (the base still brakes within its limits)."""
        self.target = (0.0, 0.0)
        self._last_command_s = -math.inf

    def set_people(self, xy: np.ndarray, radii: np.ndarray, ids: Sequence[str] = ()) -> None:
        """People's discs ((N, 2) m, (N,) m) that the base must not enter."""
        self._people = _People(np.asarray(xy, dtype=float).reshape(-1, 2),
                               np.asarray(radii, dtype=float).reshape(-1), tuple(ids))

    @property
    def people_discs(self) -> tuple[np.ndarray, np.ndarray]:
        """Copies of the people's discs last set: ((N, 2) centres, (N,) radii), m."""
        return self._people.xy.copy(), self._people.radii.copy()

    # -- simulation ---------------------------------------------------------------------------
    def advance_to(self, t_s: float) -> list[Collision]:
        """Fixed substeps of 1/rate_hz up to ``t_s`` (at most ``max_substeps``; a longer gap
        is skipped, not simulated). Returns the collisions of these substeps."""
        dt = self.config.dt_s
        collisions = []
        n = int(math.floor((t_s - self.t_s) / dt + 1e-9))
        if n > self.config.max_substeps:
            self.t_s = t_s - self.config.max_substeps * dt
            n = self.config.max_substeps
        for _ in range(max(n, 0)):
            hit = self.step(dt)
            if hit is not None:
                collisions.append(hit)
        return collisions

    def step(self, dt_s: float) -> Collision | None:
        """One integration step of ``dt_s`` seconds."""
        cfg, lim = self.config, self.config.limits
        self.t_s += dt_s
        if self.t_s - self._last_command_s > lim.cmd_timeout_s:
            self.target = (0.0, 0.0)
        v = _ramp(self.velocity[0], self.target[0], lim.max_linear_accel_mps2 * dt_s)
        w = _ramp(self.velocity[1], self.target[1], lim.max_angular_accel_radps2 * dt_s)
        new_pose = integrate_unicycle(self.pose, v, w, dt_s)
        hit = self._collision(new_pose)
        if hit is not None:
            self.velocity = (0.0, 0.0)
            self.wheel_velocities = (0.0, 0.0)
            self.last_collision = Collision(self.t_s, hit, self.pose, v, w)
            return self.last_collision
        ds = v * dt_s
        dth = w * dt_s
        half = cfg.wheel_separation_m / 2.0
        d_left = (ds - dth * half) / cfg.wheel_radius_m
        d_right = (ds + dth * half) / cfg.wheel_radius_m
        self.wheel_positions = (self.wheel_positions[0] + d_left,
                                self.wheel_positions[1] + d_right)
        self.wheel_velocities = (d_left / dt_s, d_right / dt_s)
        self.pose = new_pose
        self.velocity = (v, w)
        self._integrate_odom(v, w, dt_s)
        return None

    def _integrate_odom(self, v: float, w: float, dt_s: float) -> None:
        cfg = self.config
        if cfg.odom_noise_linear > 0:
            v *= 1.0 + self.rng.normal(0.0, cfg.odom_noise_linear)
        if cfg.odom_noise_angular > 0:
            w *= 1.0 + self.rng.normal(0.0, cfg.odom_noise_angular)
        self.odom_pose = integrate_unicycle(self.odom_pose, v, w, dt_s)
        # map -> odom: the true pose composed with the inverse of the odometry estimate
        self._map_odom = compose(self.pose, invert(self.odom_pose))

    @property
    def map_to_odom(self) -> Pose:
        """Pose of the odom frame in map (the start pose while odometry is exact)."""
        return self._map_odom

    def clearance_at(self, x: float, y: float) -> tuple[float, str]:
        """Free distance (m) from the base's disc at (x, y) to the nearest obstacle, and which."""
        best, what = math.inf, "static"
        if self.clearance is not None:
            best = self.clearance.distance(x, y) - self.config.radius_m
        people = self._people
        if len(people.radii):
            gaps = (np.hypot(people.xy[:, 0] - x, people.xy[:, 1] - y) - people.radii
                    - self.config.radius_m)
            k = int(np.argmin(gaps))
            if gaps[k] < best:
                best = float(gaps[k])
                what = people.ids[k] if k < len(people.ids) else f"person_{k}"
        return best, what

    def _collision(self, new_pose: Pose) -> str | None:
        """What the step to ``new_pose`` would hit, or None. Refused when the new pose overlaps
        an obstacle deeper than the current pose does."""
        gap_new, what = self.clearance_at(new_pose[0], new_pose[1])
        if gap_new >= 0.0:
            return None
        gap_now, _ = self.clearance_at(self.pose[0], self.pose[1])
        return what if gap_new < gap_now - 1e-9 else None  # turning in place keeps the gap


def integrate_unicycle(pose: Sequence[float], v: float, w: float, dt_s: float) -> Pose:
    """Exact unicycle step along the arc (straight line when w ~ 0)."""
    x, y, th = pose
    if abs(w) < 1e-9:
        return (x + v * dt_s * math.cos(th), y + v * dt_s * math.sin(th), th)
    th_new = th + w * dt_s
    r = v / w
    return (x + r * (math.sin(th_new) - math.sin(th)),
            y - r * (math.cos(th_new) - math.cos(th)), wrap_angle(th_new))


def compose(a: Sequence[float], b: Sequence[float]) -> Pose:
    """Pose b (given in frame a) expressed in a's parent: a * b."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], wrap_angle(a[2] + b[2]))


def invert(a: Sequence[float]) -> Pose:
    """Inverse of a 2-D pose."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], wrap_angle(-a[2]))


def _ramp(current: float, target: float, max_change: float) -> float:
    return current + min(max(target - current, -max_change), max_change)
