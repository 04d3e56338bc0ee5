"""PeopleSimulation: social force, groups, events (ROS-free)."""

import copy
import functools
import math

import numpy as np
import pytest
from ari_fake_robot.people_params import PeopleConfig, PeopleSimParams
from ari_fake_robot.people_sim import PeopleSimulation
from spring_common.people import Posture
from spring_common.world import World

DT = 0.05


def make_world(people, groups=(), events=(), obstacles=()):
    return World.from_dict({
        "name": "t", "bounds": [-10, -10, 10, 10],
        "walls": [{"points": [[-10, -10], [10, -10], [10, 10], [-10, 10], [-10, -10]]}],
        "obstacles": list(obstacles), "robot": {"pose": [-8.0, -8.0, 0.0]},
        "people": list(people), "groups": list(groups), "events": list(events)})


def run(sim, t_end, robot_xy=None, robot_r=0.0, t0=0.0, record=None):
    """Steps to t_end; `record(sim)` after every step."""
    steps = int(round((t_end - t0) / DT))
    for k in range(steps):
        sim.step(t0 + DT * (k + 1), DT, robot_xy, robot_r)
        if record is not None:
            record(sim)


def by_id(sim):
    return {p.id: p for p in sim.ground_truth()}


def sim_of(world, **params):
    return PeopleSimulation(world, PeopleSimParams(**params), np.random.default_rng(0))


@pytest.mark.parametrize("offset", [0.0, 0.05, 0.3])
def test_people_walking_head_on_avoid_each_other_and_arrive(offset):
    world = make_world([
        {"id": "a", "pose": [-4, 0.0, 0], "motion": {"type": "social_force", "goal": [4, 0.0]}},
        {"id": "b", "pose": [4, offset, math.pi],
         "motion": {"type": "social_force", "goal": [-4, offset]}}])
    sim = sim_of(world)
    gaps = []
    run(sim, 15.0, record=lambda s: gaps.append(np.linalg.norm(s.pos[0] - s.pos[1])))
    r = sim.params.person_radius_m
    assert min(gaps) > 2 * r, f"people overlapped: min centre distance {min(gaps):.2f} m"
    p = by_id(sim)
    assert math.hypot(p["a"].x - 4, p["a"].y) < 0.3, p["a"]
    assert math.hypot(p["b"].x + 4, p["b"].y - offset) < 0.3, p["b"]


def test_a_crowd_crossing_one_point_keeps_apart_and_everyone_arrives():
    n = 6
    angles = [2 * math.pi * k / n for k in range(n)]
    world = make_world([{"id": f"w{k}", "pose": [4 * math.cos(a), 4 * math.sin(a), a + math.pi],
                         "motion": {"type": "social_force",
                                    "goal": [-4 * math.cos(a), -4 * math.sin(a)]}}
                        for k, a in enumerate(angles)])
    sim = sim_of(world)
    gaps = []

    def record(s):
        d = np.linalg.norm(s.pos[:, None] - s.pos[None], axis=2)
        np.fill_diagonal(d, np.inf)
        gaps.append(d.min())

    run(sim, 30.0, record=record)
    assert min(gaps) >= 2 * sim.params.person_radius_m, f"overlap: {min(gaps):.2f} m"
    for p, a in zip(sim.ground_truth(), angles, strict=True):
        assert math.hypot(p.x + 4 * math.cos(a), p.y + 4 * math.sin(a)) < 0.3, p


@pytest.mark.parametrize("offset", [0.0, 0.2])
def test_walker_avoids_the_robot(offset):
    world = make_world([
        {"id": "a", "pose": [-4, 0.0, 0], "motion": {"type": "social_force", "goal": [4, 0.0]}}])
    sim = sim_of(world)
    robot, robot_r = np.array([0.0, offset]), 0.3
    gaps = []
    run(sim, 15.0, robot, robot_r, record=lambda s: gaps.append(np.linalg.norm(s.pos[0] - robot)))
    assert min(gaps) >= robot_r + sim.params.person_radius_m - 1e-9, min(gaps)
    assert abs(by_id(sim)["a"].x - 4) < 0.3, "the walker should go around and arrive"


