"""Target to pan/tilt geometry of the head, on the kinematic chain of the robot description.

The chain root (``base_footprint``) -> pan joint -> tilt joint -> gaze link (``sellion_link``,
between the eyes) is read from the URDF through :class:`spring_common.robot_model.RobotModel`,
so offsets, axes and limits are never literals. A target point ``p`` (in the root frame) is
looked at when the gaze link's x axis points at it. Its direction seen from the gaze link
gives the *gaze error*::

    yaw_err   = atan2(p_y, p_x)                 (positive: target to the left)
    pitch_err = atan2(-p_z, hypot(p_x, p_y))    (positive: target below)

:meth:`HeadKinematics.solve` finds the joint angles that zero it by Newton steps on a numerical
Jacobian (the eyes sit ahead of and above the tilt axis, so there is no closed form worth having),
which also makes the joint axes' sign conventions irrelevant.

Example::

    head = HeadKinematics(RobotModel.from_urdf(urdf))
    pan, tilt = head.solve([1.0, 1.0, 1.4])       # ideal angles, maybe beyond the limits
    head.clamp(pan, tilt)                          # the best reachable pose
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from spring_common.people import wrap_angle  # noqa: F401 - also this module's API
from spring_common.robot_model import Joint, RobotModel, RobotModelError


class GazeGeometryError(ValueError):
    """A target cannot be looked at (too close to the eyes, not finite)."""



def direction_angles(p: Sequence[float]) -> tuple[float, float]:
    """(yaw, pitch) of a point seen along the x axis of its frame; pitch positive below (rad)."""
    x, y, z = float(p[0]), float(p[1]), float(p[2])
    return math.atan2(y, x), math.atan2(-z, math.hypot(x, y))


@dataclass(frozen=True)
class HeadAngles:
    """Joint angles of the head (rad)."""

    pan: float
    tilt: float


class HeadKinematics:
    """Pan/tilt head of a robot description: gaze pose, gaze error, inverse solution, limits.

    Args:
        model: the robot description.
        root_link: frame targets are given in (the robot base, fixed to the torso).
        gaze_link: frame whose x axis should point at the target (the eyes).
        pan_joint, tilt_joint: the two head joints, both on the chain root -> gaze_link.
        min_distance_m: targets closer than this to the gaze link raise GazeGeometryError.
    """

    def __init__(
        self,
        model: RobotModel,
        root_link: str = "base_footprint",
        gaze_link: str = "sellion_link",
        pan_joint: str = "head_1_joint",
        tilt_joint: str = "head_2_joint",
        min_distance_m: float = 0.15,
    ) -> None:
        self.model = model
        self.root_link = root_link
        self.gaze_link = gaze_link
        self.pan: Joint = model.joint(pan_joint)
        self.tilt: Joint = model.joint(tilt_joint)
        chain = [j.name for j in model.chain(root_link, gaze_link)]
        for joint in (self.pan, self.tilt):
            if joint.name not in chain:
                raise RobotModelError(
                    f"joint '{joint.name}' is not on the chain {root_link} -> {gaze_link}: {chain}"
                )
        if chain.index(self.pan.name) > chain.index(self.tilt.name):
            raise RobotModelError(f"pan joint '{self.pan.name}' must come before the tilt joint")
        self.min_distance_m = min_distance_m

    @classmethod
    def from_links(cls, model: RobotModel, root_link: str, pan_link: str, tilt_link: str,
                   gaze_link: str, min_distance_m: float = 0.15) -> HeadKinematics:
        """The head whose pan and tilt joints move ``pan_link`` and ``tilt_link`` (the frame
        names of ``/robot/frames``), so that no joint name is written in the nodes."""
        by_child = {j.child: j.name for j in model.joints.values()}
        for link in (pan_link, tilt_link):
            if link not in by_child:
                raise RobotModelError(f"no joint of the description moves link '{link}'")
        return cls(model, root_link, gaze_link, by_child[pan_link], by_child[tilt_link],
                   min_distance_m)

    def gaze_pose(self, pan: float, tilt: float) -> np.ndarray:
        """4x4 pose of the gaze link in the root frame."""
        return self.model.transform(
            self.root_link, self.gaze_link, {self.pan.name: pan, self.tilt.name: tilt}
        )

    def to_gaze_frame(self, point: Sequence[float], pan: float, tilt: float) -> np.ndarray:
        """A root-frame point expressed in the gaze link's frame."""
        pose = self.gaze_pose(pan, tilt)
        rot, trans = pose[:3, :3], pose[:3, 3]
        return rot.T @ (np.asarray(point, dtype=float) - trans)

    def gaze_error(self, point: Sequence[float], pan: float, tilt: float) -> tuple[float, float]:
        """(yaw, pitch) of the target seen from the eyes at these joint angles (rad)."""
        return direction_angles(self.to_gaze_frame(point, pan, tilt))

    def solve(
        self, point: Sequence[float], start: HeadAngles | None = None, iterations: int = 20
    ) -> HeadAngles:
        """Joint angles that point the gaze at ``point`` (root frame), ignoring the limits.

        Pan is wrapped into [-pi, pi); a target behind the robot gives |pan| > the limit, and the
        caller decides (see :meth:`clamp`). Raises GazeGeometryError for a non-finite point, one
        too close to the eyes, or one the iteration cannot reach (e.g. straight above).
        """
        p = np.asarray(point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise GazeGeometryError(f"target point {point!r} is not three finite numbers")
        q = np.array([start.pan, start.tilt] if start else [0.0, 0.0], dtype=float)
        # a good first guess: the direction from the pan axis, so Newton starts near the answer
        if start is None:
            origin = self.model.transform(self.root_link, self.pan.child)[:3, 3]
            q[0], q[1] = direction_angles(p - origin)
        eps = 1e-6
        for _ in range(iterations):
            if np.linalg.norm(self.to_gaze_frame(p, *q)) < self.min_distance_m:
                raise GazeGeometryError(
                    f"target {np.round(p, 3).tolist()} is closer than {self.min_distance_m} m to "
                    f"the eyes ({self.gaze_link})"
                )
            err = np.array(self.gaze_error(p, *q))
            if np.max(np.abs(err)) < 1e-9:
                break
            jac = np.empty((2, 2))
            for k in range(2):
                dq = q.copy()
                dq[k] += eps
                jac[:, k] = (np.array(self.gaze_error(p, *dq)) - err) / eps
            try:
                step = np.linalg.solve(jac, err)
            except np.linalg.LinAlgError:
                raise GazeGeometryError(f"target {p.tolist()} is in a singular direction") from None
            q -= np.clip(step, -0.5, 0.5)
        err = np.array(self.gaze_error(p, *q))
        if np.max(np.abs(err)) > 1e-4:
            raise GazeGeometryError(f"no head pose points at {np.round(p, 3).tolist()}")
        return HeadAngles(wrap_angle(float(q[0])), float(q[1]))

    def clamp(self, pan: float, tilt: float) -> HeadAngles:
        """The reachable pose nearest to the ideal one (each joint within its limits)."""
        return HeadAngles(self.pan.clamp(pan), self.tilt.clamp(tilt))

    def within_limits(self, pan: float, tilt: float, tolerance: float = 1e-6) -> bool:
        return self.pan.within(pan, tolerance) and self.tilt.within(tilt, tolerance)
