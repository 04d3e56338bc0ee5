"""Simulation: the fake ARI's robot and people coupled, stepped without ROS."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from ari_fake_robot.people_params import PeopleConfig, PerceptionParams
from ari_fake_robot.simulation import Simulation, SimulationConfig
from spring_common.robot_model import Frames
from spring_common.world import World, load_world

from ari_fake_robot.config import FakeAriConfig

BRINGUP = Path(__file__).resolve().parents[3] / "spring_bringup"
DT = 0.02  # the fake ARI's control period at rate_hz = 50


@pytest.fixture(scope="module")
def waiting_room() -> World:
    return load_world(BRINGUP / "worlds" / "waiting_room.yaml")


def room(robot=(0.0, 0.0, 0.0), people=(), size=5.0) -> World:
    """A square room of half-side ``size`` m, walls 0.1 m thick, nothing else."""
    s = size
    return World.from_dict({
        "name": "t", "bounds": [-s, -s, s, s], "resolution": 0.05,
        "walls": [{"points": [[-s, -s], [s, -s], [s, s], [-s, s], [-s, -s]], "thickness": 0.1}],
        "robot": {"pose": list(robot)}, "people": list(people)})


def make(model, limits, world, seed=0, **settings) -> Simulation:
    return Simulation(SimulationConfig(**settings), model, limits, Frames(), world, seed=seed)


def rollout(sim: Simulation, steps: int = 60) -> list[tuple]:
    """A fixed command sequence; per step the robot's poses and every person's position."""
    out = []
    for k in range(steps):
        obs = sim.step(0.4, 0.6 * math.sin(0.1 * k), DT, grid=False)
        out.append((obs.pose_map, obs.pose_odom,
                    tuple((p.id, p.x, p.y, p.yaw) for p in obs.people),
                    tuple((o.person_id, o.x, o.y) for o in obs.perceived)))
    return out


NOISY = {"odom_noise_linear": 0.05, "odom_noise_angular": 0.05,
         "perception": PerceptionParams(position_noise_m=0.05, dropout_prob=0.2)}


def test_same_seed_same_world_same_trajectories(model, limits, waiting_room):
    a = make(model, limits, waiting_room, seed=3, **NOISY)
    b = make(model, limits, waiting_room, seed=3, **NOISY)
    first = rollout(a)
    assert first == rollout(b), "two simulations with one seed diverged"
    a.reset(3, waiting_room)
    assert rollout(a) == first, "reset(seed) did not replay the episode"
    assert first[-1][0] != first[0][0], "the robot did not move"


def test_another_seed_changes_the_noisy_parts_only(model, limits, waiting_room):
    a = rollout(make(model, limits, waiting_room, seed=3, **NOISY))
    b = rollout(make(model, limits, waiting_room, seed=4, **NOISY))
    assert [s[0] for s in a] == [s[0] for s in b], "the true pose must not depend on the seed"
    assert a[-1][1] != b[-1][1], "odometry noise ignored the seed"
    assert [s[3] for s in a] != [s[3] for s in b], "perception noise ignored the seed"


def test_reset_brings_people_and_robot_back(model, limits, waiting_room):
    sim = make(model, limits, waiting_room)
    start = sim.observe(grid=False)
    rollout(sim, 100)
    sim.reset(0)
    again = sim.observe(grid=False)
    assert again.t_s == 0.0
    assert again.pose_map == start.pose_map == waiting_room.robot_pose
    assert again.people == start.people


def test_wall_collision_is_reported_and_never_passed(model, limits):
    sim = make(model, limits, room(robot=(3.5, 0.0, 0.0)))
    wall_x = 5.0 - 0.05  # inner face of the east wall
    reported = []
    for _ in range(200):
        obs = sim.step(1.0, 0.0, DT, grid=False)
        reported += obs.collisions
        assert obs.pose_map[0] + model.base_radius_m <= wall_x + 0.03, \
            f"base passed into the wall: x={obs.pose_map[0]:.3f}"
    assert reported, "driving into the wall reported no collision"
    assert {c.obstacle for c in reported} == {"static"}
    assert obs.velocity == (0.0, 0.0)
    assert obs.pose_map[0] + model.base_radius_m > wall_x - 0.05, "stopped far from the wall"
    for _ in range(50):  # turning in place while touching stays allowed
        obs = sim.step(0.0, 1.0, DT, grid=False)
    assert obs.pose_map[2] > 0.5 and not obs.collisions


def test_person_collision_names_the_person(model, limits):
    sim = make(model, limits, room(people=[{"id": "a", "pose": [1.5, 0.0, math.pi]}]))
    hits = [c for _ in range(150) for c in sim.step(0.8, 0.0, DT, grid=False).collisions]
    assert hits and hits[0].obstacle == "a", hits[:1]
    assert sim.base.pose[0] < 1.5 - 0.25 - model.base_radius_m + 0.03


@pytest.mark.parametrize("robot_y, deviates", [(0.0, True), (3.5, False)])
def test_people_walk_around_the_robot(model, limits, robot_y, deviates):
    walker = {"id": "w", "pose": [3.0, 0.0, math.pi],
              "motion": {"type": "social_force", "goal": [-3.0, 0.0], "speed_mps": 1.0}}
    sim = make(model, limits, room(robot=(0.0, robot_y, 0.0), people=[walker]))
    lateral, closest = 0.0, math.inf
    for _ in range(80):
        obs = sim.step(0.0, 0.0, 0.1, grid=False)
        (p,) = obs.people
        lateral = max(lateral, abs(p.y))
        closest = min(closest, math.hypot(p.x, p.y - robot_y))
    assert closest > 0.25 + model.base_radius_m, f"walked into the robot ({closest:.2f} m)"
    assert (lateral > 0.3) == deviates, f"lateral deviation {lateral:.2f} m"
    assert p.x < -2.5, "the walker did not reach its goal"


def _expected_seen(sim: Simulation, obs) -> set[str]:
    p = sim.config.perception
    cx, cy, cyaw = obs.camera_pose
    out = set()
    for q in obs.people:
        r = math.hypot(q.x - cx, q.y - cy)
        bearing = math.remainder(math.atan2(q.y - cy, q.x - cx) - cyaw, 2 * math.pi)
        if p.range_min_m <= r <= p.range_max_m and abs(bearing) <= p.fov_rad / 2:
            out.add(q.id)
    return out


def test_perceived_people_are_those_in_the_camera_view(model, limits):
    people = [{"id": "ahead", "pose": [2.5, 0.3, math.pi]},
              {"id": "left", "pose": [0.0, 3.0, -math.pi / 2]},
              {"id": "far", "pose": [7.5, -0.5, math.pi]},
              {"id": "behind", "pose": [-2.0, 0.0, 0.0]}]
    sim = make(model, limits, room(people=people, size=9.0))
    obs = sim.step(0.0, 0.0, DT)
    assert {o.person_id for o in obs.perceived} == {"ahead"} == _expected_seen(sim, obs)
    truth = {q.id: q for q in obs.people}
    for o in obs.perceived:
        assert (o.x, o.y, o.yaw) == pytest.approx((truth[o.person_id].x, truth[o.person_id].y,
                                                   truth[o.person_id].yaw))
    # the head turns left to its limit: the camera follows the joints, 'left' comes into view
    head = sim.groups["head_controller"]
    sim.command_joints("head_controller", ["head_1_joint"], [(0.8, [head.upper[0]])])
    for _ in range(100):
        obs = sim.step(0.0, 0.0, DT, grid=False)
    assert obs.camera_pose[2] == pytest.approx(head.upper[0], abs=1e-3)
    assert {o.person_id for o in obs.perceived if o.measured} == {"left"}
    assert _expected_seen(sim, obs) == {"left"}


@pytest.mark.parametrize("yaw, wall_cell", [(0.0, (1.5, 0.0)), (math.pi / 2, (0.0, -1.5))])
def test_local_grid_marks_the_wall_at_its_cell(model, limits, yaw, wall_cell):
    """The east wall's inner face is 1.45 m from the robot: ahead at yaw 0, right at yaw 90."""
    sim = make(model, limits, room(robot=(3.5, 0.0, yaw)))
    grid = sim.step(0.0, 0.0, DT).local_grid
    cfg = sim.config.local_grid

    def cell(x: float, y: float) -> int:
        return int(grid[math.floor((y - cfg.origin) / cfg.resolution_m),
                        math.floor((x - cfg.origin) / cfg.resolution_m)])

    wx, wy = wall_cell
    assert grid.shape == (cfg.cells, cfg.cells)
    assert cell(wx, wy) == 95, "the wall is not occupied in the local grid"
    assert cell(wx * 0.6, wy * 0.6) == 5, "free floor before the wall is not free"
    assert cell(wx * 1.6, wy * 1.6) == cfg.unknown, "behind the wall must be unknown"


