"""Personal and group spaces, the social cost ``F_soc`` and constant-velocity motion prediction.

The functions take an array module ``xp`` (``numpy`` or ``jax.numpy``) so that one formula serves
the grid rebuilt in numpy (reference MPC, published maps) and the analytic cost evaluated inside
the jitted MPC. Everything is in the ``map`` frame (REP-103), metres, radians, seconds.

Personal space (Kirby's asymmetric Gaussian, as used in Truong and Ngo's proactive social motion
model): in the person's frame (x along the facing direction),

    f(x, y) = A exp(-(x^2 / (2 s_x^2) + y^2 / (2 s_y^2)))
    s_x = sigma_front + k_v * speed  if x > 0 (in front) else sigma_rear
    s_y = sigma_side

all sigmas times ``sitting_scale`` for a seated person. Group space:
``w_g exp(-d / (sqrt(2) sigma_m))`` around the group's centre, ``sigma_m`` = ``group_sigma_scale``
times the group's radius (half its width). ``F_soc`` is the max over all of them.

Example:
    >>> import numpy as np
    >>> p = SocialParams()
    >>> people = pack_people([PersonState(0.0, 0.0, 0.0)], 4)
    >>> front = social_cost(np, np.array([0.5]), np.array([0.0]), people, pack_groups([], 2), p)
    >>> back = social_cost(np, np.array([-0.5]), np.array([0.0]), people, pack_groups([], 2), p)
    >>> bool(front[0] > back[0])
    True
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from spring_common.people import wrap_angle  # noqa: F401 - also this module's API

# Columns of a packed people array (P, PERSON_COLUMNS).
PX, PY, PYAW, PVX, PVY, POMEGA, PSCALE, PMASK = range(8)
PERSON_COLUMNS = 8
# Columns of a packed group array (G, GROUP_COLUMNS).
GX, GY, GSIGMA, GVX, GVY, GMASK = range(6)
GROUP_COLUMNS = 6


@dataclass(frozen=True)
class SocialParams:
    """Shape of the social spaces (m, s, unitless). Defaults are those of config/social_mpc.yaml."""

    amplitude: float = 1.0
    sigma_front_m: float = 0.7
    sigma_side_m: float = 0.45
    sigma_rear_m: float = 0.35
    speed_gain_s: float = 0.8
    sitting_scale: float = 0.7
    group_weight: float = 1.0
    group_sigma_scale: float = 0.7

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"social.{name}: {value!r} must be a finite number > 0")
        if self.sitting_scale > 1.0:
            raise ValueError(f"social.sitting_scale: {self.sitting_scale!r} must be in (0, 1]")


@dataclass(frozen=True)
class PersonState:
    """A person as the social model needs it: pose and velocity in ``map``; seated or not."""

    x: float
    y: float
    yaw: float
    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0
    sitting: bool = False
    id: str = ""


@dataclass(frozen=True)
class GroupState:
    """A group: its members' ids and the centre, radius and velocity derived from them."""

    id: str
    members: tuple[str, ...]
    cx: float
    cy: float
    radius_m: float
    vx: float = 0.0
    vy: float = 0.0

    @classmethod
    def from_members(cls, group_id: str, members: Sequence[PersonState]) -> GroupState:
        """Centre = mean of the members, radius = mean distance to it, velocity = mean velocity."""
        if not members:
            raise ValueError(f"group '{group_id}' has no tracked member")
        xy = np.array([[m.x, m.y] for m in members])
        centre = xy.mean(axis=0)
        radius = float(np.linalg.norm(xy - centre, axis=1).mean()) if len(members) > 1 else 0.0
        v = np.array([[m.vx, m.vy] for m in members]).mean(axis=0)
        return cls(group_id, tuple(m.id for m in members), float(centre[0]), float(centre[1]),
                   max(radius, 0.3), float(v[0]), float(v[1]))


def pack_people(people: Sequence[PersonState], max_people: int,
                sitting_scale: float = SocialParams.sitting_scale) -> np.ndarray:
    """People as a fixed-shape (max_people, 8) float array, unused rows masked out.

    A fixed shape keeps the jitted MPC from recompiling when people come and go.
    """
    if len(people) > max_people:
        raise ValueError(f"{len(people)} people exceed max_people={max_people}; raise max_people")
    out = np.zeros((max_people, PERSON_COLUMNS))
    out[:, PX:PY + 1] = 1e6  # far away: harmless even if a mask were ignored
    out[:, PSCALE] = 1.0
    for i, p in enumerate(people):
        out[i] = (p.x, p.y, p.yaw, p.vx, p.vy, p.omega, sitting_scale if p.sitting else 1.0, 1.0)
    return out


