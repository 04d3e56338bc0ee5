"""LocalGridSensor: sees static obstacles and people, not behind them, not beyond range or FOV."""

import math

import numpy as np
import pytest
from ari_fake_robot.local_grid import LocalGridConfig, LocalGridSensor
from spring_common.world import World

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
