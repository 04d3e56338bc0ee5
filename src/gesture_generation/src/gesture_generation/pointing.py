"""Pointing at a target: arm and head joint angles from the robot description's kinematics.

Both are the same small problem: choose a chain's joints, within their limits, so that a
direction fixed to the chain points at the target. For the head it is the x axis of the eyes
frame (REP-103: x looks forward); for the arm it is the line from the shoulder (the first arm
joint) to the hand. We minimise ``1 - cos(angle)`` plus a small pull toward a seed pose (the
library's own pointing pose), with bounded L-BFGS from a few starts. The target is in the base
frame (``base_footprint``), metres.

Example::

    head = aim_chain(model, "base_footprint", "sellion_link", target, "x_axis")
    arm = aim_chain(model, "base_footprint", "hand_right_link", target, "from_root_joint", seed)
    head.positions, head.error_rad
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize
from spring_common.robot_model import RobotModel

from gesture_generation.motions import Motion


@dataclass(frozen=True)
class Aim:
    """Joint positions (rad) of a chain aimed at a target, and the remaining angle to it (rad)."""

    positions: dict[str, float]
    error_rad: float


def chain_joints(model: RobotModel, root: str, tip: str) -> list[str]:
    """Movable joints from ``root`` to ``tip`` (``arm_right_1_joint`` ... for a hand link)."""
    return [j.name for j in model.chain(root, tip) if j.movable]


def _direction(
    model: RobotModel,
    root: str,
    tip: str,
    positions: Mapping[str, float],
    mode: str,
    target: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The aimed unit direction and the unit direction to the target, both in ``root``."""
    tip_pose = model.transform(root, tip, positions)
    if mode == "x_axis":
        origin, direction = tip_pose[:3, 3], tip_pose[:3, 0]
    else:
        first = next(j for j in model.chain(root, tip) if j.movable)
        origin = model.transform(root, first.parent, positions) @ first.origin()
        origin = origin[:3, 3]
        direction = tip_pose[:3, 3] - origin
    to_target = target - origin
    return (
        direction / np.linalg.norm(direction),
        to_target / max(float(np.linalg.norm(to_target)), 1e-9),
    )


def aim_chain(
    model: RobotModel,
    root: str,
    tip: str,
    target: np.ndarray,
    mode: str = "x_axis",
    seed: Mapping[str, float] | None = None,
    fixed: Mapping[str, float] | None = None,
    prior_weight: float = 0.01,
) -> Aim:
    """Joints of the chain ``root -> tip`` aiming ``tip`` at ``target`` (see the module text).

    ``mode``: ``"x_axis"`` (the tip frame's x axis) or ``"from_root_joint"`` (the line from the
    first movable joint to the tip). ``fixed`` joints keep their value (a wrist roll, say).
    """
    target = np.asarray(target, dtype=float)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise ValueError(f"target must be 3 finite coordinates (m), got {target!r}")
    fixed = dict(fixed or {})
    names = [n for n in chain_joints(model, root, tip) if n not in fixed]
    joints = [model.joint(n) for n in names]
    bounds = [(j.lower, j.upper) for j in joints]
    seed_q = np.array([j.clamp((seed or {}).get(j.name, 0.0)) for j in joints])

    def cost(q: np.ndarray) -> float:
        positions = {**fixed, **dict(zip(names, q, strict=True))}
        aimed, wanted = _direction(model, root, tip, positions, mode, target)
        return 1.0 - float(aimed @ wanted) + prior_weight * float(np.sum((q - seed_q) ** 2))

    starts = [
        seed_q,
        np.array([np.clip(0.0, lo, hi) for lo, hi in bounds]),
        np.array([0.5 * (lo + hi) for lo, hi in bounds]),
    ]
    best = min(
        (minimize(cost, s, method="L-BFGS-B", bounds=bounds) for s in starts), key=lambda r: r.fun
    )
    q = np.clip(best.x, [b[0] for b in bounds], [b[1] for b in bounds])
    positions = {**fixed, **dict(zip(names, q.tolist(), strict=True))}
    aimed, wanted = _direction(model, root, tip, positions, mode, target)
    return Aim(positions, float(np.arccos(np.clip(aimed @ wanted, -1.0, 1.0))))


def pointing_motion(
    base: Motion,
    pose: Mapping[str, float],
    model: RobotModel,
    hold_s: float,
    speed_radps: float,
) -> Motion:
    """``base`` with its pointing pose replaced: go to ``pose``, hold ``hold_s``, end as ``base``.

    Joints of ``base`` that ``pose`` does not set keep their values of ``base``'s held point
    (the point before the last). Timing of the return follows ``speed_radps``.
    """
    joints = tuple(dict.fromkeys([*base.joints, *pose]))
    held = dict(zip(base.joints, base.positions[max(len(base.times) - 2, 0)].tolist(), strict=True))
    final = base.final()
    aim = np.array([pose.get(j, held.get(j, final.get(j, 0.0))) for j in joints])
    end = np.array([final.get(j, aim[i]) for i, j in enumerate(joints)])
    vmax = np.array([min(speed_radps, model.joint(j).max_velocity) for j in joints])
    back_s = max(0.5, float(np.max(np.abs(end - aim) / vmax)))
    return Motion(
        name=base.name,
        joints=joints,
        times=np.array([0.0, hold_s, hold_s + back_s]),
        positions=np.vstack([aim, aim, end]),
        meta=base.meta,
    )


def aimed_motion(
    motion: Motion,
    model: RobotModel,
    base: str,
    eyes: str,
    hand: str,
    target: np.ndarray,
    hold_s: float,
    speed_radps: float,
) -> tuple[Motion, Aim, Aim]:
    """A pointing motion with its held pose aimed at ``target`` (in ``base``, m): the arm (the
    line from the shoulder to ``hand``) and the head (the x axis of ``eyes``); with the head's and
    the arm's aims (their ``error_rad``). The result is not validated here."""
    held = dict(
        zip(motion.joints, motion.positions[max(len(motion.times) - 2, 0)].tolist(), strict=True)
    )
    head = aim_chain(model, base, eyes, target, "x_axis", seed=held)
    arm = aim_chain(model, base, hand, target, "from_root_joint", seed=held)
    aimed = pointing_motion(motion, {**arm.positions, **head.positions}, model, hold_s, speed_radps)
    return aimed, head, arm