def test_walker_goes_around_furniture_never_through_it():
    desk = {"name": "desk", "polygon": [[-0.5, -1.5], [0.5, -1.5], [0.5, 1.5], [-0.5, 1.5]]}
    world = make_world([
        {"id": "a", "pose": [-3, 0.0, 0], "motion": {"type": "social_force", "goal": [3, 0.0]}}],
        obstacles=[desk])
    sim = sim_of(world)
    grid = world.occupancy(0.05)
    hits = []
    run(sim, 30.0, record=lambda s: hits.append(grid.is_occupied(*s.pos[0])))
    assert not any(hits), "the walker entered the desk"
    assert by_id(sim)["a"].x > 2.5, "the walker should get around the desk"


def test_a_group_converges_to_an_f_formation_facing_its_centre():
    world = make_world(
        [{"id": "a", "pose": [0, 0, 0]}, {"id": "b", "pose": [2.5, 0.3, 0]},
         {"id": "c", "pose": [1.0, 2.5, 0]}, {"id": "d", "pose": [1.5, -2.0, 0]}],
        groups=[{"id": "g", "members": ["a", "b", "c", "d"]}])
    sim = sim_of(world)
    run(sim, 20.0)
    cx, cy = sim.group_centre("g")
    assert (cx, cy) == pytest.approx((1.25, 0.2))
    pts = sim.pos
    radii = np.linalg.norm(pts - (cx, cy), axis=1)
    assert np.ptp(radii) < 0.2, f"members not on a circle: {radii}"
    pair = [np.linalg.norm(pts[i] - pts[j]) for i in range(4) for j in range(i + 1, 4)]
    assert min(pair) > 0.8, f"members too close: {min(pair):.2f} m"
    for p in sim.ground_truth():
        facing = math.atan2(cy - p.y, cx - p.x)
        err = abs((p.yaw - facing + math.pi) % (2 * math.pi) - math.pi)
        assert err < 0.15, f"{p.id} does not face the centre (error {err:.2f} rad)"
        assert p.group_id == "g" and math.hypot(p.vx, p.vy) < 0.1
    assert sim.groups() == {"g": ["a", "b", "c", "d"]}


def test_static_and_sitting_people_stay_put():
    world = make_world([{"id": "s", "pose": [1, 1, 0.3], "posture": "sitting"},
                        {"id": "t", "pose": [-1, 1, 0.5]}])
    sim = sim_of(world)
    run(sim, 3.0, robot_xy=(0.0, 1.0), robot_r=0.3)
    p = by_id(sim)
    assert (p["s"].x, p["s"].y, p["s"].yaw) == pytest.approx((1, 1, 0.3))
    assert (p["t"].x, p["t"].y) == pytest.approx((-1, 1))
    assert p["s"].posture is Posture.SITTING and p["t"].posture is Posture.STANDING


def test_waypoints_straight_at_speed_and_stop_at_the_end():
    world = make_world([{"id": "w", "pose": [0, 0, 0], "motion": {
        "type": "waypoints", "waypoints": [[2, 0], [2, 2]], "speed_mps": 0.5}}])
    sim = sim_of(world, waypoints_avoid=False)
    run(sim, 2.0)
    assert by_id(sim)["w"].x == pytest.approx(1.0, abs=0.03)
    assert by_id(sim)["w"].vx == pytest.approx(0.5, abs=1e-6)
    run(sim, 15.0, t0=2.0)
    p = by_id(sim)["w"]
    assert math.hypot(p.x - 2, p.y - 2) < 0.2 and math.hypot(p.vx, p.vy) == 0.0


