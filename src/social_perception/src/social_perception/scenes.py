"""Seeded scenes for the perception data: a room, a crowd, and scripted people in view (ROS-free).

A scene is a world file's mapping (``spring_common.world``), built in two layers:

1. the layout and a background crowd from ``rl_nav.scenarios.generate_scenario`` (rooms of
   6-12 x 5-10 m, a dividing wall with a doorway, tables, a row of chairs, people standing,
   seated, walking or in groups anywhere in the room); the robot keeps its start and, by
   default, turns toward the room's centre so the camera sees the room rather than a wall;
2. *actors*: scripted people placed on free floor in the head camera's view (at a distance and
   bearing from the robot), driven by the simulation's own motions and timeline events
   (``social_force``/``waypoints`` motions, ``look_at_robot``, ``wave``, ``say``): see `ACTOR`
   kinds below and ``dataset.yaml``'s ``scene`` section.

Actor kinds: ``approach`` stands a while, then walks up to 1.0-1.4 m of the robot (facing it
while walking), maybe waving;
``pass_by`` walks across the view; ``leave`` walks away, back to the camera; ``seated`` and
``standing`` wait, facing the robot or not, maybe turning to it or waving later;
``conversation``: 2-3 side by side, each speaker facing a neighbour or turning to the robot to
speak; ``group``: an F-formation of 2-4 in view, one member speaking.

Example::

    spec, actors = script_scene(7, SceneParams(), robot_radius_m=0.3)
    world = World.from_dict(spec)                   # for Simulation.reset(seed, world)
    script_scene(7, params, 0.3, actors=[Actor("approach", wave=True)], background=False)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from ari_fake_robot.people_params import PeopleSimParams
from rl_nav.scenarios import ScenarioConfig, clearance_map, generate_scenario
from spring_common.world import World

from .dataset_config import ACTOR_KINDS, ActorParams, SceneParams

PEOPLE = PeopleSimParams()  # the fake ARI's people model: body radius, speech duration
PERSON_RADIUS_M = PEOPLE.person_radius_m


@dataclass(frozen=True)
class Actor:
    """One scripted person (or cluster, for ``conversation``/``group``); None: drawn per scene.

    ``wave``: waves (turning to the robot first); ``look``: turns to the robot for a while.
    """

    kind: str
    wave: bool | None = None
    look: bool | None = None

    def __post_init__(self) -> None:
        if self.kind not in ACTOR_KINDS:
            raise ValueError(f"actor kind {self.kind!r}: one of {ACTOR_KINDS}")


class _Stage:
    """The spec being scripted: free-floor checks and the people and events added."""

    def __init__(self, spec: dict[str, Any], rng: np.random.Generator, params: SceneParams,
                 actors: ActorParams, robot_radius_m: float) -> None:
        self.spec, self.rng, self.p, self.a = spec, rng, params, actors
        self.robot_r = robot_radius_m
        world = World.from_dict(spec, "scene")
        _, self.clearance = clearance_map(world.occupancy())
        self.bounds = world.bounds
        self.spec.setdefault("people", [])
        self.spec.setdefault("groups", [])
        self.spec.setdefault("events", [])
        self.robot = np.array(spec["robot"]["pose"], float)

    def u(self, lo: float, hi: float) -> float:
        return float(self.rng.uniform(lo, hi))

    def r(self, lo_hi: tuple[float, float]) -> float:
        return self.u(*lo_hi)

    def at(self, distance_m: float, bearing_rad: float) -> np.ndarray:
        """The map point at ``distance_m`` and ``bearing_rad`` from the robot (0: ahead)."""
        a = self.robot[2] + bearing_rad
        return self.robot[:2] + distance_m * np.array([math.cos(a), math.sin(a)])

    def free(self, p: np.ndarray, near_robot_ok: bool = False) -> bool:
        x0, y0, x1, y1 = self.bounds
        r = PERSON_RADIUS_M
        if not (x0 + r < p[0] < x1 - r and y0 + r < p[1] < y1 - r):
            return False
        if self.clearance(float(p[0]), float(p[1])) <= r + 0.05:
            return False
        if any(math.dist(p, q["pose"][:2]) < 2 * r + 0.15 for q in self.spec["people"]):
            return False
        return near_robot_ok or math.dist(p, self.robot[:2]) > self.robot_r + r + 0.4

    def reach(self, bearing_rad: float, max_m: float = 8.0) -> float:
        """How far (m) the floor is free from the robot along ``bearing_rad``, up to ``max_m``."""
        d = self.robot_r + PERSON_RADIUS_M + 0.4
        while d < max_m and self.free(self.at(d, bearing_rad), near_robot_ok=True):
            d += 0.1
        return d

    def ahead(self, lo: float, hi: float, bearing_rad: float, shrink: float) -> np.ndarray:
        """A point at a drawn distance in [lo, hi] x ``shrink`` along the bearing, short of the
        first wall or furniture (a small room takes its actors nearer)."""
        d = min(self.u(lo, hi) * shrink, self.reach(bearing_rad) - 0.4)
        return self.at(d, bearing_rad)

    def place(self, draw: Callable[[float], list[np.ndarray]], near: int = 0
              ) -> list[np.ndarray] | None:
        """The first draw whose points are all free (and apart), or None after the attempts.

        ``draw(shrink)`` gets a factor from 1 down to 0.5 over the attempts (distances shrink);
        its last ``near`` points (goals by the robot) may be close to the robot.
        """
        for attempt in range(self.p.place_attempts):
            pts = draw(1.0 - 0.5 * attempt / self.p.place_attempts)
            apart = all(math.dist(a, b) > 2 * PERSON_RADIUS_M + 0.15
                        for i, a in enumerate(pts) for b in pts[i + 1:])
            if apart and all(self.free(q, near_robot_ok=i >= len(pts) - near)
                             for i, q in enumerate(pts)):
                return pts
        return None

    def yaw_to(self, p: np.ndarray, target: np.ndarray) -> float:
        return math.atan2(target[1] - p[1], target[0] - p[0])

    def person(self, p: np.ndarray, yaw: float, posture: str = "standing",
               motion: dict | None = None) -> str:
        pid = f"a{sum(1 for q in self.spec['people'] if q['id'].startswith('a'))}"
        entry: dict[str, Any] = {"id": pid, "pose": [float(p[0]), float(p[1]), float(yaw)],
                                 "posture": posture}
        if motion:
            entry["motion"] = motion
        self.spec["people"].append(entry)
        return pid

    def event(self, t: float, kind: str, person: str, **fields: Any) -> None:
        self.spec["events"].append({"t": round(float(t), 3), "type": kind, "person": person,
                                    **fields})

    def text(self) -> str:
        return self.p.texts[int(self.rng.integers(len(self.p.texts)))]

    def gestures(self, pid: str, actor: Actor, t_lo: float = 0.5) -> None:
        """A wave (turned to the robot) and/or a look at the robot, at drawn times."""
        wave = actor.wave if actor.wave is not None else self.rng.random() < self.p.wave_prob
        look = actor.look if actor.look is not None else self.rng.random() < self.p.look_prob
        end = max(t_lo + 0.1, self.p.duration_s - 2.0)
        if look or wave:
            t = self.u(t_lo, end)
            dur = self.r(self.a.look_s)
            self.event(t, "look_at_robot", pid, duration_s=round(dur, 2))
            if wave:
                self.event(t + 0.3, "wave", pid, duration_s=round(self.u(1.5, dur), 2))


def _approach(s: _Stage, actor: Actor) -> None:
    def draw(shrink: float) -> list[np.ndarray]:
        b = s.u(-0.5, 0.5)
        return [s.ahead(*s.a.approach_start_m, b, shrink),
                s.at(s.r(s.a.approach_goal_m), 0.5 * b + s.u(-0.1, 0.1))]
    pts = s.place(draw, near=1)
    if pts is None:
        return
    goal = pts[1]
    yaw = (s.yaw_to(pts[0], goal) if s.rng.random() < s.a.facing_prob
           else s.u(-math.pi, math.pi))
    pid = s.person(pts[0], yaw)
    start = s.u(0.0, 0.5 * s.p.duration_s)  # stands a while first: approaches at any time
    s.event(start, "walk_to", pid, goal=goal.tolist(),
            speed_mps=round(s.r(s.a.approach_speed_mps), 2))
    if actor.wave if actor.wave is not None else s.rng.random() < s.p.wave_prob:
        s.event(start + s.u(0.0, 2.0), "wave", pid, duration_s=round(s.r(s.a.wave_s), 2))


def _pass_by(s: _Stage, actor: Actor) -> None:
    side = 1.0 if s.rng.random() < 0.5 else -1.0
    normal = s.robot[2] + math.pi / 2
    n = np.array([math.cos(normal), math.sin(normal)])

    def draw(shrink: float) -> list[np.ndarray]:
        c = s.ahead(*s.a.pass_by_m, s.u(-0.2, 0.2), shrink)
        half = s.r(s.a.pass_by_half_m) * shrink
        return [c + side * half * n, c - side * half * n]
    pts = s.place(draw)
    if pts is not None:
        s.person(pts[0], s.yaw_to(pts[0], pts[1]), motion={
            "type": "waypoints", "waypoints": [pts[1].tolist()],
            "speed_mps": round(s.r(s.a.pass_by_speed_mps), 2)})


def _leave(s: _Stage, actor: Actor) -> None:
    def draw(shrink: float) -> list[np.ndarray]:
        b = s.u(-0.4, 0.4)
        d = min(s.r(s.a.leave_start_m), s.reach(b) - 1.5)
        return [s.at(d, b), s.at(min(d + s.r(s.a.leave_run_m) * shrink, s.reach(b) - 0.4), b)]
    pts = s.place(draw)
    if pts is not None:
        s.person(pts[0], s.yaw_to(pts[0], pts[1]), motion={
            "type": "social_force", "goal": pts[1].tolist(),
            "speed_mps": round(s.r(s.a.leave_speed_mps), 2)})


def _waiting(posture: str) -> Callable[[_Stage, Actor], None]:
    def script(s: _Stage, actor: Actor) -> None:
        pts = s.place(lambda shrink: [s.ahead(*s.a.waiting_m, s.u(-0.6, 0.6), shrink)])
        if pts is None:
            return
        to_robot = s.yaw_to(pts[0], s.robot[:2])
        yaw = (to_robot + s.u(-0.3, 0.3) if s.rng.random() < s.a.facing_prob
               else s.u(-math.pi, math.pi))
        pid = s.person(pts[0], yaw, posture)
        s.gestures(pid, actor)
    return script


def _conversation(s: _Stage, actor: Actor) -> None:
    """2-3 side by side; each faces a neighbour; 1-2 turns, to a neighbour or to the robot."""
    n = int(s.rng.integers(2, 4))
    normal = s.robot[2] + math.pi / 2
    axis = np.array([math.cos(normal), math.sin(normal)])

    def draw(shrink: float) -> list[np.ndarray]:
        c = s.ahead(*s.a.conversation_m, s.u(-0.3, 0.3), shrink)
        gap = s.r(s.a.conversation_gap_m)
        return [c + (k - (n - 1) / 2) * gap * axis for k in range(n)]
    pts = s.place(draw)
    if pts is None:
        return
    faced = [int(s.rng.choice([j for j in (k - 1, k + 1) if 0 <= j < n])) for k in range(n)]
    ids = [s.person(p, s.yaw_to(p, pts[f]) + s.u(-0.1, 0.1), "standing")
           for p, f in zip(pts, faced, strict=True)]
    speakers = s.rng.permutation(n)[:int(s.rng.integers(1, 3))]
    for turn, k in enumerate(speakers):
        t = 0.5 + turn * 3.5 + s.u(0.0, 0.5)
        text = s.text()
        if s.rng.random() < s.a.to_robot_prob:  # turns to the robot first, for the utterance
            speech_s = max(PEOPLE.speech_min_s, PEOPLE.speech_s_per_char * len(text))
            s.event(t - 0.5, "look_at_robot", ids[k], duration_s=round(speech_s + 1.5, 2))
        s.event(t, "say", ids[k], text=text)


def _group(s: _Stage, actor: Actor) -> None:
    n = int(s.rng.integers(2, 5))
    radius = max(0.6, 0.3 * n)
    phase = s.u(0, 2 * math.pi)
    angles = phase + 2 * math.pi * np.arange(n) / n

    def draw(shrink: float) -> list[np.ndarray]:
        c = s.ahead(*s.a.group_m, s.u(-0.4, 0.4), shrink)
        return [c + radius * np.array([math.cos(a), math.sin(a)]) for a in angles]
    pts = s.place(draw)
    if pts is None:
        return
    ids = [s.person(p, a + math.pi) for p, a in zip(pts, angles, strict=True)]
    s.spec["groups"].append({"id": f"ag{len(s.spec['groups'])}", "members": ids})
    s.event(s.u(0.5, max(0.5, s.p.duration_s - 3.0)), "say", ids[int(s.rng.integers(n))],
            text=s.text())


ACTOR: dict[str, Callable[[_Stage, Actor], None]] = {
    "approach": _approach, "pass_by": _pass_by, "leave": _leave, "seated": _waiting("sitting"),
    "standing": _waiting("standing"), "conversation": _conversation, "group": _group}


def draw_actors(rng: np.random.Generator, params: SceneParams) -> list[Actor]:
    """How many actors and of which kinds, by ``actors`` and ``actor_weights``."""
    kinds = list(params.actor_weights)
    w = np.array([params.actor_weights[k] for k in kinds], float)
    n = int(rng.integers(params.actors[0], params.actors[1] + 1))
    return [Actor(kinds[int(rng.choice(len(kinds), p=w / w.sum()))]) for _ in range(n)]


def script_scene(seed: int, params: SceneParams, robot_radius_m: float,
                 actors: Sequence[Actor] | None = None, background: bool = True,
                 actor_params: ActorParams | None = None) -> tuple[dict[str, Any], list[Actor]]:
    """The world mapping of scene ``seed`` and the actors asked for (drawn when None).

    ``background`` False keeps rl_nav's room but none of its people (hand-made scenes);
    ``actor_params``: where actors stand and how fast they walk (default ``ActorParams()``).
    """
    rng = np.random.default_rng([seed, 0x5CE7E])
    lo, hi = params.background_people if background else (0, 0)
    # keep_passage off: the camera's scenes need no way to a goal, and the shipped networks'
    # data were drawn with the generator as it was before the passage rule
    scenario = generate_scenario(rng, robot_radius_m,
                                 replace(ScenarioConfig(), n_people=(lo, hi),
                                         goal_weights={"pose": 1.0}, keep_passage=False))
    spec = scenario.spec
    spec.pop("places", None)
    x, y, yaw = spec["robot"]["pose"]
    if params.robot_faces_room:
        yaw = (math.atan2(-y, -x) if math.hypot(x, y) > 0.5 else yaw) + float(
            rng.uniform(-params.robot_yaw_jitter_rad, params.robot_yaw_jitter_rad))
    spec["robot"]["pose"] = [x, y, float(math.remainder(yaw, 2 * math.pi))]
    stage = _Stage(spec, rng, params, actor_params or ActorParams(), robot_radius_m)
    chosen = list(actors) if actors is not None else draw_actors(rng, params)
    for actor in chosen:
        ACTOR[actor.kind](stage, actor)
    return spec, chosen
