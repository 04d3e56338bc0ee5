"""Perception: range, field of view, noise, dropouts, tracks and their ids (ROS-free)."""

import math

import numpy as np
import pytest
from ari_fake_robot.people_params import PerceptionParams
from ari_fake_robot.people_sim import PersonState
from ari_fake_robot.perception import Perception
from spring_common.people import Posture

CAM = (0.0, 0.0, 0.0)  # at the origin, looking along +x


def person(pid, x, y, yaw=0.0, speaking=False):
    return PersonState(id=pid, x=x, y=y, yaw=yaw, vx=0.0, vy=0.0, posture=Posture.STANDING,
                       group_id=None, speaking=speaking)


def perception(**kw):
    return Perception(PerceptionParams(**kw), np.random.default_rng(1))


@pytest.mark.parametrize("x, y, seen", [
    (3.0, 0.0, True),      # ahead
    (3.0, 2.5, True),      # 40 deg left, inside a 90 deg field of view
    (3.0, -2.5, True),
    (3.0, 3.5, False),     # 49 deg left: outside
    (-3.0, 0.0, False),    # behind
    (5.9, 0.0, True),
    (6.1, 0.0, False),     # beyond range_max_m
    (0.2, 0.0, False),     # closer than range_min_m
])
def test_range_and_field_of_view(x, y, seen):
    per = perception(fov_rad=math.radians(90), range_max_m=6.0, range_min_m=0.3)
    obs = per.observe(0.0, CAM, [person("p", x, y)])
    assert [o.person_id for o in obs] == (["p"] if seen else [])


def test_field_of_view_follows_the_camera_pose():
    per = perception(fov_rad=math.radians(60))
    people = [person("p", 0.0, 3.0)]
    assert per.observe(0.0, (0.0, 0.0, 0.0), people) == []
    assert [o.person_id for o in per.observe(0.1, (0.0, 0.0, math.pi / 2), people)] == ["p"]
    # from elsewhere, looking back at p across the wrap-around of the angle
    assert per.observe(0.2, (2.0, 3.0, math.pi - 0.01), people)[0].measured


def test_ids_are_stable_while_tracked_and_new_after_a_loss():
    per = perception(track_timeout_s=0.5)
    first = per.observe(0.0, CAM, [person("p", 2, 0)])[0]
    assert (first.body_id, first.face_id, first.voice_id) == ("b_p_1", "f_p_1", "v_p_1")
    for k in range(1, 20):
        o = per.observe(0.1 * k, CAM, [person("p", 2 + 0.05 * k, 0)])[0]
        assert (o.person_id, o.body_id, o.face_id) == ("p", "b_p_1", "f_p_1")
        assert o.x == pytest.approx(2 + 0.05 * k)
    # out of view: coasts for track_timeout_s, then lost
    coast = per.observe(2.2, CAM, [person("p", -2, 0)])
    assert len(coast) == 1 and not coast[0].measured
    assert coast[0].x == pytest.approx(2.95), "a coasting track keeps its last detection"
    assert 0.0 < coast[0].confidence < 1.0
    assert per.observe(2.6, CAM, [person("p", -2, 0)]) == []
    again = per.observe(2.7, CAM, [person("p", 2, 0)])[0]
    assert again.person_id == "p" and again.body_id == "b_p_2", "a new track gets new ids"


def test_a_person_who_leaves_the_scene_is_lost_after_the_timeout():
    per = perception(track_timeout_s=0.3)
    assert len(per.observe(0.0, CAM, [person("p", 2, 0), person("q", 3, 0)])) == 2
    obs = per.observe(0.2, CAM, [person("q", 3, 0)])
    assert {o.person_id: o.measured for o in obs} == {"p": False, "q": True}
    assert [o.person_id for o in per.observe(0.4, CAM, [person("q", 3, 0)])] == ["q"]


def test_position_noise_has_the_configured_spread():
    per = perception(position_noise_m=0.1, yaw_noise_rad=0.05)
    xs, ys, yaws = [], [], []
    for k in range(2000):
        o = per.observe(0.01 * k, CAM, [person("p", 3.0, 1.0, yaw=0.5)])[0]
        xs.append(o.x), ys.append(o.y), yaws.append(o.yaw)
    assert np.mean(xs) == pytest.approx(3.0, abs=0.01)
    assert np.mean(ys) == pytest.approx(1.0, abs=0.01)
    assert np.std(xs) == pytest.approx(0.1, rel=0.1) and np.std(ys) == pytest.approx(0.1, rel=0.1)
    assert np.std(yaws) == pytest.approx(0.05, rel=0.1)


