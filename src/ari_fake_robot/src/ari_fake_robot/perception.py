"""What the robot perceives of the simulated people (ROS-free).

A person is detected when within [range_min_m, range_max_m] of the head camera, within its
horizontal field of view and (given the world's occupancy grid) not hidden behind a wall or
furniture, unless a random dropout (probability `dropout_prob` per cycle) hides them. A
person speaking within `hearing_range_m` of it is detected too, in view or not: the robot's
microphones hear them, so that what they say reaches the dialogue (as exact as the camera here).
Detections carry optional Gaussian noise on position and heading. Detections feed tracks:

- a track keeps its ids (person id = the world's id, recognised; body/face/voice ids = per track)
  while detections keep coming, and coasts on its last detection through gaps shorter than
  `track_timeout_s` (`measured=False`, confidence falling linearly to 0);
- a track unseen for longer is lost; the next detection of that person opens a new track with new
  body/face/voice ids (`b_<pid>_<k>`, `f_<pid>_<k>`, `v_<pid>_<k>`, k = 1, 2, ...), as a real
  face/body tracker would.

Example:
    perception = Perception(PerceptionParams(), np.random.default_rng(0), world.occupancy())
    obs = perception.observe(t_s, (cam_x, cam_y, cam_yaw), sim.ground_truth())
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from spring_common.people import Posture, wrap_angle

from ari_fake_robot.people_params import PerceptionParams
from ari_fake_robot.people_sim import PersonState


@dataclass(frozen=True)
class Observation:
    """One track: a perceived person (map frame), as published per REP-155."""

    person_id: str
    body_id: str
    face_id: str
    voice_id: str
    x: float
    y: float
    yaw: float
    posture: Posture
    speaking: bool
    measured: bool        # detected in this cycle (False: coasting on the last detection)
    last_seen_s: float    # time of the last detection (s)
    confidence: float     # location confidence, 0..1


class Perception:
    """Tracks of the people the head camera sees; see the module docstring."""

    def __init__(self, params: PerceptionParams | None = None,
                 rng: np.random.Generator | None = None, occupancy: Any | None = None) -> None:
        """`occupancy`: a spring_common.world.OccupancyGrid for line of sight (None: no walls)."""
        self.params = params or PerceptionParams()
        self.rng = rng if rng is not None else np.random.default_rng()
        self.occupancy = occupancy
        self._tracks: dict[str, Observation] = {}
        self._track_count: dict[str, int] = {}

    def visible(self, camera_pose_xy_yaw: Sequence[float], xy: np.ndarray) -> np.ndarray:
        """(N,) bool: which points (N, 2) are within the camera's range and field of view."""
        cx, cy, cyaw = (float(v) for v in camera_pose_xy_yaw[:3])
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        rel = xy - (cx, cy)
        r = np.linalg.norm(rel, axis=1)
        bearing = wrap_angle(np.arctan2(rel[:, 1], rel[:, 0]) - cyaw)
        p = self.params
        seen = (r >= p.range_min_m) & (r <= p.range_max_m) & (np.abs(bearing) <= p.fov_rad / 2)
        if self.occupancy is not None and seen.any():
            seen[seen] = self.line_of_sight((cx, cy), xy[seen])
        return seen

    def line_of_sight(self, origin_xy: Sequence[float], xy: np.ndarray) -> np.ndarray:
        """(N,) bool: no occupied cell on the segments from origin to each point (N, 2).

        Samples every half cell; cells outside the grid count as free (the camera may see out
        of a door). The last `occlusion_margin_m` before the person are not checked, so a
        person leaning on a wall or a desk stays visible.
        """
        grid = self.occupancy
        o = np.asarray(origin_xy[:2], dtype=float)
        rel = np.asarray(xy, dtype=float).reshape(-1, 2) - o
        length = np.linalg.norm(rel, axis=1)
        n = max(2, int(np.ceil(length.max(initial=0.0) / (0.5 * grid.resolution_m))) + 1)
        s = np.linspace(0.0, 1.0, n)[None, :]                                    # (1, n)
        usable = s * length[:, None] <= length[:, None] - self.params.occlusion_margin_m
        pts = o + s[..., None] * rel[:, None, :]                                 # (N, n, 2)
        row, col = grid.world_to_cell(pts[..., 0].ravel(), pts[..., 1].ravel())
        inside = grid.inside(row, col)
        occ = np.zeros(row.shape, dtype=bool)
        occ[inside] = grid.data[row[inside], col[inside]] >= 50
        return ~(occ.reshape(pts.shape[:2]) & usable).any(axis=1)

    def observe(self, t_s: float, camera_pose_xy_yaw: Sequence[float],
                people: Sequence[PersonState]) -> list[Observation]:
        """Tracks after this cycle's detections, sorted by person id.

        A non-finite camera pose (lost localisation) detects nobody: tracks coast, then are lost.
        """
        p = self.params
        xy = np.array([(q.x, q.y) for q in people], dtype=float).reshape(-1, 2)
        cam = np.asarray(camera_pose_xy_yaw[:3], dtype=float)
        if np.all(np.isfinite(cam)) and len(people):
            seen = self.visible(cam, xy)
            if p.dropout_prob > 0.0:
                seen &= self.rng.random(len(people)) >= p.dropout_prob
            seen |= self.heard(cam, xy, people)
        else:
            seen = np.zeros(len(people), dtype=bool)
        truth = {q.id: q for q in people}
        for q, s in zip(people, seen, strict=True):
            if s:
                self._detect(t_s, q)
        for pid, tr in list(self._tracks.items()):
            if tr.last_seen_s == t_s and tr.measured:
                continue
            age = t_s - tr.last_seen_s
            if age > p.track_timeout_s or age < 0.0:
                del self._tracks[pid]
                continue
            q = truth.get(pid)
            conf = 1.0 - age / p.track_timeout_s if p.track_timeout_s > 0 else 0.0
            self._tracks[pid] = replace(tr, measured=False, confidence=max(0.0, conf),
                                        speaking=bool(q.speaking) if q is not None else False)
        return [self._tracks[k] for k in sorted(self._tracks)]

    def heard(self, cam: np.ndarray, xy: np.ndarray, people: Sequence[PersonState]) -> np.ndarray:
        """Whether each person speaks within ``hearing_range_m`` of the camera ((N,) bool).
        Without it, a speaker just outside the head camera's view went unheard: in the demo,
        the head glanced away from the group it had joined as p4 asked for the reception desk."""
        speaking = np.array([bool(q.speaking) for q in people], dtype=bool)
        return speaking & (np.hypot(*(xy - cam[:2]).T) <= self.params.hearing_range_m)

    def _detect(self, t_s: float, q: PersonState) -> None:
        p = self.params
        x, y, yaw = q.x, q.y, q.yaw
        if p.position_noise_m > 0.0:
            noise = self.rng.normal(0.0, p.position_noise_m, 2)
            x, y = float(x + noise[0]), float(y + noise[1])
        if p.yaw_noise_rad > 0.0:
            yaw = float(wrap_angle(yaw + self.rng.normal(0.0, p.yaw_noise_rad)))
        tr = self._tracks.get(q.id)
        if tr is None:
            k = self._track_count.get(q.id, 0) + 1
            self._track_count[q.id] = k
            ids = (f"b_{q.id}_{k}", f"f_{q.id}_{k}", f"v_{q.id}_{k}")
        else:
            ids = (tr.body_id, tr.face_id, tr.voice_id)
        self._tracks[q.id] = Observation(
            person_id=q.id, body_id=ids[0], face_id=ids[1], voice_id=ids[2], x=x, y=y,
            yaw=yaw, posture=q.posture, speaking=q.speaking, measured=True, last_seen_s=t_s,
            confidence=1.0)

    def tracked_ids(self) -> list[str]:
        return sorted(self._tracks)

    def reset(self) -> None:
        """Forgets every track (ids restart at k + 1)."""
        self._tracks.clear()