def test_looping_waypoints_come_back():
    world = make_world([{"id": "w", "pose": [0, 0, 0], "motion": {
        "type": "waypoints", "waypoints": [[2, 0], [0, 0]], "speed_mps": 1.0, "loop": True}}])
    sim = sim_of(world)
    xs = []
    run(sim, 12.0, record=lambda s: xs.append(s.pos[0, 0]))
    turns = np.sum(np.diff(np.sign(np.diff(xs))) != 0)
    assert turns >= 4, f"a looping walker should turn back repeatedly, turned {turns} times"


def test_timeline_events_take_effect_at_their_time():
    world = make_world(
        [{"id": "a", "pose": [0, 0, 0]}, {"id": "b", "pose": [1.2, 0, math.pi]},
         {"id": "n", "pose": [-3, 3, 0], "present": False},
         {"id": "l", "pose": [3, -3, 0]}],
        groups=[{"id": "g", "members": ["a", "b"]}],
        events=[{"t": 1.0, "type": "arrive", "person": "n"},
                {"t": 1.5, "type": "say", "person": "a", "text": "Hello robot!"},
                {"t": 2.0, "type": "leave", "person": "l"},
                {"t": 2.0, "type": "join_group", "person": "n", "group": "g"},
                {"t": 2.5, "type": "look_at_robot", "person": "l", "duration_s": 1.0}])
    sim = sim_of(world)
    assert "n" not in by_id(sim)
    run(sim, 0.9)
    assert "n" not in by_id(sim) and "l" in by_id(sim)
    run(sim, 1.2, t0=0.9)
    assert by_id(sim)["n"].x == pytest.approx(-3.0, abs=0.05)
    assert sim.pop_speech() == []
    run(sim, 1.6, t0=1.2)
    said = sim.pop_speech()
    assert [(u.person_id, u.text, u.t_s) for u in said] == [("a", "Hello robot!", 1.5)]
    assert sim.pop_speech() == [], "an utterance is handed out once"
    assert by_id(sim)["a"].speaking
    run(sim, 2.1, t0=1.6)
    assert "l" not in by_id(sim), "a person who left is gone"
    assert sorted(sim.groups()["g"]) == ["a", "b", "n"]
    run(sim, 20.0, t0=2.1)
    assert not by_id(sim)["a"].speaking, "speaking ends after the utterance's duration"
    cx, cy = sim.group_centre("g")
    for pid in "abn":
        p = by_id(sim)[pid]
        assert math.hypot(p.x - cx, p.y - cy) == pytest.approx(0.6, abs=0.15), pid
    xy, radii = sim.positions_and_radii()
    assert xy.shape == (3, 2) and radii.shape == (3,)
    assert xy[:, 0] == pytest.approx([p.x for p in sim.ground_truth()])


def test_a_pushed_event_applies_at_the_next_step_at_its_time():
    world = make_world([{"id": "a", "pose": [0, 0, 0]}, {"id": "b", "pose": [2, 0, 0]}])
    sim = sim_of(world)
    run(sim, 3.0)
    sim.push(world.parse_event({"type": "say", "person": "a", "text": "Robot, over here!"}))
    sim.push(world.parse_event({"t": 99.0, "type": "walk_to", "person": "b", "goal": [2, 3]}))
    assert sim.pop_speech() == [] and not by_id(sim)["a"].speaking, "nothing before a step"
    run(sim, 3.05, t0=3.0)
    said = sim.pop_speech()
    assert [(u.person_id, u.text, u.t_s) for u in said] == [("a", "Robot, over here!", 3.05)]
    assert by_id(sim)["a"].speaking
    run(sim, 8.0, t0=3.05)
    assert by_id(sim)["b"].y > 2.5, "its own t (99) is ignored: b walked at once"
    with pytest.raises(ValueError, match="unknown person"):
        sim.push(world.parse_event({"type": "say", "person": "zz", "text": "hi"}))
    with pytest.raises(ValueError, match="text"):
        world.parse_event({"type": "say", "person": "a"})
    with pytest.raises(ValueError, match="expected a mapping"):
        world.parse_event(["say", "a"])
    sim.push(world.parse_event({"type": "leave", "person": "a"}))
    sim.reset()
    run(sim, 0.1)
    assert "a" in by_id(sim), "reset drops the pushed events not yet applied"


