"""LocalGridSensor: sees static obstacles and people, not behind them, not beyond range or FOV."""

import math

import numpy as np
import pytest
from ari_fake_robot.local_grid import LocalGridConfig, LocalGridSensor
from spring_common.world import OccupancyGrid, World

FREE, OCC, UNKNOWN = 5, 95, -1


@pytest.fixture(scope="module")
def world() -> World:
    return World.from_dict({
        "name": "t", "bounds": [-6, -6, 6, 6], "resolution": 0.05,
        "walls": [{"points": [[-6, -6], [6, -6], [6, 6], [-6, 6], [-6, -6]]}],
        "obstacles": [{"name": "box", "polygon": [[1.5, -0.5], [2.0, -0.5], [2.0, 0.5],
                                                  [1.5, 0.5]]}],
        "robot": {"pose": [0, 0, 0]}})


def value(cfg: LocalGridConfig, grid: np.ndarray, x: float, y: float) -> int:
    """The local grid's value at (x, y) in the base frame."""
    col = math.floor((x - cfg.origin) / cfg.resolution_m)
    row = math.floor((y - cfg.origin) / cfg.resolution_m)
    return int(grid[row, col])


def test_shape_and_values(world):
    cfg = LocalGridConfig(size_m=6.0, resolution_m=0.1)
    grid = LocalGridSensor(cfg, world.occupancy()).compute((0, 0, 0))
    assert grid.shape == (60, 60) and grid.dtype == np.int8
    assert set(np.unique(grid)) <= {FREE, OCC, UNKNOWN}
    assert cfg.origin == pytest.approx(-3.0)


def test_static_obstacle_seen_and_shadow_unknown(world):
    cfg = LocalGridConfig(size_m=6.0, resolution_m=0.1, range_m=5.0)
    grid = LocalGridSensor(cfg, world.occupancy()).compute((0, 0, 0))
    assert value(cfg, grid, 1.0, 0.0) == FREE
    assert value(cfg, grid, 1.55, 0.0) == OCC       # the box's near face
    assert value(cfg, grid, 2.5, 0.0) == UNKNOWN    # behind the box
    assert value(cfg, grid, -2.0, 0.0) == FREE      # nothing behind the robot


def test_grid_turns_with_the_robot(world):
    cfg = LocalGridConfig(size_m=6.0, resolution_m=0.1)
    sensor = LocalGridSensor(cfg, world.occupancy())
    grid = sensor.compute((0, 0, math.pi / 2))      # the box is now on the robot's right
    assert value(cfg, grid, 0.0, -1.55) == OCC
    assert value(cfg, grid, 0.0, -2.5) == UNKNOWN
    assert value(cfg, grid, 1.55, 0.0) == FREE


def test_person_is_seen_and_casts_a_shadow(world):
    cfg = LocalGridConfig(size_m=6.0, resolution_m=0.1)
    sensor = LocalGridSensor(cfg, world.occupancy())
    people = np.array([[0.0, 1.5]])
    grid = sensor.compute((0, 0, 0), people, np.array([0.25]))
    assert value(cfg, grid, 0.0, 1.35) == OCC
    assert value(cfg, grid, 0.0, 2.5) == UNKNOWN
    empty = sensor.compute((0, 0, 0))
    assert value(cfg, empty, 0.0, 1.35) == FREE and value(cfg, empty, 0.0, 2.5) == FREE


def test_range_and_field_of_view(world):
    cfg = LocalGridConfig(size_m=6.0, resolution_m=0.1, range_m=1.0, fov_rad=math.pi / 2)
    grid = LocalGridSensor(cfg, world.occupancy()).compute((0, 0, 0))
    assert value(cfg, grid, 0.8, 0.0) == FREE
    assert value(cfg, grid, 1.3, 0.0) == UNKNOWN    # beyond range
    assert value(cfg, grid, -0.5, 0.0) == UNKNOWN   # behind: outside the field of view
    assert value(cfg, grid, 0.5, 0.6) == UNKNOWN    # 50 deg off axis, outside +-45 deg


def test_config_validation():
    with pytest.raises(ValueError, match="p_free < 0.5 < p_occupied"):
        LocalGridConfig(p_free=0.6)
    with pytest.raises(ValueError, match="range_m"):
        LocalGridConfig(range_m=-1.0)