def test_base_limits_and_settings_come_from_the_caller(model, limits):
    sim = make(model, limits, room())
    for _ in range(200):
        obs = sim.step(5.0, 0.0, DT, grid=False)
    assert obs.velocity[0] == pytest.approx(limits.max_linear_mps)
    slow = dataclasses.replace(limits, max_linear_mps=0.3)
    sim = make(model, slow, room())
    for _ in range(100):
        obs = sim.step(5.0, 0.0, DT, grid=False)
    assert obs.velocity[0] == pytest.approx(0.3)
    config = SimulationConfig.from_fake_ari(
        FakeAriConfig(world_file="w.yaml", rate_hz=25.0, seed=1),
        PeopleConfig.from_params({"perception": {"range_max_m": 4.0}}))
    assert config.rate_hz == 25.0 and config.perception.range_max_m == 4.0


def test_bad_steps_are_refused(model, limits):
    sim = make(model, limits, room())
    with pytest.raises(ValueError, match="dt_s"):
        sim.step(0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="not finite"):
        sim.step(math.nan, 0.0, DT)
    with pytest.raises(ValueError, match="controllers.bad"):
        make(model, limits, room(), controllers={"bad": "no_such_"})


def test_without_people(model, limits, waiting_room):
    sim = make(model, limits, waiting_room, people=False)
    obs = sim.step(0.2, 0.0, DT)
    assert obs.people == [] and obs.perceived == []
    assert np.all(sim.base.people_discs[1] == 0)


