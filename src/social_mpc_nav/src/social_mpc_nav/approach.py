"""Approach pose for joining a person or a group (SPRING's four steps).

1. a circle around the target: the person (radius ``person_distance_m``) or the group's centre
   (the group's radius plus ``group_margin_m``);
2. only the part within the field of view of the person, or of every group member;
3. without the points where ``F_soc > lambda_trg`` (or too near an obstacle);
4. the centre of the remaining segment nearest to the robot, facing the target.

Example:
    >>> import math
    >>> from social_mpc_nav.social import PersonState, SocialParams
    >>> from social_mpc_nav.config import ApproachParams
    >>> person = PersonState(0.0, 0.0, 0.0)       # at the origin, facing +x
    >>> result = approach_pose(person, [person], [], (3.0, 0.5), ApproachParams(), SocialParams())
    >>> x, y, yaw = result.pose
    >>> round(math.hypot(x, y), 2), x > 0          # on the circle, in front of the person
    (1.1, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from social_mpc_nav.config import ApproachParams
from social_mpc_nav.social import (
    GroupState,
    PersonState,
    SocialParams,
    in_field_of_view,
    pack_groups,
    pack_people,
    social_cost,
)


@dataclass(frozen=True)
class ApproachResult:
    """``pose`` (x, y, yaw) or None, with the circle and the steps' masks (for tests and maps)."""

    pose: tuple[float, float, float] | None
    centre: tuple[float, float]
    radius_m: float
    points: np.ndarray  # (K, 2)
    in_view: np.ndarray  # (K,) bool
    valid: np.ndarray  # (K,) bool: in view, socially acceptable, clear of obstacles
    reason: str = ""


def approach_pose(
    target: PersonState | GroupState,
    members: Sequence[PersonState],
    groups: Sequence[GroupState],
    robot_xy: tuple[float, float],
    params: ApproachParams,
    social_params: SocialParams,
    others: Sequence[PersonState] = (),
    is_free: Callable[[float, float], bool] | None = None,
) -> ApproachResult:
    """The approach pose for ``target`` (a person, or a group with its ``members``).

    ``others``: the other people (their personal spaces count in step 3); ``groups``: every
    group (their spaces count); ``is_free(x, y)``: False where the robot cannot stand.
    """
    if isinstance(target, GroupState):
        centre = (target.cx, target.cy)
        radius = target.radius_m + params.group_margin_m
        viewers = list(members)
    else:
        centre = (target.x, target.y)
        radius = params.person_distance_m
        viewers = [target]
    angles = np.linspace(-math.pi, math.pi, params.samples, endpoint=False)
    pts = np.stack([centre[0] + radius * np.cos(angles), centre[1] + radius * np.sin(angles)], 1)
    in_view = np.array([all(in_field_of_view(v, x, y, params.fov_rad) for v in viewers)
                        for x, y in pts])
    everyone = list({p.id or str(i): p for i, p in enumerate([*members, *others])}.values())
    if isinstance(target, PersonState) and target not in everyone:
        everyone.append(target)
    f = social_cost(np, pts[:, 0], pts[:, 1], pack_people(everyone, max(len(everyone), 1),
                                                          social_params.sitting_scale),
                    pack_groups(list(groups), max(len(groups), 1),
                                social_params.group_sigma_scale), social_params)
    ok_social = f <= params.lambda_trg
    ok_free = np.array([is_free(x, y) for x, y in pts]) if is_free else np.ones(len(pts), bool)
    valid = in_view & ok_social & ok_free
    if not valid.any():
        why = ("no point of the approach circle is in the field of view" if not in_view.any() else
               "every point of the approach circle in view is inside someone's social space "
               f"(F_soc > {params.lambda_trg})" if not (in_view & ok_social).any() else
               "every acceptable point of the approach circle is blocked by obstacles")
        return ApproachResult(None, centre, radius, pts, in_view, valid, why)
    best_seg, best_d = None, math.inf
    for seg in _segments(valid):
        d = float(np.min(np.hypot(pts[seg, 0] - robot_xy[0], pts[seg, 1] - robot_xy[1])))
        if d < best_d:
            best_seg, best_d = seg, d
    if len(best_seg) == len(pts):  # the whole circle is acceptable: the point nearest the robot
        mid = int(np.argmin(np.hypot(pts[:, 0] - robot_xy[0], pts[:, 1] - robot_xy[1])))
    else:
        mid = best_seg[len(best_seg) // 2]
    x, y = pts[mid]
    yaw = math.atan2(centre[1] - y, centre[0] - x)
    return ApproachResult((float(x), float(y), yaw), centre, radius, pts, in_view, valid)


def _segments(valid: np.ndarray) -> list[list[int]]:
    """Runs of consecutive True indices on a circular array."""
    n = len(valid)
    if valid.all():
        return [list(range(n))]
    start = int(np.argmin(valid))  # a False index: runs never wrap past it
    out, run = [], []
    for k in range(1, n + 1):
        i = (start + k) % n
        if valid[i]:
            run.append(i)
        elif run:
            out.append(run)
            run = []
    if run:
        out.append(run)
    return out
