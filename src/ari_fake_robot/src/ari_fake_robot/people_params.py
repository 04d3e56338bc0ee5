"""Parameters of the simulated people, their perception and their publishing (ROS-free).

Read once from the node's `~people` namespace (config/people.yaml) into frozen dataclasses that
validate on construction; a bad value raises ValueError naming the field, the value and what is
allowed. Example:

    >>> cfg = PeopleConfig.from_params({"perception": {"range_max_m": 5.0}})
    >>> cfg.perception.range_max_m, cfg.sim.person_radius_m
    (5.0, 0.25)
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

T = TypeVar("T")


def _check(owner: str, name: str, value: Any, *, lo: float | None = None, hi: float | None = None,
           lo_open: bool = False) -> None:
    """Raises ValueError unless `value` is a finite number within [lo, hi] (or (lo, hi])."""
    where = f"{owner}.{name}"
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{where}: {value!r} is not a finite number")
    if lo is not None and (value <= lo if lo_open else value < lo):
        raise ValueError(f"{where}: {value!r} must be {'>' if lo_open else '>='} {lo}")
    if hi is not None and value > hi:
        raise ValueError(f"{where}: {value!r} must be <= {hi}")


def from_mapping(cls: type[T], data: Mapping[str, Any] | None, owner: str) -> T:
    """Builds dataclass `cls` from a mapping, refusing unknown keys (typos) by name."""
    data = dict(data or {})
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - names)
    if unknown:
        raise ValueError(f"{owner}: unknown parameter(s) {unknown}; allowed: {sorted(names)}")
    return cls(**data)


@dataclass(frozen=True)
class PeopleSimParams:
    """Social force model (Helbing & Molnar 1995, accelerations in m/s^2) and group formation."""

    person_radius_m: float = 0.25          # body radius for collisions and repulsion
    relaxation_time_s: float = 0.5         # tau: time to reach the desired velocity
    max_speed_factor: float = 1.3          # speed cap as a multiple of the desired speed
    slowdown_radius_m: float = 0.5         # desired speed falls linearly to 0 inside this radius
    goal_tolerance_m: float = 0.15         # a waypoint / slot closer than this is reached
    walkway_margin_m: float = 0.2          # detours keep this much more than the radius from walls
    person_repulsion_mps2: float = 4.0     # A: person-person repulsion strength
    person_repulsion_range_m: float = 0.4  # B: its range
    pass_right_bias: float = 0.5           # sideways share of a head-on repulsion (pass right)
    anisotropy: float = 0.35               # lambda in [0, 1]: weight of what is behind
    group_repulsion_scale: float = 0.1     # repulsion between members of one group, times A
    obstacle_repulsion_mps2: float = 10.0  # walls and furniture
    obstacle_repulsion_range_m: float = 0.1  # 0.2 held walkers out of 0.9 m doorways
    robot_repulsion_mps2: float = 6.0      # the robot
    robot_repulsion_range_m: float = 0.4
    interaction_range_m: float = 3.0       # forces from farther than this are ignored
    waypoints_avoid: bool = True           # waypoint walkers avoid others (else walk straight)
    default_speed_mps: float = 1.0         # speed of a walk_to event without speed_mps
    group_speed_mps: float = 0.6           # speed when gathering into a group slot
    group_spacing_m: float = 1.0           # arc length between neighbours of an F-formation
    group_min_radius_m: float = 0.6        # smallest F-formation radius
    turn_rate_rad_s: float = 3.0           # how fast a person turns to face a new heading
    speech_s_per_char: float = 0.07        # a say event lasts len(text) * this ...
    speech_min_s: float = 1.0              # ... but at least this long (is_speaking)
    grid_resolution_m: float = 0.05        # cell of the obstacle distance field

    def __post_init__(self) -> None:
        o = "people.sim"
        positive = ("person_radius_m", "relaxation_time_s", "slowdown_radius_m",
                    "goal_tolerance_m", "walkway_margin_m",
                    "person_repulsion_range_m", "obstacle_repulsion_range_m",
                    "robot_repulsion_range_m", "interaction_range_m", "default_speed_mps",
                    "group_speed_mps", "group_spacing_m", "group_min_radius_m",
                    "turn_rate_rad_s", "grid_resolution_m")
        for name in positive:
            _check(o, name, getattr(self, name), lo=0.0, lo_open=True)
        for name in ("person_repulsion_mps2", "pass_right_bias", "obstacle_repulsion_mps2",
                     "robot_repulsion_mps2",
                     "speech_s_per_char", "speech_min_s"):
            _check(o, name, getattr(self, name), lo=0.0)
        _check(o, "max_speed_factor", self.max_speed_factor, lo=1.0)
        _check(o, "anisotropy", self.anisotropy, lo=0.0, hi=1.0)
        _check(o, "group_repulsion_scale", self.group_repulsion_scale, lo=0.0, hi=1.0)
        if not isinstance(self.waypoints_avoid, bool):
            raise ValueError(f"{o}.waypoints_avoid: {self.waypoints_avoid!r} is not a bool")

    @classmethod
    def from_params(cls, data: Mapping[str, Any] | None) -> PeopleSimParams:
        return from_mapping(cls, data, "people.sim")


@dataclass(frozen=True)
class PerceptionParams:
    """What the robot's head camera sees of the people."""

    range_min_m: float = 0.3          # closer than this: not detected
    range_max_m: float = 6.0          # farther than this: not detected
    fov_rad: float = 1.5              # horizontal field of view of the head camera (~86 deg)
    position_noise_m: float = 0.0     # std of Gaussian noise on x and y
    yaw_noise_rad: float = 0.0        # std of Gaussian noise on the heading
    dropout_prob: float = 0.0         # probability of missing a visible person in a cycle
    track_timeout_s: float = 0.5      # a track unseen for longer is lost (new ids next time)
    occlusion_margin_m: float = 0.4   # line of sight is not checked this close to the person
    hearing_range_m: float = 4.0      # a speaker this close is detected out of view too (0: never)

    def __post_init__(self) -> None:
        o = "people.perception"
        _check(o, "range_min_m", self.range_min_m, lo=0.0)
        _check(o, "range_max_m", self.range_max_m, lo=self.range_min_m, lo_open=True)
        _check(o, "fov_rad", self.fov_rad, lo=0.0, hi=2.0 * math.pi, lo_open=True)
        _check(o, "position_noise_m", self.position_noise_m, lo=0.0)
        _check(o, "yaw_noise_rad", self.yaw_noise_rad, lo=0.0)
        _check(o, "dropout_prob", self.dropout_prob, lo=0.0, hi=1.0)
        if self.dropout_prob >= 1.0:
            raise ValueError(f"{o}.dropout_prob: {self.dropout_prob!r} must be < 1")
        _check(o, "track_timeout_s", self.track_timeout_s, lo=0.0)
        _check(o, "occlusion_margin_m", self.occlusion_margin_m, lo=0.0)
        _check(o, "hearing_range_m", self.hearing_range_m, lo=0.0)

    @classmethod
    def from_params(cls, data: Mapping[str, Any] | None) -> PerceptionParams:
        return from_mapping(cls, data, "people.perception")