def pack_groups(groups: Sequence[GroupState], max_groups: int,
                sigma_scale: float = SocialParams.group_sigma_scale) -> np.ndarray:
    """Groups as a fixed-shape (max_groups, 6) float array, unused rows masked out."""
    if len(groups) > max_groups:
        raise ValueError(f"{len(groups)} groups exceed max_groups={max_groups}; raise max_groups")
    out = np.zeros((max_groups, GROUP_COLUMNS))
    out[:, GX:GY + 1] = 1e6
    out[:, GSIGMA] = 1.0
    for i, g in enumerate(groups):
        out[i] = (g.cx, g.cy, sigma_scale * g.radius_m, g.vx, g.vy, 1.0)
    return out


def predict_people(xp, people, t):
    """People after ``t`` seconds at constant linear and angular velocity (arcs; lines if omega~0).

    ``people`` (..., P, 8); ``t`` scalar or broadcastable to (..., P), e.g. (T, 1) for T times.
    The velocity vector turns with omega, the facing yaw too.
    """
    vx, vy, w = people[..., PVX], people[..., PVY], people[..., POMEGA]
    small = xp.abs(w) < 1e-3
    w_safe = xp.where(small, 1.0, w)
    s, c = xp.sin(w * t), xp.cos(w * t)
    # integral of R(w tau) v dtau over [0, t]
    ix = xp.where(small, t, s / w_safe)
    iy = xp.where(small, 0.5 * w * t * t, (1.0 - c) / w_safe)
    dx = ix * vx - iy * vy
    dy = iy * vx + ix * vy
    x = people[..., PX] + dx
    y = people[..., PY] + dy
    yaw = people[..., PYAW] + w * t
    nvx, nvy = c * vx - s * vy, s * vx + c * vy
    cols = [x, y, yaw, nvx, nvy, w, people[..., PSCALE], people[..., PMASK]]
    return xp.stack(xp.broadcast_arrays(*cols), axis=-1)


def predict_groups(xp, groups, t):
    """Groups after ``t`` seconds at constant velocity."""
    cols = [groups[..., GX] + t * groups[..., GVX], groups[..., GY] + t * groups[..., GVY],
            groups[..., GSIGMA], groups[..., GVX], groups[..., GVY], groups[..., GMASK]]
    return xp.stack(xp.broadcast_arrays(*cols), axis=-1)


def prepare_people(xp, people, params: SocialParams):
    """Per-person constants of the personal-space formula, computed once per solve.

    ``people`` (..., P, 8) -> dict of (..., P) arrays: position, facing (cos, sin), the inverse
    variances ``1 / (2 s^2)`` in front, behind and to the side, and the mask.
    """
    speed = xp.sqrt(people[..., PVX] ** 2 + people[..., PVY] ** 2 + 1e-12)
    scale = people[..., PSCALE]
    s_front = scale * (params.sigma_front_m + params.speed_gain_s * speed)
    s_rear = scale * params.sigma_rear_m
    s_side = scale * params.sigma_side_m
    return {
        "x": people[..., PX], "y": people[..., PY],
        "c": xp.cos(people[..., PYAW]), "s": xp.sin(people[..., PYAW]),
        "a_front": 0.5 / s_front**2, "a_rear": 0.5 / s_rear**2, "a_side": 0.5 / s_side**2,
        "w": params.amplitude * people[..., PMASK],
    }


def personal_space_prepared(xp, px, py, pp):
    """Personal-space cost of each prepared person at each point: (...,) -> (..., P)."""
    dx = px[..., None] - pp["x"]
    dy = py[..., None] - pp["y"]
    fx = pp["c"] * dx + pp["s"] * dy  # along the facing direction
    fy = pp["c"] * dy - pp["s"] * dx
    a_x = xp.where(fx > 0.0, pp["a_front"], pp["a_rear"])
    return pp["w"] * xp.exp(-(a_x * fx**2 + pp["a_side"] * fy**2))