def test_walk_to_leaves_the_group_and_look_at_robot_turns_to_it():
    world = make_world(
        [{"id": "a", "pose": [0, 0, 0]}, {"id": "b", "pose": [1.2, 0, math.pi]},
         {"id": "c", "pose": [0, 3, 0]}],
        groups=[{"id": "g", "members": ["a", "b"]}],
        events=[{"t": 0.5, "type": "walk_to", "person": "a", "goal": [-3, -3], "speed_mps": 1.2},
                {"t": 0.5, "type": "look_at_robot", "person": "c", "duration_s": 3.0}])
    sim = sim_of(world)
    robot = (3.0, 3.0)
    run(sim, 2.0, robot, 0.3)
    c = by_id(sim)["c"]
    assert abs(c.yaw) < 0.05, "c should face the robot (straight east)"
    run(sim, 10.0, robot, 0.3, t0=2.0)
    a = by_id(sim)["a"]
    assert math.hypot(a.x + 3, a.y + 3) < 0.3 and a.group_id is None
    assert sim.groups() == {}, "a group of one is no group"


def test_wave_and_point_are_gestures_held_for_their_duration():
    world = make_world(
        [{"id": "a", "pose": [0, 0, 0]}, {"id": "b", "pose": [2, 0, math.pi]}],
        events=[{"t": 0.5, "type": "wave", "person": "a", "duration_s": 1.0},
                {"t": 0.5, "type": "point", "person": "b", "goal": [2.0, 3.0]}])
    sim = sim_of(world)
    run(sim, 1.0)
    a, b = by_id(sim)["a"], by_id(sim)["b"]
    assert (a.gesture, a.gesture_target) == ("wave", None)
    assert (b.gesture, b.gesture_target) == ("point", (2.0, 3.0))
    assert abs(b.yaw) == pytest.approx(math.pi), "pointing does not turn the person"
    run(sim, 2.0, t0=1.0)
    assert by_id(sim)["a"].gesture == "none", "the wave ended after its 1 s"
    assert by_id(sim)["b"].gesture == "point", "a point lasts 2 s by default"
    run(sim, 3.0, t0=2.0)
    assert by_id(sim)["b"].gesture == "none"
    with pytest.raises(ValueError, match=r"missing required field 'goal' \(type point\)"):
        make_world([{"id": "a", "pose": [0, 0, 0]}], events=[{"t": 0, "type": "point",
                                                                "person": "a"}])


def test_reset_replays_the_same_episode():
    world = make_world(
        [{"id": "a", "pose": [-3, 0, 0], "motion": {"type": "social_force", "goal": [3, 0]}},
         {"id": "b", "pose": [3, 0.1, math.pi], "present": False,
          "motion": {"type": "social_force", "goal": [-3, 0.1]}}],
        events=[{"t": 1.0, "type": "arrive", "person": "b"},
                {"t": 2.0, "type": "say", "person": "b", "text": "hi"}])
    sim = sim_of(world)
    first = []
    run(sim, 5.0, (0.0, 1.0), 0.3, record=lambda s: first.append(s.pos.copy()))
    said = sim.pop_speech()
    sim.reset()
    assert [p.id for p in sim.ground_truth()] == ["a"], "b is absent again before t = 1"
    second = []
    run(sim, 5.0, (0.0, 1.0), 0.3, record=lambda s: second.append(s.pos.copy()))
    assert np.array_equal(np.array(first), np.array(second))
    assert sim.pop_speech() == said and len(said) == 1