@dataclass(frozen=True)
class PublisherParams:
    """Geometry of the REP-155 frames and the speech language."""

    body_height_standing_m: float = 0.95  # body_<id> frame (mid-hips) above the floor
    body_height_sitting_m: float = 0.55
    face_height_standing_m: float = 1.60  # face_<id> frame above the floor
    face_height_sitting_m: float = 1.20
    speech_language: str = "en-GB"        # LiveSpeech.language
    speech_wait_s: float = 2.0            # an utterance waits this long for a listener to connect

    def __post_init__(self) -> None:
        o = "people.publisher"
        _check(o, "speech_wait_s", self.speech_wait_s, lo=0.0)
        for name in ("body_height_standing_m", "body_height_sitting_m",
                     "face_height_standing_m", "face_height_sitting_m"):
            _check(o, name, getattr(self, name), lo=0.0, hi=3.0, lo_open=True)
        if not isinstance(self.speech_language, str):
            raise ValueError(f"{o}.speech_language: {self.speech_language!r} is not a string")

    @classmethod
    def from_params(cls, data: Mapping[str, Any] | None) -> PublisherParams:
        return from_mapping(cls, data, "people.publisher")


@dataclass(frozen=True)
class LabelParams:
    """Thresholds of the social ground-truth labels (`ground_truth.social_labels`)."""

    facing_max_rad: float = 0.5      # faces the robot: the robot within this of their heading
    approach_min_mps: float = 0.2    # approaches: closing speed toward the robot above this ...
    approach_range_m: float = 5.0    # ... from within this distance
    addressee_max_rad: float = 0.6   # a speaker addresses the robot or person faced within this

    def __post_init__(self) -> None:
        o = "people.labels"
        for name in ("facing_max_rad", "addressee_max_rad"):
            _check(o, name, getattr(self, name), lo=0.0, hi=math.pi, lo_open=True)
        _check(o, "approach_min_mps", self.approach_min_mps, lo=0.0)
        _check(o, "approach_range_m", self.approach_range_m, lo=0.0, lo_open=True)

    @classmethod
    def from_params(cls, data: Mapping[str, Any] | None) -> LabelParams:
        return from_mapping(cls, data, "people.labels")


SECTIONS = ("labels", "perception", "publisher", "sim")


@dataclass(frozen=True)
class PeopleConfig:
    """The whole `~people` namespace: `sim`, `perception`, `publisher`, `labels` sections."""

    sim: PeopleSimParams = field(default_factory=PeopleSimParams)
    perception: PerceptionParams = field(default_factory=PerceptionParams)
    publisher: PublisherParams = field(default_factory=PublisherParams)
    labels: LabelParams = field(default_factory=LabelParams)

    @classmethod
    def from_params(cls, data: Mapping[str, Any] | None) -> PeopleConfig:
        data = dict(data or {})
        unknown = sorted(set(data) - set(SECTIONS))
        if unknown:
            raise ValueError(f"people: unknown section(s) {unknown}; allowed: {list(SECTIONS)}")
        return cls(sim=PeopleSimParams.from_params(data.get("sim")),
                   perception=PerceptionParams.from_params(data.get("perception")),
                   publisher=PublisherParams.from_params(data.get("publisher")),
                   labels=LabelParams.from_params(data.get("labels")))