def random_map(rng: np.random.Generator) -> OccupancyGrid:
    """A random map: blobs of occupied cells (0/100, some 50 and 49 at the threshold), random
    size, origin and resolution; the robot may stand near or beyond its edge."""
    res = float(rng.choice([0.025, 0.05, 0.1]))
    h, w = (int(v) for v in rng.integers(20, 160, size=2))
    data = np.zeros((h, w), dtype=np.uint8)
    for _ in range(int(rng.integers(0, 25))):
        r, c = rng.integers(0, h), rng.integers(0, w)
        dr, dc = rng.integers(1, 8, size=2)
        data[r:r + dr, c:c + dc] = rng.choice([100, 50, 49])
    data[rng.random((h, w)) < 0.01] = 100
    return OccupancyGrid(data, float(rng.uniform(-3, 0)), float(rng.uniform(-3, 0)), res)


def random_config(rng: np.random.Generator) -> LocalGridConfig:
    return LocalGridConfig(size_m=float(rng.uniform(1.0, 7.0)),
                           resolution_m=float(rng.choice([0.05, 0.1, 0.07])),
                           range_m=float(rng.uniform(0.5, 5.0)),
                           fov_rad=float(rng.choice([2 * math.pi, rng.uniform(0.3, 6.0)])),
                           sensor_offset_x_m=float(rng.choice([0.0, rng.uniform(-0.3, 0.3)])),
                           unknown=int(rng.choice([-1, 50])))


def test_kernels_match_the_numpy_reference_cell_for_cell():
    """The numba kernels give exactly the reference's grid and hits: random maps, sensors,
    poses (on, near and off the map) and people (none to many, overlapping the robot too)."""
    rng = np.random.default_rng(11)
    cells = 0
    for _ in range(30):
        static = random_map(rng)
        sensor = LocalGridSensor(random_config(rng), static)
        w, h = static.width * static.resolution_m, static.height * static.resolution_m
        for _ in range(10):
            pose = (static.origin_x + rng.uniform(-1, w + 1),
                    static.origin_y + rng.uniform(-1, h + 1), rng.uniform(-4, 4))
            n = int(rng.integers(0, 12))
            xy = np.asarray(pose[:2]) + rng.uniform(-3, 3, size=(n, 2))
            radii = rng.uniform(0.05, 0.6, size=n)
            got = sensor.compute(pose, xy, radii)
            want = sensor.compute_reference(pose, xy, radii)
            assert got.dtype == want.dtype and got.shape == want.shape
            assert np.array_equal(got, want), (pose, xy, radii, np.argwhere(got != want))
            np.testing.assert_array_equal(sensor.ray_hits(pose, xy, radii),
                                          sensor.ray_hits_reference(pose, xy, radii))
            cells += got.size
    assert cells > 1e6


def test_kernels_match_on_a_world_map(world):
    """The same on a rasterised world (walls, a box), the robot turning on the spot and at the
    walls, with people on the axis lines and one around the sensor."""
    sensor = LocalGridSensor(LocalGridConfig(sensor_offset_x_m=0.1), world.occupancy())
    people = np.array([[0.0, 1.5], [1.0, 0.0], [0.05, 0.0], [-5.9, 0.0]])
    radii = np.array([0.25, 0.3, 0.2, 0.3])
    for x, y in ((0.0, 0.0), (5.8, 0.0), (-5.95, 5.95), (1.75, 0.0), (7.0, 0.0)):
        for yaw in np.linspace(-math.pi, math.pi, 17):
            for k in (0, 1, 4):
                got = sensor.compute((x, y, yaw), people[:k], radii[:k])
                assert np.array_equal(got, sensor.compute_reference((x, y, yaw), people[:k],
                                                                    radii[:k]))
    assert np.array_equal(sensor.compute((0.0, 0.0, 0.0)), sensor.compute_reference((0, 0, 0)))


def test_non_finite_input_takes_the_reference():
    static = OccupancyGrid(np.zeros((40, 40), dtype=np.uint8), -1.0, -1.0, 0.05)
    sensor = LocalGridSensor(LocalGridConfig(size_m=2.0), static)
    people = np.array([[0.5, np.nan]])
    with np.errstate(invalid="ignore"):
        got = sensor.compute((0.0, 0.0, 0.0), people, np.array([0.3]))
        assert np.array_equal(got, sensor.compute_reference((0.0, 0.0, 0.0), people,
                                                            np.array([0.3])))