def test_bad_steps_and_robot_inputs():
    sim = sim_of(make_world([{"id": "a", "pose": [0, 0, 0]}]))
    with pytest.raises(ValueError, match="dt_s"):
        sim.step(1.0, -0.1)
    with pytest.raises(ValueError, match="t_s"):
        sim.step(math.nan, 0.1)
    sim.step(0.1, 0.1, (math.nan, 0.0), 0.3)  # no valid robot: ignored, no crash
    assert by_id(sim)["a"].x == 0.0


@pytest.mark.parametrize("section, key, value, match", [
    ("sim", "person_radius_m", -0.1, "people.sim.person_radius_m"),
    ("sim", "anisotropy", 1.5, "people.sim.anisotropy"),
    ("sim", "waypoints_avoid", "yes", "people.sim.waypoints_avoid"),
    ("sim", "relaxation_time_s", math.nan, "people.sim.relaxation_time_s"),
    ("sim", "radius", 0.3, "unknown parameter.*radius"),
    ("perception", "range_max_m", 0.1, "people.perception.range_max_m"),
    ("perception", "dropout_prob", 1.0, "people.perception.dropout_prob"),
    ("perception", "fov_rad", 0.0, "people.perception.fov_rad"),
    ("publisher", "face_height_standing_m", 5.0, "people.publisher.face_height_standing_m"),
])
def test_bad_parameters_name_the_field(section, key, value, match):
    with pytest.raises(ValueError, match=match):
        PeopleConfig.from_params({section: {key: value}})


def test_unknown_section_is_refused():
    with pytest.raises(ValueError, match="unknown section.*simulation"):
        PeopleConfig.from_params({"simulation": {}})


def test_shipped_people_yaml_holds_the_documented_defaults():
    import pathlib

    import yaml
    path = pathlib.Path(__file__).resolve().parents[2] / "config" / "people.yaml"
    assert PeopleConfig.from_params(yaml.safe_load(path.read_text())) == PeopleConfig()


def reference_ground_truth(sim):
    """`PeopleSimulation.ground_truth` as first written: element by element from the arrays."""
    from ari_fake_robot.people_sim import GESTURES, PersonState

    out = []
    for i in np.flatnonzero(sim.present):
        gesture, target = "none", None
        if sim.gesture_until[i] > sim.t_s:
            gesture = GESTURES[sim.gesture[i]]
            if gesture == "point":
                target = tuple(float(v) for v in sim.gesture_target[i])
        out.append(PersonState(
            id=sim.ids[i], x=float(sim.pos[i, 0]), y=float(sim.pos[i, 1]),
            yaw=float(sim.yaw[i]), vx=float(sim.vel[i, 0]), vy=float(sim.vel[i, 1]),
            posture=Posture(int(sim.posture[i])),
            group_id=sim.group_ids[sim.group[i]] if sim.group[i] >= 0 else None,
            speaking=bool(sim.speaking_until[i] > sim.t_s), gesture=gesture,
            gesture_target=target))
    return out


def test_ground_truth_equals_the_element_by_element_reference():
    world = make_world(
        [{"id": "a", "pose": [0, 0, 0]}, {"id": "b", "pose": [1.2, 0, math.pi]},
         {"id": "n", "pose": [-3, 3, 0], "present": False},
         {"id": "s", "pose": [3, 3, 0], "posture": "sitting"},
         {"id": "w", "pose": [-4, -2, 0], "motion": {
             "type": "waypoints", "waypoints": [[4, -2], [-4, -2]], "loop": True}}],
        groups=[{"id": "g", "members": ["a", "b"]}],
        events=[{"t": 0.5, "type": "arrive", "person": "n"},
                {"t": 0.6, "type": "say", "person": "a", "text": "Hello robot!"},
                {"t": 0.7, "type": "wave", "person": "b", "duration_s": 0.5},
                {"t": 0.8, "type": "point", "person": "s", "goal": [2.0, 3.0]},
                {"t": 1.0, "type": "join_group", "person": "n", "group": "g"},
                {"t": 1.2, "type": "leave", "person": "a"}])
    sim = sim_of(world)
    seen = set()

    def check(s):
        got = s.ground_truth()
        assert got == reference_ground_truth(s)
        assert all(type(v) is float for p in got for v in (p.x, p.y, p.yaw, p.vx, p.vy))
        seen.update((p.gesture, p.speaking, p.group_id, p.posture) for p in got)
    check(sim)
    run(sim, 3.0, robot_xy=(0.5, -1.0), robot_r=0.3, record=check)
    assert {"wave", "point", "none"} <= {g for g, *_ in seen}
    assert True in {sp for _, sp, *_ in seen} and "g" in {gid for *_, gid, _ in seen}


