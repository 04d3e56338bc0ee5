"""The robot's constants, read from the robot description and the base configuration.

Every node reads joint limits, wheel geometry, base radius and frame names from here, so that
the URDF (``spring_bringup/urdf/ari.urdf``) and ``spring_bringup/config/robot/*.yaml`` stay the
single source of truth. ROS-free: callers pass the URDF text and parameter dictionaries.

Example::

    model = RobotModel.from_urdf(rospy.get_param("/robot_description"))
    model.joint("head_1_joint").clamp(2.0)   # -> 1.309 (75 deg)
    model.wheel_radius_m, model.wheel_separation_m
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields

import numpy as np


class RobotModelError(ValueError):
    """The robot description or a robot configuration is malformed or lacks something needed."""


@dataclass(frozen=True)
class Joint:
    """One joint of the description. Angles in rad, velocities in rad/s (m, m/s if prismatic)."""

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float = -math.inf
    upper: float = math.inf
    max_velocity: float = math.inf

    @property
    def movable(self) -> bool:
        return self.type in ("revolute", "continuous", "prismatic")

    def clamp(self, position: float) -> float:
        """The nearest position within the joint's limits."""
        return min(max(position, self.lower), self.upper)

    def within(self, position: float, tolerance: float = 1e-6) -> bool:
        return self.lower - tolerance <= position <= self.upper + tolerance

    def origin(self) -> np.ndarray:
        """4x4 transform from the parent link to the joint frame at zero position (a copy of
        the one computed once: chains are evaluated at every simulation step)."""
        return self._origin.copy()

    @functools.cached_property
    def _origin(self) -> np.ndarray:
        return _transform(self.xyz, self.rpy)

    def motion(self, position: float) -> np.ndarray:
        """4x4 transform of the joint's own motion at ``position``."""
        if self.type in ("revolute", "continuous"):
            return _axis_angle(np.asarray(self.axis), position)
        if self.type == "prismatic":
            out = np.eye(4)
            out[:3, 3] = np.asarray(self.axis) * position
            return out
        return np.eye(4)


@dataclass(frozen=True)
class RobotModel:
    """Joints and links of a URDF, with the geometry the nodes need."""

    name: str
    joints: Mapping[str, Joint]
    link_geometry: Mapping[str, Mapping[str, float]] = field(default_factory=dict)

    @classmethod
    def from_urdf(cls, xml: str) -> RobotModel:
        """Parse a URDF string (plain XML; no xacro)."""
        try:
            root = ET.fromstring(xml)
        except ET.ParseError as err:
            raise RobotModelError(f"robot description is not valid XML: {err}") from err
        if root.tag != "robot":
            raise RobotModelError(f"robot description root is <{root.tag}>, expected <robot>")
        joints = {}
        for element in root.findall("joint"):
            joint = _parse_joint(element)
            joints[joint.name] = joint
        geometry = {}
        for element in root.findall("link"):
            shape = element.find("collision/geometry/*")
            if shape is not None:
                geometry[element.get("name")] = {
                    "shape": shape.tag,
                    **{k: float(v) for k, v in shape.attrib.items() if k in ("radius", "length")},
                }
        return cls(name=root.get("name", ""), joints=joints, link_geometry=geometry)

    def joint(self, name: str) -> Joint:
        try:
            return self.joints[name]
        except KeyError:
            known = ", ".join(sorted(n for n, j in self.joints.items() if j.movable))
            raise RobotModelError(f"unknown joint '{name}'; movable joints: {known}") from None

    @property
    def movable_joints(self) -> list[str]:
        return [name for name, joint in self.joints.items() if joint.movable]

    def joints_of_group(self, prefix: str) -> list[str]:
        """Movable joints whose name starts with ``prefix`` (``arm_left_``, ``head_``), sorted."""
        return sorted(n for n in self.movable_joints if n.startswith(prefix))

    @property
    def wheel_radius_m(self) -> float:
        return self._cylinder(self.joint("wheel_left_joint").child, "radius")

    @property
    def wheel_separation_m(self) -> float:
        left = np.asarray(self.joint("wheel_left_joint").xyz)
        right = np.asarray(self.joint("wheel_right_joint").xyz)
        return float(np.linalg.norm(left - right))

    @property
    def base_radius_m(self) -> float:
        return self._cylinder("base_link", "radius")

    def _cylinder(self, link: str, key: str) -> float:
        try:
            return float(self.link_geometry[link][key])
        except KeyError:
            raise RobotModelError(f"link '{link}' has no collision cylinder {key}") from None

    def chain(self, root_link: str, tip_link: str) -> list[Joint]:
        """Joints from ``root_link`` down to ``tip_link``, in order."""
        by_child = {j.child: j for j in self.joints.values()}
        out = []
        link = tip_link
        while link != root_link:
            if link not in by_child:
                raise RobotModelError(f"link '{tip_link}' is not below '{root_link}'")
            joint = by_child[link]
            out.append(joint)
            link = joint.parent
        return out[::-1]

    def transform(
        self, root_link: str, tip_link: str, positions: Mapping[str, float] | None = None
    ) -> np.ndarray:
        """4x4 pose of ``tip_link`` in ``root_link`` for the given joint positions (0 if absent)."""
        positions = positions or {}
        out = np.eye(4)
        for joint in self.chain(root_link, tip_link):
            out = out @ joint.origin() @ joint.motion(positions.get(joint.name, 0.0))
        return out


