"""The nodes' parameters (``config/look_at.yaml``, ``gaze_manager.yaml``,
``conversation_gaze.yaml``), read once into frozen dataclasses that validate; a bad value raises
``ValueError`` naming the parameter."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from spring_common.people import FaceHeights

from gaze_control.control import ControllerConfig, PidGains
from gaze_control.conversation import ConversationGazeConfig
from gaze_control.manager import ManagerConfig
from gaze_control.targets import GROUP_POLICIES
from gaze_control.task import TaskConfig


def _check_keys(params: Mapping[str, Any], allowed: set[str], where: str) -> None:
    unknown = set(params) - allowed
    if unknown:
        raise ValueError(f"{where}: unknown parameter(s) {sorted(unknown)}; "
                         f"known: {sorted(allowed)}")


def _build(cls: type, params: Mapping[str, Any] | None, where: str) -> Any:
    """``cls(**params)`` for a flat dataclass of numbers, with readable errors."""
    params = dict(params or {})
    if not isinstance(params, dict):
        raise ValueError(f"{where}: expected a mapping, got {params!r}")
    names = {f.name for f in fields(cls)}
    _check_keys(params, names, where)
    converted = {}
    for f in fields(cls):
        if f.name not in params:
            continue
        value = params[f.name]
        try:
            converted[f.name] = int(value) if f.type in ("int", int) else float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{where}.{f.name}: {value!r} is not a number") from None
    try:
        return cls(**converted)
    except ValueError as err:
        raise ValueError(f"{where}: {err}") from None


def _controller(params: Mapping[str, Any], where: str) -> ControllerConfig:
    pid = dict(params.get("pid") or {})
    _check_keys(pid, {"pan", "tilt"}, f"{where}.pid")
    flat = {k: params[k] for k in ("velocity_scale", "horizon_s", "feedforward",
                                   "behind_margin_rad") if k in params}
    base = _build(ControllerConfig, flat, where)
    return ControllerConfig(
        pan=_build(PidGains, pid.get("pan"), f"{where}.pid.pan"),
        tilt=_build(PidGains, pid.get("tilt"), f"{where}.pid.tilt"),
        velocity_scale=base.velocity_scale, horizon_s=base.horizon_s,
        feedforward=base.feedforward, behind_margin_rad=base.behind_margin_rad,
    )


def _positive(value: Any, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: {value!r} is not a number") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name}: {value!r} must be a finite number > 0")
    return v


_CONTROLLER_KEYS = {"pid", "velocity_scale", "horizon_s", "feedforward", "behind_margin_rad"}


@dataclass(frozen=True)
class LookAtServerConfig:
    """Parameters of the /behaviour/look_at server (see config/look_at.yaml for units, defaults)."""

    rate_hz: float = 20.0
    controller: ControllerConfig = ControllerConfig()
    task: TaskConfig = TaskConfig()
    face_height: FaceHeights = FaceHeights()
    group_policy: str = "center"
    frame_wait_s: float = 0.5
    joint_state_timeout_s: float = 0.5
    joint_state_wait_s: float = 2.0
    drive_eyes: bool = True
    person_memory_s: float = 3.0
    group_memory_s: float = 10.0

    @classmethod
    def from_params(cls, params: Mapping[str, Any] | None) -> LookAtServerConfig:
        p = dict(params or {})
        where = "look_at_server"
        task_keys = {f.name for f in fields(TaskConfig)}
        _check_keys(p, _CONTROLLER_KEYS | task_keys | {
            "rate_hz", "face_height", "group_policy", "frame_wait_s", "joint_state_timeout_s",
            "joint_state_wait_s", "drive_eyes", "person_memory_s", "group_memory_s"}, where)
        policy = str(p.get("group_policy", "center"))
        if policy not in GROUP_POLICIES:
            raise ValueError(f"{where}.group_policy: {policy!r} is not one of "
                             f"{', '.join(GROUP_POLICIES)}")
        drive_eyes = p.get("drive_eyes", True)
        if not isinstance(drive_eyes, bool):
            raise ValueError(f"{where}.drive_eyes: {drive_eyes!r} must be true or false")
        memories = {}
        for name, default in (("person_memory_s", 3.0), ("group_memory_s", 10.0)):
            memory = memories[name] = p.get(name, default)
            if not isinstance(memory, (int, float)) or isinstance(memory, bool) or not (
                    math.isfinite(memory) and memory >= 0.0):
                raise ValueError(f"{where}.{name}: {memory!r} must be a finite number >= 0 "
                                 "(0 = no memory)")
        return cls(
            rate_hz=_positive(p.get("rate_hz", 20.0), f"{where}.rate_hz"),
            controller=_controller(p, where),
            task=_build(TaskConfig, {k: p[k] for k in task_keys if k in p}, where),
            face_height=_build(FaceHeights, p.get("face_height"), f"{where}.face_height"),
            group_policy=policy,
            frame_wait_s=_positive(p.get("frame_wait_s", 0.5), f"{where}.frame_wait_s"),
            joint_state_timeout_s=_positive(p.get("joint_state_timeout_s", 0.5),
                                            f"{where}.joint_state_timeout_s"),
            joint_state_wait_s=_positive(p.get("joint_state_wait_s", 2.0),
                                         f"{where}.joint_state_wait_s"),
            drive_eyes=drive_eyes,
            person_memory_s=float(memories["person_memory_s"]),
            group_memory_s=float(memories["group_memory_s"]),
        )


@dataclass(frozen=True)
class GazeManagerNodeConfig:
    """Parameters of the gaze manager (see config/gaze_manager.yaml for units and defaults)."""

    rate_hz: float = 20.0
    controller: ControllerConfig = ControllerConfig()
    manager: ManagerConfig = ManagerConfig()
    joint_state_timeout_s: float = 0.5
    gaze_timeout_s: float = 1.0

    @classmethod
    def from_params(cls, params: Mapping[str, Any] | None) -> GazeManagerNodeConfig:
        p = dict(params or {})
        where = "gaze_manager"
        manager_keys = {f.name for f in fields(ManagerConfig)}
        _check_keys(p, _CONTROLLER_KEYS | manager_keys | {
            "rate_hz", "joint_state_timeout_s", "gaze_timeout_s"}, where)
        return cls(
            rate_hz=_positive(p.get("rate_hz", 20.0), f"{where}.rate_hz"),
            controller=_controller(p, where),
            manager=_build(ManagerConfig, {k: p[k] for k in manager_keys if k in p}, where),
            joint_state_timeout_s=_positive(p.get("joint_state_timeout_s", 0.5),
                                            f"{where}.joint_state_timeout_s"),
            gaze_timeout_s=_positive(p.get("gaze_timeout_s", 1.0), f"{where}.gaze_timeout_s"),
        )


@dataclass(frozen=True)
class ConversationGazeNodeConfig:
    """Parameters of the conversation gaze node (see config/conversation_gaze.yaml)."""

    enabled: bool = False
    rate_hz: float = 10.0
    place_height_m: float = 1.0
    addressee_memory_s: float = 10.0
    planner: ConversationGazeConfig = ConversationGazeConfig()

    @classmethod
    def from_params(cls, params: Mapping[str, Any] | None) -> ConversationGazeNodeConfig:
        p = dict(params or {})
        where = "conversation_gaze"
        _check_keys(
            p, {"enabled", "rate_hz", "place_height_m", "addressee_memory_s", "planner"}, where
        )
        enabled = p.get("enabled", False)
        if not isinstance(enabled, bool):
            raise ValueError(f"{where}.enabled: {enabled!r} must be true or false")
        planner = p.get("planner") or {}
        if not isinstance(planner, Mapping):
            raise ValueError(f"{where}.planner: expected a mapping, got {planner!r}")
        return cls(
            enabled=enabled,
            rate_hz=_positive(p.get("rate_hz", 10.0), f"{where}.rate_hz"),
            place_height_m=_positive(p.get("place_height_m", 1.0), f"{where}.place_height_m"),
            addressee_memory_s=_positive(
                p.get("addressee_memory_s", 10.0), f"{where}.addressee_memory_s"
            ),
            planner=ConversationGazeConfig.from_params(planner),
        )