def test_norm_and_obstacle_query_are_the_numpy_arithmetic():
    """`_norm` is np.linalg.norm(axis=-1) bit for bit; `ObstacleField.query`'s unit directions,
    precomputed per cell, are those it computed per point (grad / |grad|, 0 where flat)."""
    from ari_fake_robot.people_sim import ObstacleField, _norm

    rng = np.random.default_rng(4)
    for shape in ((0, 2), (7, 2), (9, 9, 2), (5, 3)):
        x = rng.normal(size=shape) * 10.0 ** rng.integers(-8, 8, size=shape)
        assert np.array_equal(_norm(x), np.linalg.norm(x, axis=-1))
        assert np.array_equal(_norm(x, keepdims=True), np.linalg.norm(x, axis=-1, keepdims=True))
    world = make_world([], obstacles=[{"name": "box", "polygon": [[1, 1], [2, 1], [2, 3], [1, 3]]}])
    field = ObstacleField.from_world(world, 0.1)
    xy = rng.uniform(-11, 11, size=(2000, 2))
    d, n = field.query(xy)
    h, w = field.dist.shape
    ij = np.floor((xy - field.origin) / field.res).astype(int)
    row, col = np.clip(ij[:, 1], 0, h - 1), np.clip(ij[:, 0], 0, w - 1)
    g = field.grad[row, col]
    norm = np.linalg.norm(g, axis=1, keepdims=True)
    assert np.array_equal(d, field.dist[row, col])
    assert np.array_equal(n, np.divide(g, norm, out=np.zeros_like(g), where=norm > 1e-9))
    assert (n == 0).all(axis=1).any() and (n != 0).any()


def two_rooms(people):
    """A dividing wall at x = 0, its doorway between y = 1 and 2."""
    world = make_world(people)
    data = {"name": "t", "bounds": [-5, -5, 5, 5], "robot": {"pose": [-4.0, -4.0, 0.0]},
            "walls": [{"points": [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]]},
                      {"points": [[0, -5], [0, 1]]}, {"points": [[0, 2], [0, 5]]}],
            "people": list(people)}
    return world.from_dict(data)


def test_a_walker_to_the_other_room_goes_through_the_doorway():
    """Straight at the goal, the social force held them against the wall (campaign 20165)."""
    world = two_rooms([{"id": "a", "pose": [-3, -3, 0],
                        "motion": {"type": "social_force", "goal": [3, -3]}}])
    sim = sim_of(world)
    grid = world.occupancy(0.05)
    hits = []
    run(sim, 25.0, record=lambda s: hits.append(grid.is_occupied(*s.pos[0])))
    p = by_id(sim)["a"]
    assert math.hypot(p.x - 3, p.y + 3) < 0.3, p
    assert not any(hits), "the walker entered the wall"


def test_a_loop_through_the_doorway_goes_round_and_round():
    world = two_rooms([{"id": "w", "pose": [-3, -3, 0], "motion": {
        "type": "waypoints", "waypoints": [[3, -3], [-3, -3]], "speed_mps": 1.0, "loop": True}}])
    sim = sim_of(world)
    sides = []
    run(sim, 60.0, record=lambda s: sides.append(int(s.pos[0, 0] > 0)))
    crossings = int(np.sum(np.diff(sides) != 0))
    assert crossings >= 3, f"the walker should pass the doorway again and again: {crossings}"