def test_step_equals_its_parts_called_one_by_one(model, limits, waiting_room):
    """`step` reads the people's truth once for perception, the base and its result: the same
    observations, collisions, closest approaches and grids as the public parts in its order."""
    a = make(model, limits, waiting_room, seed=5, **NOISY)
    b = make(model, limits, waiting_room, seed=5, **NOISY)
    for k in range(80):
        v, w = 0.5, 0.8 * math.sin(0.07 * k)
        got = a.step(v, w, DT, grid=k % 10 == 0)
        b.base.command(b.t_s, v, w)
        collisions, dt = b.advance_robot(b.t_s + DT)
        b.step_eyes(dt, None)
        camera = b.camera_pose()
        b.step_people(b.t_s, dt, b.t_s, camera_pose=camera)
        b.sync_people()
        want = b.observe(collisions, k % 10 == 0, camera)
        for f in dataclasses.fields(want):
            x, y = getattr(got, f.name), getattr(want, f.name)
            assert (np.array_equal(x, y) if isinstance(y, np.ndarray) else x == y), f.name
        assert a.closest.per_person() == b.closest.per_person()
        assert a.ground_truth() == b.ground_truth()


def test_link_poses_equal_the_urdf_chain_as_the_head_moves_and_rests(model, limits):
    """The chain kept from the last call while its joints rest is what the model computes now,
    bit for bit, for the camera and its optical frame, the head moving, resting, moving back."""
    from ari_fake_robot.simulation import pose_matrix

    sim = make(model, limits, room())
    head = sim.groups["head_controller"]
    sim.command_joints("head_controller", ["head_1_joint"], [(0.5, [head.upper[0]]),
                                                             (1.5, [head.lower[0]])])
    seen = set()
    for _ in range(100):
        sim.step(0.3, 0.2, DT, grid=False)
        for link in (sim.frames.camera, sim.frames.camera_optical):
            want = pose_matrix(*sim.base.pose) @ model.transform(sim.frames.base, link,
                                                                 sim.joint_positions())
            assert np.array_equal(sim.link_in_map(link), want), link
        seen.add(sim.joint_positions()["head_1_joint"])
    assert len(seen) > 10 and head.lower[0] in seen, "the head moved, then rested at its limit"