@dataclass(frozen=True)
class BaseLimits:
    """Velocity and acceleration limits of the diff-drive base (m/s, rad/s, m/s^2, rad/s^2, s)."""

    max_linear_mps: float
    min_linear_mps: float
    max_linear_accel_mps2: float
    max_angular_radps: float
    max_angular_accel_radps2: float
    cmd_timeout_s: float

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value):
                raise RobotModelError(f"base limit {f.name}={value} must be finite")
        if self.min_linear_mps > 0 or self.max_linear_mps <= 0:
            raise RobotModelError(
                f"base limits need min_linear_mps <= 0 < max_linear_mps, got "
                f"{self.min_linear_mps}, {self.max_linear_mps}"
            )
        for name in ("max_linear_accel_mps2", "max_angular_radps",
                     "max_angular_accel_radps2", "cmd_timeout_s"):
            if getattr(self, name) <= 0:
                raise RobotModelError(f"base limit {name}={getattr(self, name)} must be > 0")

    @classmethod
    def from_params(cls, params: Mapping) -> BaseLimits:
        """From the ``/mobile_base_controller`` parameters (``config/robot/base.yaml``)."""
        try:
            return cls(
                max_linear_mps=float(params["linear"]["x"]["max_velocity"]),
                min_linear_mps=float(params["linear"]["x"]["min_velocity"]),
                max_linear_accel_mps2=float(params["linear"]["x"]["max_acceleration"]),
                max_angular_radps=float(params["angular"]["z"]["max_velocity"]),
                max_angular_accel_radps2=float(params["angular"]["z"]["max_acceleration"]),
                cmd_timeout_s=float(params["cmd_vel_timeout"]),
            )
        except (KeyError, TypeError) as err:
            raise RobotModelError(
                f"/mobile_base_controller parameters lack {err}; "
                "see spring_bringup/config/robot/base.yaml"
            ) from err

    @property
    def stop_time_s(self) -> float:
        """The longest the base takes to stand still after its last command: no command for
        ``cmd_timeout_s``, then its target drops to zero, reached at its deceleration."""
        return self.cmd_timeout_s + max(self.max_linear_mps / self.max_linear_accel_mps2,
                                        self.max_angular_radps / self.max_angular_accel_radps2)

    def clamp(self, linear_mps: float, angular_radps: float) -> tuple[float, float]:
        """Velocities clamped to the limits."""
        return (
            min(max(linear_mps, self.min_linear_mps), self.max_linear_mps),
            min(max(angular_radps, -self.max_angular_radps), self.max_angular_radps),
        )


@dataclass(frozen=True)
class Frames:
    """TF frame names (``config/robot/frames.yaml``, parameters ``/robot/frames/*``)."""

    map: str = "map"
    odom: str = "odom"
    base: str = "base_footprint"
    head_pan: str = "head_1_link"
    head_tilt: str = "head_2_link"
    camera: str = "head_front_camera_link"
    camera_optical: str = "head_front_camera_color_optical_frame"
    eyes: str = "sellion_link"
    gaze_target: str = "current_gaze_target"

    @classmethod
    def from_params(cls, params: Mapping | None) -> Frames:
        params = dict(params or {})
        unknown = set(params) - {f.name for f in fields(cls)}
        if unknown:
            raise RobotModelError(
                f"unknown frame names {sorted(unknown)}; known: {[f.name for f in fields(cls)]}"
            )
        for key, value in params.items():
            if not isinstance(value, str) or not value:
                raise RobotModelError(f"frame '{key}' must be a non-empty string, got {value!r}")
        return cls(**params)


