"""Retargeting Yoon's direction vectors to ARI's arms and head.

The generator's pose is 9 unit bone directions of a human upper body (``skeleton``: x the
speaker's left, y down, z toward the listener). ARI speaks, so the speaker's frame is the robot's:
REP-103's base frame has x forward (toward the listener), y left, z up, and a Yoon vector
``(x, y, z)`` is ``(z, x, -y)`` there.

Per arm, the first four movable joints of the URDF chain from ``root`` to the hand (ARI: shoulder
pitch, abduction and roll, elbow) are chosen so that the robot's upper arm (shoulder joint to
elbow joint) and forearm (elbow joint to hand) point as the human's do:

    q_t = argmin_q |u(q) - u*_t|^2 + |f(q) - f*_t|^2 + w |q - q_{t-1}|^2,   lower <= q <= upper

by the URDF's forward kinematics (``spring_common.robot_model``): among the 32 nearest points of a
grid over the joints' ranges, the one nearest the previous frame's joints by the cost above (so
that equivalent solutions do not alternate), then damped Gauss-Newton steps projected on the
limits. The wrist roll is not moved. The head's pan and tilt come from the face direction
(neck-to-nose minus nose-to-head-top). Then every joint is smoothed (a Gaussian over
``smooth_frames``), clipped to the position limits, and its speed capped at ``velocity_scale`` of
the URDF's velocity limit (each step clamped: a step toward a point within an interval stays in
it). Limits and
kinematics come only from the robot description.

Example::

    model = RobotModel.from_urdf(open("ari.urdf").read())
    traj = Retargeter(model).retarget(poses)        # poses (T, 27) at 15 fps
    traj.joints, traj.times_s, traj.positions       # (T,), (T, 10)
    motion = traj.to_motion("co_speech")            # for the gesture server's player
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.ndimage import gaussian_filter1d
from spring_common.robot_model import Joint, RobotModel

from gesture_generation.motions import Motion

from .skeleton import FPS, HEAD, L_FORE, L_UPPER, N_BONES, NECK, POSE_DIM, R_FORE, R_UPPER

N_ARM_JOINTS = 4  # shoulder pitch, abduction, roll and elbow of ARI's arm chains
CANDIDATES = 32  # grid points per frame among which the continuity term chooses


@dataclass(frozen=True)
class RetargetConfig:
    """Where the chains are and how the motion is shaped.

    root: the base link; arms: tip link per side (the hand); head_tip: a link below both head
    joints; fps: the poses' rate (Hz); smooth_frames: Gaussian sigma (frames, 0 = none);
    velocity_scale: fraction of each joint's URDF velocity limit used (0..1]; grid: grid points
    per arm joint; continuity: weight w of the pull toward the previous frame (1/rad^2);
    head_gain: scale of the head's pan and tilt (0 keeps the head still).
    """

    root: str = "base_footprint"
    arms: tuple[tuple[str, str], ...] = (("right", "hand_right_link"), ("left", "hand_left_link"))
    head_tip: str = "sellion_link"
    fps: float = FPS
    smooth_frames: float = 1.0
    velocity_scale: float = 0.8
    grid: int = 12
    continuity: float = 0.02
    head_gain: float = 1.0

    def __post_init__(self) -> None:
        checks = {
            "fps": self.fps > 0,
            "smooth_frames": self.smooth_frames >= 0,
            "velocity_scale": 0 < self.velocity_scale <= 1,
            "grid": self.grid >= 2,
            "continuity": self.continuity >= 0,
            "head_gain": self.head_gain >= 0,
        }
        for name, ok in checks.items():
            if not ok or not np.isfinite(float(getattr(self, name))):
                raise ValueError(f"retarget {name}={getattr(self, name)!r} is out of range")


@dataclass(frozen=True)
class Trajectory:
    """Joint positions (rad) at times (s) from the first frame."""

    joints: tuple[str, ...]
    times_s: np.ndarray
    positions: np.ndarray = field(repr=False)

    def to_motion(self, name: str) -> Motion:
        """The trajectory as a play_motion motion (first point at 0: the player's approach)."""
        return Motion(name, self.joints, self.times_s.copy(), self.positions.copy())

    def to_param(self) -> dict:
        """The motion as the parameter server holds one (``/play_motion/motions/<name>``)."""
        return {
            "joints": list(self.joints),
            "points": [
                {"time_from_start": float(t), "positions": [float(x) for x in p]}
                for t, p in zip(self.times_s, self.positions, strict=True)
            ],
            "meta": {"name": "co-speech", "usage": "co_speech", "description": "generated"},
        }


def yoon_to_base(v: np.ndarray) -> np.ndarray:
    """Yoon's axes (x left, y down, z forward) -> REP-103 base axes (x forward, y left, z up)."""
    return np.stack([v[..., 2], v[..., 0], -v[..., 1]], axis=-1)


def _rotations(axis: tuple[float, float, float], q: np.ndarray) -> np.ndarray:
    """(N, 4, 4) rotations about ``axis`` by angles ``q`` (N,) (Rodrigues)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    s, c = np.sin(q)[:, None, None], np.cos(q)[:, None, None]
    out = np.tile(np.eye(4), (len(q), 1, 1))
    out[:, :3, :3] = np.eye(3) + s * kx + (1 - c) * (kx @ kx)
    return out


class ArmChain:
    """Batched forward kinematics of one arm: upper-arm and forearm unit directions."""

    def __init__(self, model: RobotModel, root: str, tip: str) -> None:
        self.chain: list[Joint] = model.chain(root, tip)
        movable = [j for j in self.chain if j.movable]
        if len(movable) < N_ARM_JOINTS:
            raise ValueError(f"chain {root} -> {tip} has {len(movable)} movable joints, need 4")
        self.joints = movable[:N_ARM_JOINTS]
        self.names = tuple(j.name for j in self.joints)
        self.lower = np.array([j.lower for j in self.joints])
        self.upper = np.array([j.upper for j in self.joints])
        self.max_velocity = np.array([j.max_velocity for j in self.joints])
        self.fixed = {j.name: 0.0 for j in movable[N_ARM_JOINTS:]}

    def directions(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, 4) joint positions -> upper-arm (N, 3) and forearm (N, 3) unit directions."""
        n = len(q)
        t = np.tile(np.eye(4), (n, 1, 1))
        shoulder = elbow = None
        k = 0
        for joint in self.chain:
            t = t @ joint.origin()
            if joint.movable and k < N_ARM_JOINTS:
                if k == 0:
                    shoulder = t[:, :3, 3].copy()
                if k == N_ARM_JOINTS - 1:
                    elbow = t[:, :3, 3].copy()
                t = t @ _rotations(joint.axis, q[:, k])
                k += 1
        hand = t[:, :3, 3]
        up, fore = elbow - shoulder, hand - elbow
        return (
            up / np.linalg.norm(up, axis=-1, keepdims=True),
            fore / np.linalg.norm(fore, axis=-1, keepdims=True),
        )


class Retargeter:
    """Yoon poses (T, 27) -> a trajectory of ARI's arm and head joints (see the module text)."""

    def __init__(self, model: RobotModel, config: RetargetConfig | None = None) -> None:
        self.cfg = config or RetargetConfig()
        self.arms = {side: ArmChain(model, self.cfg.root, tip) for side, tip in self.cfg.arms}
        head = [j for j in model.chain(self.cfg.root, self.cfg.head_tip) if j.movable]
        if len(head) != 2:
            raise ValueError(f"chain {self.cfg.root} -> {self.cfg.head_tip}: need pan and tilt")
        self.head = head
        self._grids = {side: self._grid(arm) for side, arm in self.arms.items()}

    def _grid(self, arm: ArmChain) -> tuple[np.ndarray, np.ndarray]:
        axes = [
            np.linspace(lo, hi, self.cfg.grid) for lo, hi in zip(arm.lower, arm.upper, strict=True)
        ]
        q = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, N_ARM_JOINTS)
        u, f = arm.directions(q)
        return q, np.concatenate([u, f], axis=1)

    @property
    def joints(self) -> tuple[str, ...]:
        names = [n for arm in self.arms.values() for n in arm.names]
        return tuple(names + [j.name for j in self.head])

    def _solve_arm(self, side: str, targets: np.ndarray) -> np.ndarray:
        """(T, 6) target upper-arm and forearm directions -> (T, 4) joints within the limits."""
        arm = self.arms[side]
        grid_q, grid_d = self._grids[side]
        # the K best grid points of each frame at once, then the pull toward the previous frame
        # chooses among them, frame by frame
        k = min(CANDIDATES, len(grid_q))
        cost = (
            np.sum(targets**2, 1)[:, None]
            - 2.0 * targets @ grid_d.T
            + np.sum(grid_d**2, 1)[None, :]
        )
        best = np.argpartition(cost, k - 1, axis=1)[:, :k]
        q = np.empty((len(targets), N_ARM_JOINTS))
        prev = None
        for t in range(len(targets)):
            c = cost[t, best[t]]
            if prev is not None:
                c = c + self.cfg.continuity * np.sum((grid_q[best[t]] - prev) ** 2, axis=1)
            q[t] = prev = grid_q[best[t, int(np.argmin(c))]]
        eps = 1e-4
        for _ in range(8):  # damped Gauss-Newton, all frames at once, projected on the limits
            u, f = arm.directions(q)
            r = np.concatenate([u, f], 1) - targets
            jac = np.empty((len(q), 6, N_ARM_JOINTS))
            for k in range(N_ARM_JOINTS):
                dq = q.copy()
                dq[:, k] += eps
                du, df = arm.directions(dq)
                jac[:, :, k] = (np.concatenate([du, df], 1) - r - targets) / eps
            jt = np.transpose(jac, (0, 2, 1))
            step = np.linalg.solve(jt @ jac + 1e-2 * np.eye(N_ARM_JOINTS), jt @ r[..., None])
            q = np.clip(q - step[..., 0], arm.lower, arm.upper)
        return q

    def _head(self, poses: np.ndarray) -> np.ndarray:
        """(T, 2) pan (positive left) and tilt (positive down) of the face direction, rad."""
        d = poses.reshape(len(poses), N_BONES, 3)
        face = yoon_to_base(d[:, NECK] - d[:, HEAD])
        pan = np.arctan2(face[:, 1], face[:, 0])
        tilt = np.arctan2(-face[:, 2], np.hypot(face[:, 0], face[:, 1]))
        return self.cfg.head_gain * np.stack([pan, tilt], 1)

    def _limits(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        lower = np.concatenate(
            [a.lower for a in self.arms.values()] + [[j.lower for j in self.head]]
        )
        upper = np.concatenate(
            [a.upper for a in self.arms.values()] + [[j.upper for j in self.head]]
        )
        vmax = np.concatenate(
            [a.max_velocity for a in self.arms.values()] + [[j.max_velocity for j in self.head]]
        )
        return lower, upper, vmax

    def retarget(self, poses: np.ndarray) -> Trajectory:
        """(T, 27) direction vectors at ``fps`` -> joint trajectory (T points, from t = 0).

        Raises ``ValueError`` for a wrong shape or a non-finite value.
        """
        poses = np.asarray(poses, dtype=float)
        if poses.ndim != 2 or poses.shape[1] != POSE_DIM or len(poses) < 2:
            raise ValueError(f"poses must be (T >= 2, {POSE_DIM}), got {poses.shape}")
        if not np.all(np.isfinite(poses)):
            raise ValueError("poses contain a non-finite value")
        d = yoon_to_base(poses.reshape(len(poses), N_BONES, 3))
        d = d / np.maximum(np.linalg.norm(d, axis=-1, keepdims=True), 1e-9)
        bones = {"right": (R_UPPER, R_FORE), "left": (L_UPPER, L_FORE)}
        cols = [
            self._solve_arm(side, np.concatenate([d[:, bones[side][0]], d[:, bones[side][1]]], 1))
            for side in self.arms
        ]
        q = np.concatenate([*cols, self._head(poses)], axis=1)
        lower, upper, vmax = self._limits()
        if self.cfg.smooth_frames > 0:
            q = gaussian_filter1d(q, self.cfg.smooth_frames, axis=0, mode="nearest")
        q = np.clip(q, lower, upper)
        dt = 1.0 / self.cfg.fps
        step = self.cfg.velocity_scale * vmax * dt
        for t in range(1, len(q)):  # speed cap; a step toward a point within limits stays within
            q[t] = q[t - 1] + np.clip(q[t] - q[t - 1], -step, step)
        return Trajectory(self.joints, np.arange(len(q)) * dt, q)