def test_a_walker_pushed_off_their_way_finds_another():
    """Campaign episode 20019: a walker looping through a doorway was pushed beside it by
    others, and their straight way on then met the wall: they stood against it for good."""
    world = two_rooms([{"id": "w", "pose": [3, 0, 0], "motion": {
        "type": "social_force", "goal": [-3, 3]}}])
    sim = sim_of(world)
    assert not sim._on_corner[0]  # straight through the doorway
    sim.pos[0] = (1.0, 3.0)  # pushed up beside the doorway: the wall now between
    run(sim, 25.0)
    p = by_id(sim)["w"]
    assert math.hypot(p.x + 3, p.y - 3) < 0.3, p


def goals_around(rng, x, y, n):
    """`n` points within 2 m of (x, y) in x and y, in the room (on its wall for some)."""
    return np.clip(np.array([x, y]) + rng.uniform(-2, 2, (n, 2)), -10, 10).tolist()


def random_crowd(n, seed):
    """A seeded world of `n` people in a 6 m square with a desk, a few against the east wall:
    standing, seated, absent, social-force and waypoint walkers (some looping, some walking
    into the wall), some of each in one of two groups; events that make them look at the robot,
    walk elsewhere, join a group, leave or arrive within the first 4 s."""
    rng = np.random.default_rng(seed)
    people, members = [], ([], [])
    for k in range(n):
        x, y = rng.uniform(-3, 3, size=2) if k % 4 else (rng.uniform(9.6, 9.8), rng.uniform(-3, 3))
        person = {"id": f"p{k}", "pose": [x, y, rng.uniform(-math.pi, math.pi)],
                  "present": bool(rng.uniform() > 0.1)}
        kind = rng.integers(4)
        if kind == 1:
            person["posture"] = "sitting"
        elif kind == 2:
            person["motion"] = {"type": "social_force", "goal": goals_around(rng, x, y, 1)[0],
                                "speed_mps": rng.uniform(0.5, 1.3)}
        elif kind == 3:
            person["motion"] = {"type": "waypoints", "loop": bool(rng.integers(2)),
                                "waypoints": goals_around(rng, x, y, rng.integers(1, 4)),
                                "speed_mps": rng.uniform(0.5, 1.3)}
        if rng.uniform() < 0.4:
            members[k % 2].append(person["id"])
        people.append(person)
    groups = [{"id": f"g{k}", "members": m} for k, m in enumerate(members) if len(m) >= 2]
    desk = {"name": "desk", "polygon": [[-1.5, -0.4], [1.5, -0.4], [1.5, 0.4], [-1.5, 0.4]]}
    events = [random_event(rng, p, [g["id"] for g in groups]) for p in people]
    return make_world(people, groups=groups, obstacles=[desk], events=events)


def random_event(rng, person, group_ids):
    """An event for `person` within the first 4 s: look at the robot, walk 1 m south, join a
    group (if there is one), leave or arrive."""
    kind = str(rng.choice(["look_at_robot", "walk_to", "leave", "arrive"]
                          + (["join_group"] if group_ids else [])))
    event = {"t": rng.uniform(0, 4), "person": person["id"], "type": kind}
    if kind == "look_at_robot":
        event["duration_s"] = 1.5
    elif kind == "walk_to":
        event["goal"] = [person["pose"][0], person["pose"][1] - 1]
    elif kind == "join_group":
        event["group"] = str(rng.choice(group_ids))
    return event


def no_fallback(*args):
    raise AssertionError("the kernel handed finite input to the reference")


