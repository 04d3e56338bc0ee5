"""Motions in play_motion's format: parsing and validation against the robot description.

A motion is what PAL's play_motion reads under ``/play_motion/motions/<name>``::

    wave:
      joints: [arm_right_1_joint, arm_right_2_joint]
      points:
        - {time_from_start: 0.0, positions: [-0.2, 0.11]}
        - {time_from_start: 2.5, positions: [-0.2, 1.58]}
      meta: {name: Wave, usage: Entertainment, description: Wave the right hand}

ROS-free: callers pass the parameter dictionary (or a YAML file) and a
``spring_common.robot_model.RobotModel``. Every error names the motion, and where it applies the
joint and the point (1-based, as a person counts them in the YAML file).

Example::

    motions = load_motions_file("config/motions.yaml")
    validate_motion(motions["wave"], RobotModel.from_urdf(urdf))   # raises MotionError
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from spring_common.robot_model import RobotModel, RobotModelError


class MotionError(ValueError):
    """A motion is malformed or not playable on this robot."""


@dataclass(frozen=True)
class Motion:
    """A parsed motion: ``positions[k, j]`` is joint ``joints[j]`` at time ``times[k]`` (s, rad)."""

    name: str
    joints: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray | None = None  # (K, J) when every point gives velocities
    meta: Mapping[str, str] = field(default_factory=dict)

    @property
    def duration_s(self) -> float:
        return float(self.times[-1])

    def final(self) -> dict[str, float]:
        """The last point as ``{joint: position}``."""
        return dict(zip(self.joints, self.positions[-1].tolist(), strict=True))


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MotionError(f"{what}: {value!r} is not a number")
    if not math.isfinite(value):
        raise MotionError(f"{what}: {value} is not finite")
    return float(value)


def _numbers(values: Any, count: int, what: str) -> list[float]:
    if not isinstance(values, (list, tuple)):
        raise MotionError(f"{what}: {values!r} is not a list")
    if len(values) != count:
        raise MotionError(f"{what}: has {len(values)} values, the motion has {count} joints")
    return [_number(v, f"{what}[{i}]") for i, v in enumerate(values)]


def parse_motion(name: str, data: Any) -> Motion:
    """One motion from its parameter dictionary; raises ``MotionError`` naming what is wrong."""
    where = f"motion '{name}'"
    if not isinstance(data, Mapping):
        raise MotionError(f"{where}: expected a dictionary with joints and points, got {data!r}")
    for key in ("joints", "points"):
        if key not in data:
            raise MotionError(f"{where}: no '{key}'")
    joints = data["joints"]
    if (
        not isinstance(joints, (list, tuple))
        or not joints
        or not all(isinstance(j, str) and j for j in joints)
    ):
        raise MotionError(
            f"{where}: joints must be a non-empty list of joint names, got {joints!r}"
        )
    if len(set(joints)) != len(joints):
        dup = sorted({j for j in joints if joints.count(j) > 1})
        raise MotionError(f"{where}: joints listed twice: {', '.join(dup)}")
    points = data["points"]
    if not isinstance(points, (list, tuple)) or not points:
        raise MotionError(f"{where}: points must be a non-empty list")
    times, positions, velocities = [], [], []
    for k, point in enumerate(points, start=1):
        at = f"{where}, point {k}"
        if (
            not isinstance(point, Mapping)
            or "positions" not in point
            or "time_from_start" not in point
        ):
            raise MotionError(f"{at}: needs time_from_start and positions, got {point!r}")
        t = _number(point["time_from_start"], f"{at}: time_from_start")
        if t < 0:
            raise MotionError(f"{at}: time_from_start {t} is negative")
        if times and t <= times[-1]:
            raise MotionError(
                f"{at}: time_from_start {t} s is not after point {k - 1}'s {times[-1]} s"
            )
        times.append(t)
        positions.append(_numbers(point["positions"], len(joints), f"{at}: positions"))
        if "velocities" in point:
            velocities.append(_numbers(point["velocities"], len(joints), f"{at}: velocities"))
    meta = data.get("meta") or {}
    if not isinstance(meta, Mapping):
        raise MotionError(f"{where}: meta must be a dictionary (name, usage, description)")
    bad_meta = [k for k, v in meta.items() if not isinstance(v, (str, int, float))]
    if bad_meta:
        raise MotionError(f"{where}: meta {bad_meta[0]!r} has no text value (unquoted comma?)")
    return Motion(
        name=name,
        joints=tuple(joints),
        times=np.asarray(times),
        positions=np.asarray(positions),
        velocities=np.asarray(velocities) if len(velocities) == len(points) else None,
        meta={str(k): str(v) for k, v in meta.items()},
    )


def parse_motions(data: Any) -> dict[str, Motion]:
    """All motions of a ``motions`` dictionary (``/play_motion/motions``)."""
    if not isinstance(data, Mapping):
        raise MotionError(
            f"motions must be a dictionary of name -> motion, got {type(data).__name__}"
        )
    return {str(name): parse_motion(str(name), body) for name, body in data.items()}


def motions_of_document(doc: Any, source: str = "<string>") -> Mapping:
    """The motions dictionary of a YAML document: under ``play_motion/motions`` or ``motions``."""
    if isinstance(doc, Mapping) and isinstance(doc.get("play_motion"), Mapping):
        doc = doc["play_motion"]
    if not isinstance(doc, Mapping) or not isinstance(doc.get("motions"), Mapping):
        raise MotionError(f"{source}: no 'play_motion: motions:' (or 'motions:') dictionary")
    return doc["motions"]


def load_motions_file(path: str | Path) -> dict[str, Motion]:
    """Parse a play_motion YAML file (PAL's layout ``play_motion: {motions: {...}}``)."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise MotionError(f"{path}: cannot read motions: {err}") from err
    try:
        return parse_motions(motions_of_document(doc, str(path)))
    except MotionError as err:
        raise MotionError(f"{path.name}: {err}") from err


def validate_motion(motion: Motion, model: RobotModel, velocity_scale: float = 1.0) -> None:
    """Check joints, positions and segment velocities against the description's limits.

    The velocity of a segment is its mean, ``|q[k] - q[k-1]| / (t[k] - t[k-1])``, which must not
    exceed ``velocity_scale`` times the joint's limit. The approach to the first point is planned
    at play time from the robot's current state, so it is not checked here.
    """
    where = f"motion '{motion.name}'"
    for j, name in enumerate(motion.joints):
        try:
            joint = model.joint(name)
        except RobotModelError as err:
            raise MotionError(f"{where}: {err}") from None
        if not joint.movable:
            raise MotionError(f"{where}: joint '{name}' is a {joint.type} joint and cannot move")
        vmax = joint.max_velocity * velocity_scale
        for k in range(len(motion.times)):
            q = motion.positions[k, j]
            if not joint.within(q):
                raise MotionError(
                    f"{where}, joint '{name}', point {k + 1}: position {q:.4f} rad is outside the "
                    f"limits [{joint.lower:.4f}, {joint.upper:.4f}]"
                )
            if k == 0:
                continue
            dt = motion.times[k] - motion.times[k - 1]
            speed = abs(q - motion.positions[k - 1, j]) / dt
            if speed > vmax + 1e-9:
                raise MotionError(
                    f"{where}, joint '{name}', point {k + 1}: moving from point {k} needs "
                    f"{speed:.3f} rad/s, above the limit {vmax:.3f} rad/s"
                )
            if motion.velocities is not None and abs(motion.velocities[k, j]) > vmax + 1e-9:
                raise MotionError(
                    f"{where}, joint '{name}', point {k + 1}: velocity "
                    f"{motion.velocities[k, j]:.3f} rad/s is above the limit {vmax:.3f} rad/s"
                )


def validate_all(motions: Mapping[str, Motion], model: RobotModel) -> dict[str, str]:
    """Validate every motion: ``{name: error}`` of those that fail (empty when all pass)."""
    errors = {}
    for name, motion in motions.items():
        try:
            validate_motion(motion, model)
        except MotionError as err:
            errors[name] = str(err)
    return errors