def personal_space(xp, px, py, people, params: SocialParams):
    """Personal-space cost of each person at each point: points (...,) vs people (P, 8) ->
    (..., P)."""
    return personal_space_prepared(xp, px, py, prepare_people(xp, people, params))


def prepare_groups(xp, groups, params: SocialParams):
    """Per-group constants of the group-space formula: centre, ``1 / (sqrt(2) sigma_m)``, weight,
    and the members' radius (the o-space's edge, ``sigma_m / group_sigma_scale``)."""
    return {"x": groups[..., GX], "y": groups[..., GY],
            "k": 1.0 / (math.sqrt(2.0) * groups[..., GSIGMA]),
            "w": params.group_weight * groups[..., GMASK],
            "r": groups[..., GSIGMA] / params.group_sigma_scale}


def group_space_prepared(xp, px, py, gg):
    d = xp.sqrt((px[..., None] - gg["x"]) ** 2 + (py[..., None] - gg["y"]) ** 2 + 1e-12)
    return gg["w"] * xp.exp(-d * gg["k"])


def group_space(xp, px, py, groups, params: SocialParams):
    """Group-space cost ``w_g exp(-d / (sqrt(2) sigma_m))``: points (...,) vs groups (G, 6) ->
    (..., G)."""
    return group_space_prepared(xp, px, py, prepare_groups(xp, groups, params))


def social_cost(xp, px, py, people, groups, params: SocialParams):
    """``F_soc`` at points (...,): the max over every personal space and group space."""
    personal = personal_space(xp, px, py, people, params)
    group = group_space(xp, px, py, groups, params)
    return xp.maximum(xp.max(personal, axis=-1), xp.max(group, axis=-1))


def social_grid(people: np.ndarray, groups: np.ndarray, params: SocialParams, origin_x: float,
                origin_y: float, resolution_m: float, shape: tuple[int, int],
                cutoff: float = 0.01) -> np.ndarray:
    """``F_soc`` rasterised on a (H, W) grid (cell centres at origin + (index + 0.5) * res).

    Each space is evaluated only where it exceeds ``cutoff`` (a window around its centre),
    which keeps the rebuild of a 200 x 200 grid to a few milliseconds.
    """
    h, w = shape
    out = np.zeros(shape, dtype=np.float32)
    reach = math.sqrt(2.0 * math.log(1.0 / cutoff))  # Gaussian: cutoff at reach * sigma
    xs = origin_x + (np.arange(w) + 0.5) * resolution_m
    ys = origin_y + (np.arange(h) + 0.5) * resolution_m

    def paint(cx: float, cy: float, radius: float, fn) -> None:
        c0 = max(int((cx - radius - origin_x) / resolution_m), 0)
        c1 = min(int((cx + radius - origin_x) / resolution_m) + 1, w)
        r0 = max(int((cy - radius - origin_y) / resolution_m), 0)
        r1 = min(int((cy + radius - origin_y) / resolution_m) + 1, h)
        if c0 < c1 and r0 < r1:
            gx, gy = np.meshgrid(xs[c0:c1], ys[r0:r1])
            np.maximum(out[r0:r1, c0:c1], fn(gx, gy)[..., 0], out=out[r0:r1, c0:c1])

    for p in people[people[:, PMASK] > 0]:
        pp = prepare_people(np, p[None], params)
        sigma = 1.0 / math.sqrt(2.0 * min(pp["a_front"][0], pp["a_rear"][0], pp["a_side"][0]))
        paint(p[PX], p[PY], reach * sigma,
              lambda gx, gy, pp=pp: personal_space_prepared(np, gx, gy, pp))
    for g in groups[groups[:, GMASK] > 0]:
        gg = prepare_groups(np, g[None], params)
        paint(g[GX], g[GY], math.log(1.0 / cutoff) / gg["k"][0],
              lambda gx, gy, gg=gg: group_space_prepared(np, gx, gy, gg))
    return out


def in_field_of_view(person: PersonState, x: float, y: float, fov_rad: float) -> bool:
    """Whether the point (x, y) lies within the person's horizontal field of view (total angle)."""
    bearing = math.atan2(y - person.y, x - person.x)
    return abs(wrap_angle(bearing - person.yaw)) <= 0.5 * fov_rad