def test_no_noise_by_default_is_exact():
    o = perception().observe(0.0, CAM, [person("p", 3.0, 1.0, yaw=0.5)])[0]
    assert (o.x, o.y, o.yaw, o.confidence) == (3.0, 1.0, 0.5, 1.0)


def test_dropouts_miss_detections_but_keep_the_track_and_its_ids():
    per = perception(dropout_prob=0.3, track_timeout_s=1.0)
    measured = []
    for k in range(1000):
        obs = per.observe(0.05 * k, CAM, [person("p", 2.0, 0.0)])
        assert [(o.person_id, o.body_id) for o in obs] == [("p", "b_p_1")], f"cycle {k}"
        measured.append(obs[0].measured)
    assert np.mean(measured) == pytest.approx(0.7, abs=0.05)


def test_dropouts_are_reproducible_with_a_seeded_rng():
    def run():
        per = perception(dropout_prob=0.5, track_timeout_s=0.0)
        return [bool(per.observe(0.1 * k, CAM, [person("p", 2, 0)])) for k in range(50)]
    assert run() == run()
    assert 5 < sum(run()) < 45


def test_speaking_is_passed_on():
    obs = perception().observe(0.0, CAM, [person("p", 2, 0, speaking=True)])
    assert obs[0].speaking


@pytest.mark.parametrize("x, y, speaking, tracked", [
    (-2.0, 0.0, True, True),     # behind the camera, speaking, within hearing range: heard
    (0.0, 3.9, True, True),      # beside it
    (-4.1, 0.0, True, False),    # beyond hearing range
    (-2.0, 0.0, False, False),   # behind, silent: neither seen nor heard
])
def test_a_speaker_out_of_view_is_heard_within_hearing_range(x, y, speaking, tracked):
    per = perception(fov_rad=math.radians(90), hearing_range_m=4.0)
    obs = per.observe(0.0, CAM, [person("p", x, y, speaking=speaking)])
    assert [(o.person_id, o.measured, o.speaking) for o in obs] == (
        [("p", True, True)] if tracked else [])


def test_no_hearing_with_a_zero_range():
    per = perception(hearing_range_m=0.0)
    assert per.observe(0.0, CAM, [person("p", -1.0, 0.0, speaking=True)]) == []


@pytest.mark.parametrize("cam", [(math.nan, 0.0, 0.0), (0.0, 0.0, math.inf)])
def test_a_non_finite_camera_pose_detects_nobody(cam):
    per = perception(track_timeout_s=0.2)
    per.observe(0.0, CAM, [person("p", 2, 0)])
    obs = per.observe(0.1, cam, [person("p", 2, 0)])
    assert [o.measured for o in obs] == [False]
    assert per.observe(0.5, cam, [person("p", 2, 0)]) == []


def test_tracks_are_sorted_by_id():
    people = [person("z", 2, 0.1), person("a", 2, -0.1), person("m", 3, 0)]
    assert [o.person_id for o in perception().observe(0.0, CAM, people)] == ["a", "m", "z"]


def test_walls_and_furniture_hide_people_when_given_the_occupancy():
    from spring_common.world import World
    world = World.from_dict({
        "name": "t", "bounds": [-5, -5, 5, 5], "robot": {"pose": [0, 0, 0]},
        "walls": [{"points": [[2, -0.5], [2, 0.5]], "thickness": 0.1}],
        "obstacles": [
            {"name": "desk", "polygon": [[1.0, 1.2], [1.5, 1.2], [1.5, 1.8], [1.0, 1.8]]},
            {"name": "chair", "polygon": [[2.75, -1.75], [3.25, -1.75], [3.25, -1.25],
                                          [2.75, -1.25]]}]})
    per = Perception(PerceptionParams(fov_rad=math.radians(120)), np.random.default_rng(0),
                     world.occupancy())
    people = [person("behind_wall", 3.5, 0.0), person("beside_wall", 3.5, 1.0),
              person("behind_desk", 2.0, 3.0), person("on_chair", 3.0, -1.5)]
    assert [o.person_id for o in per.observe(0.0, CAM, people)] == ["beside_wall", "on_chair"]
    blind = Perception(PerceptionParams(fov_rad=math.radians(120)))
    assert len(blind.observe(0.0, CAM, people)) == 4, "without a grid nothing is occluded"