@dataclass(frozen=True)
class TrajectoryController:
    """A joint trajectory controller of ``config/robot/controllers.yaml`` (``/robot/controllers``):
    it takes trajectories on ``/<name>/command`` for the robot description's movable joints whose
    names start with ``joints`` and moves the ``/robot/ownership`` part ``part``."""

    joints: str
    part: str


DEFAULT_CONTROLLERS = {  # config/robot/controllers.yaml, for nodes started without robot.launch
    "head_controller": TrajectoryController("head_", "head"),
    "arm_left_controller": TrajectoryController("arm_left_", "arm_left"),
    "arm_right_controller": TrajectoryController("arm_right_", "arm_right"),
}


def controllers_from_params(params: Mapping | None) -> dict[str, TrajectoryController]:
    """The controllers of ``/robot/controllers`` (``{name: {joints, part}}``), checked; the
    defaults where it is empty or missing."""
    from spring_common.ownership import PARTS  # noqa: PLC0415 - ownership is not the model's

    if not params:
        return dict(DEFAULT_CONTROLLERS)
    where = "controllers (/robot/controllers or controllers.yaml)"
    if not isinstance(params, Mapping):
        raise RobotModelError(f"{where}: {params!r} must map controller names to "
                              "{joints: <prefix>, part: <part>}")
    controllers = {}
    for name, entry in params.items():
        if not isinstance(entry, Mapping) or set(entry) != {"joints", "part"}:
            raise RobotModelError(f"{where}: '{name}' must set exactly joints and part, "
                                  f"got {entry!r}")
        if not isinstance(entry["joints"], str) or not entry["joints"]:
            raise RobotModelError(f"{where}: '{name}'.joints {entry['joints']!r} must be a "
                                  "joint-name prefix such as 'head_'")
        if entry["part"] not in PARTS:
            raise RobotModelError(f"{where}: '{name}'.part {entry['part']!r} is not a part; "
                                  f"parts: {', '.join(PARTS)}")
        controllers[str(name)] = TrajectoryController(entry["joints"], entry["part"])
    return controllers


def _floats(text: str | None, default: Sequence[float], what: str) -> tuple[float, ...]:
    if text is None:
        return tuple(default)
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError:
        raise RobotModelError(f"{what}: '{text}' is not a list of numbers") from None
    if len(values) != len(default):
        raise RobotModelError(f"{what}: '{text}' needs {len(default)} numbers")
    return values


def _parse_joint(element: ET.Element) -> Joint:
    name = element.get("name")
    typ = element.get("type")
    parent, child = element.find("parent"), element.find("child")
    if not name or not typ or parent is None or child is None:
        raise RobotModelError(f"joint '{name}' needs a name, a type, a parent and a child")
    origin = element.find("origin")
    attr = origin.get if origin is not None else (lambda _key: None)
    xyz = _floats(attr("xyz"), (0, 0, 0), f"{name} origin xyz")
    rpy = _floats(attr("rpy"), (0, 0, 0), f"{name} origin rpy")
    axis_el = element.find("axis")
    axis = _floats(axis_el.get("xyz") if axis_el is not None else None, (1, 0, 0), f"{name} axis")
    limit = element.find("limit")
    lower, upper, velocity = -math.inf, math.inf, math.inf
    if limit is not None:
        velocity = float(limit.get("velocity", math.inf))
        if typ != "continuous":
            lower = float(limit.get("lower", 0.0))
            upper = float(limit.get("upper", 0.0))
    elif typ in ("revolute", "prismatic"):
        raise RobotModelError(f"joint '{name}' of type {typ} needs a <limit>")
    if lower > upper:
        raise RobotModelError(f"joint '{name}': lower limit {lower} > upper limit {upper}")
    return Joint(name, typ, parent.get("link"), child.get("link"), xyz, rpy, axis,
                 lower, upper, velocity)


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    x, y, z = axis
    c, s, t = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    out = np.eye(4)
    out[:3, :3] = [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
    return out


def _transform(xyz: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    roll, pitch, yaw = rpy
    rx = _axis_angle(np.array([1.0, 0, 0]), roll)
    ry = _axis_angle(np.array([0, 1.0, 0]), pitch)
    rz = _axis_angle(np.array([0, 0, 1.0]), yaw)
    out = rz @ ry @ rx
    out[:3, 3] = xyz
    return out