def step_both(sim, t, robot_xy, robot_r):
    """One step of `sim` (the kernels) and of a copy stepped by the references: the copy."""
    ref = copy.deepcopy(sim, memo={id(sim.world): sim.world, id(sim.field): sim.field})
    ref._integrate = functools.partial(PeopleSimulation._integrate_reference, ref)
    ref._update_yaw = functools.partial(PeopleSimulation._update_yaw_reference, ref)
    sim.step(t, DT, robot_xy, robot_r)
    ref.step(t, DT, robot_xy, robot_r)
    return ref


@pytest.mark.parametrize("n", [0, 1, 2, 7, 9, 20])
@pytest.mark.parametrize("robot", [False, True])
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_the_kernels_match_the_numpy_reference(n, robot, seed):
    """Step by step from the same state, the kernels give the references' positions,
    velocities, headings and routes to float rounding (bit for bit where numpy's exp is the C
    library's); the robot, if any, drives a circle through the crowd (and is walked into)."""
    sim = sim_of(random_crowd(n, seed), waypoints_avoid=seed == 1)  # else straight at walls
    sim._integrate_reference = no_fallback
    for k in range(120):
        robot_xy = (2 * math.cos(0.08 * k), 2 * math.sin(0.08 * k)) if robot else None
        ref = step_both(sim, DT * (k + 1), robot_xy, 0.4)
        for name in ("pos", "vel", "yaw", "yaw_target"):
            np.testing.assert_allclose(getattr(sim, name), getattr(ref, name), rtol=0,
                                       atol=1e-9, err_msg=f"{name} at step {k}")
        for name in ("mode", "goal", "_route_idx"):
            assert np.array_equal(getattr(sim, name), getattr(ref, name)), (name, k)


def counted_reference(sim, calls, *args):
    calls.append(args)
    PeopleSimulation._integrate_reference(sim, *args)


def test_the_kernel_leaves_non_finite_input_to_the_reference():
    world = make_world([{"id": "a", "pose": [0, 0, 0], "motion": {
        "type": "social_force", "goal": [3, 0]}}, {"id": "b", "pose": [1, 0, 0]}])
    for bad, robot_r in (("vel", 0.3), ("goal", 0.3), (None, math.nan)):
        sim = sim_of(world)
        if bad:
            getattr(sim, bad)[1, 0] = math.nan
        calls = []
        sim._integrate_reference = functools.partial(counted_reference, sim, calls)
        with np.errstate(invalid="ignore"):  # the reference casts NaN cells to int
            ref = step_both(sim, DT, (2.0, 0.5), robot_r)
        assert len(calls) == 1, bad
        for name in ("pos", "vel", "yaw", "yaw_target"):
            assert np.array_equal(getattr(sim, name), getattr(ref, name), equal_nan=True)


def test_more_people_than_the_kernel_takes_go_to_the_reference():
    from ari_fake_robot.people_sim import MAX_ROW

    world = make_world([{"id": f"p{k}", "pose": [0.5 * (k % 30) - 7, 0.5 * (k // 30) - 7, 0],
                         "motion": {"type": "social_force", "goal": [5, 5]}}
                        for k in range(MAX_ROW + 1)])
    sim, calls = sim_of(world), []
    sim._integrate_reference = functools.partial(counted_reference, sim, calls)
    ref = step_both(sim, DT, (0.0, 0.0), 0.3)
    assert len(calls) == 1 and np.array_equal(sim.pos, ref.pos) and (sim.vel != 0).any()


def test_pairwise_sum_adds_up_in_numpys_order():
    """The kernel's row sums are numpy's to the last bit (8 running sums) up to its limit."""
    from ari_fake_robot.people_sim import MAX_ROW, _pairwise_sum

    rng = np.random.default_rng(5)
    for n in [*range(20), 63, 64, 127, MAX_ROW]:
        x = rng.normal(size=(4, n)) * 10.0 ** rng.integers(-6, 6, size=(4, n))
        assert [_pairwise_sum(row) for row in x] == x.sum(axis=1).tolist(), n
